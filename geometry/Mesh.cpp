// Mesh loading (OpenMesh readers, our own pre-scans) and validation (sorted edge keys).
//
// OpenMesh's readers are lenient in ways that would corrupt a planning run silently:
// the OBJ reader drops a vertex line it cannot parse ("nan", "1e39") and so shifts every
// later index; the ASCII OFF and PLY readers return garbage on truncated files; the STL
// reader drops facets with NaN corners. So each text format gets a cheap pre-scan of its
// own that checks what the reader will not (vertex values, index ranges, truncation) and
// names the line. The reader then fills a CollectingImporter, which keeps faces exactly as
// the file gives them (no half-edge structure: non-manifold and duplicate faces survive, in
// file order) and fan-triangulates them.
//
// Readers' own quirks that remain: the OBJ reader merges repeated corners of a face and
// drops a face left with fewer than three; the STL reader merges coincident vertices and
// drops facets whose corners coincide. Both happen before triangle numbering, the same way
// on every load, so triangle indices stay stable.

#include "geometry/Mesh.h"

// MeshIO.hh must come before any mesh kernel header (BUILDING-NOTES).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <array>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string_view>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "geometry/AtomicWrite.h"
#include "geometry/Error.h"
#include "geometry/InputFile.h"
#include "geometry/Limits.h"

namespace clamber {

// ---------------------------------------------------------------------------------------
// WorldFrame

glm::dvec3 WorldFrame::directionToInternal(const glm::dvec3& d) const {
  // A +Z-up file: its +Z becomes our +Y, its +Y becomes our -Z (right-handed, a rotation).
  return up == UpAxis::PlusZ ? glm::dvec3(d.x, d.z, -d.y) : d;
}

glm::dvec3 WorldFrame::directionToFile(const glm::dvec3& d) const {
  return up == UpAxis::PlusZ ? glm::dvec3(d.x, -d.z, d.y) : d;
}

glm::dvec3 WorldFrame::toInternal(const glm::dvec3& filePoint) const {
  return directionToInternal(filePoint * scale);
}

glm::dvec3 WorldFrame::toFile(const glm::dvec3& internalPoint) const {
  return directionToFile(internalPoint) / scale;
}

namespace {

// ---------------------------------------------------------------------------------------
// Small text helpers shared by the pre-scans.

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// Splits the next whitespace-separated token off `rest`; false when none is left.
bool nextToken(std::string_view& rest, std::string_view& token) {
  std::size_t begin = 0;
  while (begin < rest.size() && isBlank(rest[begin])) ++begin;
  if (begin == rest.size()) {
    rest = {};
    return false;
  }
  std::size_t end = begin;
  while (end < rest.size() && !isBlank(rest[end])) ++end;
  token = rest.substr(begin, end - begin);
  rest.remove_prefix(end);
  return true;
}

// Reads a file line by line, counting lines from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : rest_(text) {}
  bool next(std::string_view& line) {
    if (rest_.empty()) return false;
    const std::size_t end = rest_.find('\n');
    line = rest_.substr(0, end);
    rest_.remove_prefix(end == std::string_view::npos ? rest_.size() : end + 1);
    ++lineNumber_;
    return true;
  }
  std::size_t lineNumber() const { return lineNumber_; }
  std::string_view rest() const { return rest_; }

 private:
  std::string_view rest_;
  std::size_t lineNumber_ = 0;
};

// A number as the readers accept it; "nan", "inf" and overflow come back non-finite.
bool parseNumber(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error == std::errc::result_out_of_range) {
    value = HUGE_VAL;  // from_chars leaves value unchanged on overflow
    return end == token.data() + token.size();
  }
  return error == std::errc() && end == token.data() + token.size();
}

bool parseInteger(std::string_view token, long long& value) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

// Every reader stores float coordinates: a value beyond float range is as lost as a NaN.
bool representable(double v) { return std::isfinite(v) && std::fabs(v) <= double(FLT_MAX); }

std::string quoted(std::string_view token) {
  constexpr std::size_t kShown = 24;  // keep the message one readable line
  std::string shown(token.substr(0, kShown));
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + shown + (token.size() > kShown ? "...'" : "'");
}

std::string atLine(std::size_t line) { return "line " + std::to_string(line) + ": "; }

std::string outOfRange(long long index, std::size_t vertexCount) {
  return "face index " + std::to_string(index) + " out of range (" + std::to_string(vertexCount) +
         " vertices)";
}

// "N vertices (limit 16777216, kMeshVertices)": the one phrase every over-limit message uses.
[[noreturn]] void overLimit(const std::string& path, const std::string& where, unsigned long long count,
                            const char* what, std::uint64_t limit, const char* limitName) {
  throw InputError(path, where + std::to_string(count) + " " + what + ", over the limit of " +
                             std::to_string(limit) + " (" + limitName + ")");
}

// NUL, and the vertical tab and form feed: our scans and OpenMesh's readers disagree on
// whether \v and \f separate words, and a header read two ways made the OFF and PLY readers
// spin (found by fuzz_off, fuzz_ply_ascii). No text mesh writer emits them.
void rejectBinary(const std::string& path, std::string_view text, const char* format) {
  const std::size_t at = text.find_first_of(std::string_view("\0\v\f", 3));
  if (at != std::string_view::npos)
    throw InputError(path, std::string("binary data in a text ") + format + " file (byte " + std::to_string(at) + ")");
}

// ---------------------------------------------------------------------------------------
// Pre-scans. Each throws InputError naming the line, or returns what it counted.

struct ScanResult {
  bool checked = false;       // false: this variant is not pre-scanned (binary PLY, 4D OFF)
  std::size_t vertexCount = 0;
};

ScanResult scanObj(const std::string& path, std::string_view text) {
  rejectBinary(path, text, "OBJ");
  LineReader lines(text);
  std::string_view line, token;
  std::size_t vertexCount = 0, triangles = 0;
  // Face lines with an index beyond the vertices seen so far (OBJ allows forward
  // references): checked once the total is known, first offender first.
  std::vector<std::pair<std::size_t, long long>> forwardReferences;
  while (lines.next(line)) {
    std::string_view rest = line;
    if (!nextToken(rest, token) || token[0] == '#') continue;
    if (token == "v") {
      if (++vertexCount > limits::kMeshVertices)
        overLimit(path, atLine(lines.lineNumber()), vertexCount, "vertices", limits::kMeshVertices, "kMeshVertices");
      for (int axis = 0; axis < 3; ++axis) {
        double value = 0.0;
        if (!nextToken(rest, token))
          throw InputError(path, atLine(lines.lineNumber()) + "vertex " + std::to_string(vertexCount) +
                                     " has fewer than three coordinates (truncated file?)");
        if (!parseNumber(token, value))
          throw InputError(path, atLine(lines.lineNumber()) + "vertex " + std::to_string(vertexCount) +
                                     ": " + quoted(token) + " is not a number");
        if (!representable(value))
          throw InputError(path, atLine(lines.lineNumber()) + "vertex " + std::to_string(vertexCount) +
                                     " has a non-finite coordinate");
      }
    } else if (token == "f") {
      int corners = 0;
      long long largest = 0;
      while (nextToken(rest, token)) {
        const std::string_view indexText = token.substr(0, token.find('/'));
        long long index = 0;
        if (!parseInteger(indexText, index))
          throw InputError(path, atLine(lines.lineNumber()) + "face corner " + quoted(token) +
                                     " is not a vertex index");
        // Negative indices count back from the latest vertex (-1 = the last one).
        const long long resolved = index < 0 ? static_cast<long long>(vertexCount) + index + 1 : index;
        if (resolved < 1) throw InputError(path, atLine(lines.lineNumber()) + outOfRange(index, vertexCount));
        largest = std::max(largest, resolved);
        if (++corners > int(limits::kFaceCorners))
          overLimit(path, atLine(lines.lineNumber()), corners, "corners in one face", limits::kFaceCorners,
                    "kFaceCorners");
      }
      triangles += std::size_t(std::max(corners - 2, 0));
      if (triangles > limits::kMeshTriangles)
        overLimit(path, atLine(lines.lineNumber()), triangles, "triangles", limits::kMeshTriangles, "kMeshTriangles");
      if (corners < 3)
        throw InputError(path, atLine(lines.lineNumber()) + "face has " + std::to_string(corners) +
                                   " corners, at least 3 needed (truncated file?)");
      if (largest > static_cast<long long>(vertexCount))
        forwardReferences.emplace_back(lines.lineNumber(), largest);
    }
    // Other keywords (vt, vn, g, o, s, usemtl, mtllib, l, ...) do not affect the geometry.
  }
  for (const auto& [lineNumber, index] : forwardReferences)
    if (index > static_cast<long long>(vertexCount))
      throw InputError(path, atLine(lineNumber) + outOfRange(index, vertexCount));
  return {true, vertexCount};
}

// Line-based: one vertex or face per line, as every OFF writer does (vertex lines may
// carry colours or normals after x y z, so tokens alone cannot delimit them).
ScanResult scanOff(const std::string& path, std::string_view text) {
  LineReader lines(text);
  std::string_view line, token;
  auto nextContentLine = [&](std::string_view& rest) {
    while (lines.next(line)) {
      rest = line;
      std::string_view probe = rest, first;
      if (nextToken(probe, first) && first[0] != '#') return true;
    }
    return false;
  };
  std::string_view rest;
  if (!nextContentLine(rest) || !nextToken(rest, token) || token.size() < 3 ||
      token.substr(token.size() - 3) != "OFF")
    throw InputError(path, "not an OFF file (no OFF header)");
  rejectBinary(path, line, "OFF");  // the header line (a text OFF's body is checked below)
  const std::string_view header = token;
  std::string_view flag;
  std::string_view probe = rest;
  // 4OFF (4D points) and nOFF (n-D points): OpenMesh's reader skips its size checks for
  // them and spins on a huge count. clamber's worlds are 3D.
  if (header.find('4') != std::string_view::npos || header.find('n') != std::string_view::npos)
    throw InputError(path, "'" + std::string(header) + "' (an OFF of other than 3D points) is not supported");
  // Only the prefixes OFF defines, in their order: [ST][C][N]OFF. OpenMesh's header check
  // spun on "888...OFF" (fuzz finding).
  {
    std::string_view prefix = header.substr(0, header.size() - 3);
    auto take = [&](std::string_view p) {
      if (prefix.substr(0, p.size()) == p) prefix.remove_prefix(p.size());
    };
    take("ST");
    take("C");
    take("N");
    if (!prefix.empty())
      throw InputError(path, quoted(header.substr(0, 24)) + " is not an OFF header ([ST][C][N]OFF)");
  }
  if (nextToken(probe, flag) && flag == "BINARY") {
    // Big-endian int32 counts after the header line; each vertex needs 12 bytes at least
    // and each face 4 per corner: refuse counts the file is too short to hold.
    const std::size_t bodyStart = text.size() - lines.rest().size();
    if (text.size() < bodyStart + 12) throw InputError(path, "binary OFF ends before its counts (truncated file?)");
    auto bigEndian = [&](std::size_t at) {
      const auto* b = reinterpret_cast<const unsigned char*>(text.data() + at);
      return (std::uint32_t(b[0]) << 24) | (std::uint32_t(b[1]) << 16) | (std::uint32_t(b[2]) << 8) | b[3];
    };
    const std::uint64_t vertices = bigEndian(bodyStart), faces = bigEndian(bodyStart + 4);
    if (vertices > limits::kMeshVertices) overLimit(path, "", vertices, "vertices", limits::kMeshVertices, "kMeshVertices");
    if (faces > limits::kMeshTriangles) overLimit(path, "", faces, "faces", limits::kMeshTriangles, "kMeshTriangles");
    if (12 * vertices + 16 * faces > text.size() - bodyStart - 12)
      throw InputError(path, "file is shorter than its binary OFF counts say (truncated file?)");
    return {};
  }
  rejectBinary(path, text, "OFF");

  long long counts[2] = {0, 0};
  // OpenMesh's reader takes the header line whole and reads the counts from the next line:
  // counts on the header line made it read a vertex line as counts and spin (fuzz finding).
  if (nextToken(rest, token))
    throw InputError(path, atLine(lines.lineNumber()) + quoted(token) +
                               " after the OFF header: the vertex and face counts must be on a line of their own");
  if (!nextContentLine(rest) || !nextToken(rest, token))
    throw InputError(path, "file ends before the vertex and face counts (truncated file?)");
  for (int i = 0; i < 2; ++i) {
    if (i > 0 && !nextToken(rest, token))
      throw InputError(path, atLine(lines.lineNumber()) + "missing face count");
    if (!parseInteger(token, counts[i]) || counts[i] < 0)
      throw InputError(path, atLine(lines.lineNumber()) + "bad " + (i == 0 ? "vertex" : "face") +
                                 " count " + quoted(token));
  }
  // OpenMesh reads "V F [E]" as a number stream: a fourth value on the line became the first
  // vertex's x (a silently wrong mesh), and text there made it spin (fuzz finding).
  {
    std::string_view edges, extra;
    long long edgeCount = 0;
    if (nextToken(rest, edges) && (!parseInteger(edges, edgeCount) || edgeCount < 0))
      throw InputError(path, atLine(lines.lineNumber()) + "bad edge count " + quoted(edges));
    if (nextToken(rest, extra))
      throw InputError(path, atLine(lines.lineNumber()) + quoted(extra) +
                                 " after the counts: the counts line holds vertices, faces and edges only");
  }
  if (std::uint64_t(counts[0]) > limits::kMeshVertices)
    overLimit(path, atLine(lines.lineNumber()), counts[0], "vertices", limits::kMeshVertices, "kMeshVertices");
  if (std::uint64_t(counts[1]) > limits::kMeshTriangles)
    overLimit(path, atLine(lines.lineNumber()), counts[1], "faces", limits::kMeshTriangles, "kMeshTriangles");
  const std::size_t vertexCount = static_cast<std::size_t>(counts[0]);
  std::uint64_t triangles = 0;
  for (std::size_t v = 0; v < vertexCount; ++v) {
    if (!nextContentLine(rest))
      throw InputError(path, "file ends after " + std::to_string(v) + " of " +
                                 std::to_string(vertexCount) + " vertices (truncated file?)");
    for (int axis = 0; axis < 3; ++axis) {
      double value = 0.0;
      if (!nextToken(rest, token))
        throw InputError(path, atLine(lines.lineNumber()) + "vertex " + std::to_string(v) +
                                   " has fewer than three coordinates");
      if (!parseNumber(token, value))
        throw InputError(path, atLine(lines.lineNumber()) + "vertex " + std::to_string(v) + ": " +
                                   quoted(token) + " is not a number");
      if (!representable(value))
        throw InputError(path, atLine(lines.lineNumber()) + "vertex " + std::to_string(v) +
                                   " has a non-finite coordinate");
    }
  }
  const long long faceCount = counts[1];
  for (long long f = 0; f < faceCount; ++f) {
    if (!nextContentLine(rest))
      throw InputError(path, "file ends after " + std::to_string(f) + " of " + std::to_string(faceCount) +
                                 " faces (truncated file?)");
    long long corners = 0;
    if (!nextToken(rest, token) || !parseInteger(token, corners) || corners < 0)
      throw InputError(path, atLine(lines.lineNumber()) + "face " + std::to_string(f) +
                                 " does not start with its corner count");
    if (corners < 3)
      throw InputError(path, atLine(lines.lineNumber()) + "face " + std::to_string(f) + " has " +
                                 std::to_string(corners) + " corners, at least 3 needed");
    if (std::uint64_t(corners) > limits::kFaceCorners)
      overLimit(path, atLine(lines.lineNumber()), corners, "corners in one face", limits::kFaceCorners, "kFaceCorners");
    if ((triangles += std::uint64_t(corners - 2)) > limits::kMeshTriangles)
      overLimit(path, atLine(lines.lineNumber()), triangles, "triangles", limits::kMeshTriangles, "kMeshTriangles");
    for (long long c = 0; c < corners; ++c) {
      long long index = 0;
      if (!nextToken(rest, token))
        throw InputError(path, atLine(lines.lineNumber()) + "face " + std::to_string(f) + " lists fewer than " +
                                   std::to_string(corners) + " corners (truncated file?)");
      if (!parseInteger(token, index))
        throw InputError(path, atLine(lines.lineNumber()) + "face corner " + quoted(token) +
                                   " is not a vertex index");
      if (index < 0 || index >= counts[0])
        throw InputError(path, atLine(lines.lineNumber()) + outOfRange(index, vertexCount));
    }
    // OpenMesh reads faces as a stream of numbers, not line by line: a value after the corners
    // (a face colour) becomes the next face's corner count, and with more text after the last
    // face its reader spins (fuzz finding). clamber needs no face colours: refuse them.
    if (nextToken(rest, token))
      throw InputError(path, atLine(lines.lineNumber()) + "face " + std::to_string(f) + " has " + quoted(token) +
                                 " after its " + std::to_string(corners) + " corners (face colours are not supported)");
  }
  // After the faces OpenMesh reads on as if for more and spun on a long number (fuzz finding).
  if (nextContentLine(rest))
    throw InputError(path, atLine(lines.lineNumber()) + "text after the last of " + std::to_string(faceCount) +
                               " faces");
  return {true, vertexCount};
}

struct PlyProperty {
  std::string name;
  bool isList = false;
  int countBytes = 0;  // list length type
  int valueBytes = 0;  // scalar type, or list item type
  bool isReal = false; // scalar float or double
};
struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

int plyTypeBytes(std::string_view type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

ScanResult scanPly(const std::string& path, std::string_view text) {
  LineReader lines(text);
  std::string_view line, token;
  if (!lines.next(line) || !nextToken(line, token) || token != "ply")
    throw InputError(path, "not a PLY file (no 'ply' header)");
  const std::size_t headerEnd = text.find("end_header");
  if (headerEnd == std::string_view::npos)
    throw InputError(path, "PLY header has no end_header (truncated file?)");
  rejectBinary(path, text.substr(0, headerEnd), "PLY header");  // before its words are read
  std::string format;
  std::vector<PlyElement> elements;
  bool headerEnded = false;
  // OpenMesh parses the header as a stream of words, not lines: a word after a line's own
  // ("format binary_little_endian 1.0 element ...") starts another line to it, one this scan
  // never checked, and it spun on one (fuzz finding). Each line holds exactly its words.
  auto lineMustEnd = [&](std::string_view rest, const char* kind) {
    std::string_view extra;
    if (nextToken(rest, extra))
      throw InputError(path, atLine(lines.lineNumber()) + quoted(extra.substr(0, 24)) + " after the " + kind +
                                 " line's words in the PLY header");
  };
  while (!headerEnded && lines.next(line)) {
    std::string_view rest = line;
    if (!nextToken(rest, token)) continue;
    if (token == "format") {
      // "format ascii 1.0": OpenMesh's header parser hangs on a format line with no version.
      std::string_view version;
      if (!nextToken(rest, token) || !nextToken(rest, version) || version != "1.0")
        throw InputError(path, atLine(lines.lineNumber()) + "PLY format line must read 'format TYPE 1.0'");
      format = std::string(token);
      lineMustEnd(rest, "format");
    } else if (token == "element") {
      PlyElement element;
      std::string_view countText;
      long long count = 0;
      if (!nextToken(rest, token) || !nextToken(rest, countText) || !parseInteger(countText, count) ||
          count < 0)
        throw InputError(path, atLine(lines.lineNumber()) + "bad element line in the PLY header");
      element.name = std::string(token);
      lineMustEnd(rest, "element");
      element.count = static_cast<unsigned long long>(count);
      if (element.count > limits::kPlyElementRows)
        overLimit(path, atLine(lines.lineNumber()) + "element " + element.name + ": ", element.count, "rows",
                  limits::kPlyElementRows, "kPlyElementRows");
      elements.push_back(element);
    } else if (token == "property") {
      if (elements.empty())
        throw InputError(path, atLine(lines.lineNumber()) + "property before any element in the PLY header");
      PlyProperty property;
      std::string_view type;
      if (!nextToken(rest, type))
        throw InputError(path, atLine(lines.lineNumber()) + "bad property line in the PLY header");
      if (type == "list") {
        std::string_view countType, itemType;
        property.isList = true;
        if (!nextToken(rest, countType) || !nextToken(rest, itemType))
          throw InputError(path, atLine(lines.lineNumber()) + "bad property line in the PLY header");
        property.countBytes = plyTypeBytes(countType);
        property.valueBytes = plyTypeBytes(itemType);
      } else {
        property.valueBytes = plyTypeBytes(type);
        property.isReal = type == "float" || type == "float32" || type == "double" || type == "float64";
      }
      if (property.valueBytes == 0 || (property.isList && property.countBytes == 0) || !nextToken(rest, token))
        throw InputError(path, atLine(lines.lineNumber()) + "unknown property type in the PLY header");
      property.name = std::string(token);
      lineMustEnd(rest, "property");
      elements.back().properties.push_back(property);
    } else if (token == "end_header") {
      lineMustEnd(rest, "end_header");
      headerEnded = true;
    } else if (token != "comment" && token != "obj_info") {
      // Only the header we have checked reaches OpenMesh: its parser reads an unknown line
      // ("element.8 ...") differently and can spin on it (fuzz finding).
      throw InputError(path, atLine(lines.lineNumber()) + "unknown line in the PLY header (starts '" +
                                 std::string(token.substr(0, 24)) + "')");
    }
  }
  if (!headerEnded) throw InputError(path, "PLY header has no end_header (truncated file?)");
  for (const PlyElement& e : elements) {
    // A row of no properties takes no bytes: the reader would count to 10^18 for nothing.
    if (e.count > 0 && e.properties.empty())
      throw InputError(path, "PLY element '" + e.name + "' has " + std::to_string(e.count) + " rows but no properties");
    if (e.name != "vertex") continue;
    if (e.count > limits::kMeshVertices)
      overLimit(path, "", e.count, "vertices", limits::kMeshVertices, "kMeshVertices");
    for (const PlyProperty& p : e.properties)
      // The reader reads x, y, z as float or double only, and complains once per vertex.
      if ((p.name == "x" || p.name == "y" || p.name == "z") && (p.isList || p.valueBytes < 4 || !p.isReal))
        throw InputError(path, "PLY vertex property " + p.name + " must be float or double");
  }

  const std::string_view body = lines.rest();
  const PlyElement* vertexElement = nullptr;
  for (const PlyElement& e : elements)
    if (e.name == "vertex") vertexElement = &e;
  const unsigned long long vertexCount = vertexElement ? vertexElement->count : 0;

  if (format == "binary_little_endian" || format == "binary_big_endian") {
    // The reader fails cleanly on short binary files, but only after allocating for the
    // header's counts: refuse a body too short for them first (each list needs its count).
    long double minimumBytes = 0.0L;
    for (const PlyElement& e : elements) {
      unsigned long long rowBytes = 0;
      for (const PlyProperty& p : e.properties) rowBytes += p.isList ? p.countBytes : p.valueBytes;
      minimumBytes += static_cast<long double>(rowBytes) * static_cast<long double>(e.count);
    }
    if (minimumBytes > static_cast<long double>(body.size()))
      throw InputError(path, "file is shorter than its PLY header says (truncated file?)");
    // Walk the rows: a list's length is data, and the reader allocates it before reading.
    const bool bigEndian = format == "binary_big_endian";
    std::size_t at = 0;
    auto readCount = [&](int bytes) {
      std::uint64_t value = 0;
      for (int b = 0; b < bytes; ++b) {
        const std::uint64_t byte = static_cast<unsigned char>(body[at + std::size_t(b)]);
        value |= byte << (8 * (bigEndian ? bytes - 1 - b : b));
      }
      at += std::size_t(bytes);
      return value;
    };
    for (const PlyElement& e : elements)
      for (unsigned long long row = 0; row < e.count; ++row)
        for (const PlyProperty& p : e.properties) {
          auto truncated = [&] {
            return InputError(path, "file ends inside " + e.name + " " + std::to_string(row) + " of " +
                                        std::to_string(e.count) + " (truncated file?)");
          };
          if (!p.isList) {
            if (body.size() - at < std::size_t(p.valueBytes)) throw truncated();
            at += std::size_t(p.valueBytes);
            continue;
          }
          if (body.size() - at < std::size_t(p.countBytes)) throw truncated();
          const std::uint64_t length = readCount(p.countBytes);
          if (length > limits::kFaceCorners)
            overLimit(path, e.name + " " + std::to_string(row) + ": ", length, "list entries",
                      limits::kFaceCorners, "kFaceCorners");
          if (body.size() - at < length * std::uint64_t(p.valueBytes)) throw truncated();
          at += std::size_t(length) * std::size_t(p.valueBytes);
        }
    return {};  // values and indices are checked by the importer
  }
  if (format != "ascii") throw InputError(path, "unknown PLY format '" + format + "'");
  rejectBinary(path, body, "PLY");

  // ASCII body: tokens in element order; lines only matter for messages.
  LineReader bodyLines(body);
  const std::size_t headerLines = lines.lineNumber();
  std::string_view rest;
  auto next = [&](std::string_view& value) {
    while (!nextToken(rest, value)) {
      if (!bodyLines.next(rest)) return false;
    }
    return true;
  };
  auto here = [&] { return atLine(headerLines + bodyLines.lineNumber()); };
  for (const PlyElement& e : elements) {
    const bool isVertex = &e == vertexElement;
    const bool isFace = e.name == "face";
    for (unsigned long long row = 0; row < e.count; ++row) {
      for (const PlyProperty& p : e.properties) {
        auto truncated = [&] {
          return InputError(path, "file ends inside " + e.name + " " + std::to_string(row) + " of " +
                                      std::to_string(e.count) + " (truncated file?)");
        };
        if (!p.isList) {
          double value = 0.0;
          if (!next(token)) throw truncated();
          if (!parseNumber(token, value))
            throw InputError(path, here() + e.name + " " + std::to_string(row) + ": " + quoted(token) +
                                       " is not a number");
          if (isVertex && (p.name == "x" || p.name == "y" || p.name == "z") && !representable(value))
            throw InputError(path, here() + "vertex " + std::to_string(row) + " has a non-finite coordinate");
          continue;
        }
        long long length = 0;
        if (!next(token)) throw truncated();
        if (!parseInteger(token, length) || length < 0)
          throw InputError(path, here() + e.name + " " + std::to_string(row) + ": bad list length " +
                                     quoted(token));
        if (std::uint64_t(length) > limits::kFaceCorners)
          overLimit(path, here() + e.name + " " + std::to_string(row) + ": ", length, "list entries",
                    limits::kFaceCorners, "kFaceCorners");
        const bool isIndexList = isFace && (p.name == "vertex_indices" || p.name == "vertex_index");
        for (long long i = 0; i < length; ++i) {
          if (!next(token)) throw truncated();
          if (!isIndexList) continue;
          long long index = 0;
          if (!parseInteger(token, index))
            throw InputError(path, here() + "face corner " + quoted(token) + " is not a vertex index");
          if (index < 0 || static_cast<unsigned long long>(index) >= vertexCount)
            throw InputError(path, here() + outOfRange(index, vertexCount));
        }
      }
    }
  }
  return {true, static_cast<std::size_t>(vertexCount)};
}

bool isBinaryStl(std::string_view bytes) {
  if (bytes.size() < 84) return false;
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);  // little-endian, as is every machine we run on
  return bytes.size() == 84 + 50ull * count;
}

ScanResult scanStl(const std::string& path, std::string_view bytes) {
  if (isBinaryStl(bytes)) {
    // The reader drops a facet with a NaN corner without a word: find it first.
    const std::size_t facets = (bytes.size() - 84) / 50;
    for (std::size_t f = 0; f < facets; ++f) {
      for (int corner = 0; corner < 3; ++corner) {
        float xyz[3];
        std::memcpy(xyz, bytes.data() + 84 + 50 * f + 12 + 12 * corner, sizeof xyz);
        if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
          throw InputError(path, "triangle " + std::to_string(f) + ", vertex " + std::to_string(corner) +
                                     " has a non-finite coordinate");
      }
    }
    return {};
  }
  std::string_view start = bytes, token;
  if (!nextToken(start, token) || token != "solid")
    throw InputError(path, "not an STL file (neither ASCII 'solid ...' nor binary: its size does not "
                           "match its triangle count)");
  if (bytes.find_first_of(std::string_view("\0\v\f", 3)) != std::string_view::npos)
    throw InputError(path, "not a valid STL file: binary data, but its size does not match a binary "
                           "STL's triangle count (truncated file?)");
  LineReader lines(bytes);
  std::string_view line;
  std::size_t facets = 0, corners = 0;
  bool insideFacet = false;
  while (lines.next(line)) {
    std::string_view rest = line;
    if (!nextToken(rest, token)) continue;
    if (token == "facet") {
      insideFacet = true;
      ++facets;
      corners = 0;
    } else if (token == "vertex") {
      for (int axis = 0; axis < 3; ++axis) {
        double value = 0.0;
        if (!nextToken(rest, token))
          throw InputError(path, atLine(lines.lineNumber()) + "vertex has fewer than three coordinates");
        if (!parseNumber(token, value))
          throw InputError(path, atLine(lines.lineNumber()) + quoted(token) + " is not a number");
        if (!representable(value))
          throw InputError(path, atLine(lines.lineNumber()) + "triangle " + std::to_string(facets - 1) +
                                     " has a non-finite coordinate");
      }
      ++corners;
    } else if (token == "endfacet") {
      if (corners != 3)
        throw InputError(path, atLine(lines.lineNumber()) + "facet has " + std::to_string(corners) +
                                   " vertices, 3 needed");
      insideFacet = false;
    }
  }
  if (insideFacet)
    throw InputError(path, "file ends inside facet " + std::to_string(facets - 1) + " (truncated file?)");
  return {};
}

// ---------------------------------------------------------------------------------------
// The importer: what the readers call. Keeps faces in file order, fan-triangulated.

class CollectingImporter : public OpenMesh::IO::BaseImporter {
 public:
  std::vector<glm::dvec3> vertices;  // file frame
  std::vector<glm::uvec3> triangles;
  std::string firstProblem;  // set on the first bad face index

  using VertexHandle = OpenMesh::VertexHandle;
  using FaceHandle = OpenMesh::FaceHandle;
  using HalfedgeHandle = OpenMesh::HalfedgeHandle;
  using EdgeHandle = OpenMesh::EdgeHandle;
  using Status = OpenMesh::Attributes::StatusInfo;
  using Vec2f = OpenMesh::Vec2f;
  using Vec3f = OpenMesh::Vec3f;
  using Vec3d = OpenMesh::Vec3d;
  using Vec4f = OpenMesh::Vec4f;
  using Vec3uc = OpenMesh::Vec3uc;
  using Vec4uc = OpenMesh::Vec4uc;

  VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p[0], p[1], p[2])); }
  VertexHandle add_vertex(const Vec3d& p) override {
    // Unscanned variants (binary PLY, OFF and STL) are held to the limits here too.
    if (vertices.size() >= limits::kMeshVertices) {
      if (firstProblem.empty())
        firstProblem = "more than " + std::to_string(limits::kMeshVertices) + " vertices (limit kMeshVertices)";
      return VertexHandle(-1);
    }
    vertices.emplace_back(p[0], p[1], p[2]);
    return VertexHandle(static_cast<int>(vertices.size() - 1));
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3d(0.0, 0.0, 0.0)); }
  void set_point(VertexHandle v, const Vec3f& p) override {
    if (v.is_valid() && std::size_t(v.idx()) < vertices.size()) vertices[v.idx()] = glm::dvec3(p[0], p[1], p[2]);
  }

  FaceHandle add_face(const VHandles& corners) override {
    const std::size_t face = faceCount_++;
    for (const VertexHandle& v : corners) {
      if (v.idx() < 0 || std::size_t(v.idx()) >= vertices.size()) {
        if (firstProblem.empty())
          firstProblem = "face " + std::to_string(face) + ": " + outOfRange(v.idx(), vertices.size());
        return FaceHandle(static_cast<int>(face));
      }
    }
    if (triangles.size() + corners.size() > limits::kMeshTriangles) {
      if (firstProblem.empty())
        firstProblem = "more than " + std::to_string(limits::kMeshTriangles) + " triangles (limit kMeshTriangles)";
      return FaceHandle(static_cast<int>(face));
    }
    for (std::size_t i = 1; i + 1 < corners.size(); ++i)  // fan, in file order
      triangles.emplace_back(corners[0].idx(), corners[i].idx(), corners[i + 1].idx());
    return FaceHandle(static_cast<int>(face));
  }

  std::size_t n_vertices() const override { return vertices.size(); }
  std::size_t n_faces() const override { return faceCount_; }
  std::size_t n_edges() const override { return 0; }
  void reserve(unsigned int vertexCount, unsigned int, unsigned int faceCount) override {
    // Header counts are untrusted: cap what we reserve up front.
    vertices.reserve(std::min<std::size_t>(vertexCount, limits::kMeshVertices));
    triangles.reserve(std::min<std::size_t>(faceCount, limits::kMeshTriangles));
  }

  // Attributes clamber does not use.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const Status&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const Status&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const Status&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const Status&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  std::size_t faceCount_ = 0;
};

// An input stream over bytes already in memory (istringstream would copy them). Seekable:
// the OBJ reader makes two passes.
class MemoryStreamBuffer : public std::streambuf {
 public:
  explicit MemoryStreamBuffer(const std::string& bytes) {
    char* begin = const_cast<char*>(bytes.data());  // get area only: never written
    setg(begin, begin, begin + bytes.size());
  }

 protected:
  pos_type seekoff(off_type offset, std::ios_base::seekdir direction, std::ios_base::openmode) override {
    const off_type base = direction == std::ios_base::beg ? 0
                          : direction == std::ios_base::cur ? gptr() - eback()
                                                            : egptr() - eback();
    const off_type target = base + offset;
    if (target < 0 || target > egptr() - eback()) return pos_type(off_type(-1));
    setg(eback(), eback() + target, egptr());
    return pos_type(target);
  }
  pos_type seekpos(pos_type position, std::ios_base::openmode mode) override {
    return seekoff(off_type(position), std::ios_base::beg, mode);
  }
};

// Text with every '#'-to-end-of-line comment blanked out (line numbers kept).
std::string withoutComments(const std::string& text) {
  if (text.find('#') == std::string::npos) return text;
  std::string result = text;
  bool inComment = false;
  for (char& c : result) {
    if (c == '#') inComment = true;
    else if (c == '\n') inComment = false;
    if (inComment) c = ' ';
  }
  return result;
}

std::string lowerExtension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// OBJ lines naming other files (mtllib, and call/csh of old OBJ dialects) blanked out,
// line numbers kept: OpenMesh's reader opens a material file wherever mtllib points
// (/dev/zero: read forever), and clamber needs no materials. Reading never follows a path
// a file names.
std::string withoutFileReferences(const std::string& text) {
  std::string result;
  LineReader lines(text);
  std::string_view line;
  std::size_t lineStart = 0;
  while (lines.next(line)) {
    std::string_view rest = line, token;
    if (nextToken(rest, token) && (token == "mtllib" || token == "call" || token == "csh")) {
      if (result.empty()) result = text;
      std::fill(result.begin() + long(lineStart), result.begin() + long(lineStart + line.size()), ' ');
    }
    lineStart += line.size() + 1;
  }
  return result;  // empty: nothing to blank
}

}  // namespace

// ---------------------------------------------------------------------------------------

TriangleMesh loadMesh(const std::string& path, const WorldFrame& frame) {
  if (!(frame.scale >= limits::kScaleMin && frame.scale <= limits::kScaleMax))
    throw InputError(path, "scale must be in [1e-6, 1e6], got " + nlohmann::json(frame.scale).dump());
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "file not found");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a mesh file");
  const std::string extension = lowerExtension(path);
  if (extension.empty()) throw InputError(path, "no file extension (OBJ, OFF, PLY and STL are read)");
  if (extension != "obj" && extension != "off" && extension != "ply" && extension != "stl")
    throw InputError(path, "unknown mesh format '." + extension + "' (OBJ, OFF, PLY and STL are read)");
  return loadMeshFromBytes(readInputFile(path, limits::kMeshFileBytes, "mesh file"), extension, path, frame);
}

TriangleMesh loadMeshFromBytes(const std::string& bytes, const std::string& extension, const std::string& path,
                               const WorldFrame& frame) {
  if (!(frame.scale >= limits::kScaleMin && frame.scale <= limits::kScaleMax))
    throw InputError(path, "scale must be in [1e-6, 1e6], got " + nlohmann::json(frame.scale).dump());
  if (extension != "obj" && extension != "off" && extension != "ply" && extension != "stl")
    throw InputError(path, "unknown mesh format '." + extension + "' (OBJ, OFF, PLY and STL are read)");
  if (bytes.size() > limits::kMeshFileBytes) throw InputError(path, "mesh file is over the limit (kMeshFileBytes)");
  if (bytes.empty()) throw InputError(path, "file is empty");

  ScanResult scan;
  if (extension == "obj") scan = scanObj(path, bytes);
  else if (extension == "off") scan = scanOff(path, bytes);
  else if (extension == "ply") scan = scanPly(path, bytes);
  else scan = scanStl(path, bytes);

  CollectingImporter importer;
  {
    // OpenMesh's reader singletons keep per-read state (the OBJ reader's materials), and
    // its log streams are global: one reader at a time, and silence them (our message is
    // the one line the user sees).
    static std::mutex readerMutex;
    std::lock_guard<std::mutex> lock(readerMutex);
    static std::once_flag silenced;
    std::call_once(silenced, [] {
      omerr().disable();
      omlog().disable();
      omout().disable();
    });
    OpenMesh::IO::Options options;
    if (extension == "stl" && isBinaryStl(bytes)) options += OpenMesh::IO::Options::Binary;
    // OpenMesh's OFF reader stops at '#' comment lines after the header; ours skips them.
    const std::string rewritten = extension == "off" && scan.checked ? withoutComments(bytes)
                                  : extension == "obj"                ? withoutFileReferences(bytes)
                                                                      : std::string();
    MemoryStreamBuffer buffer(rewritten.empty() ? bytes : rewritten);
    std::istream stream(&buffer);
    bool read = false;
    try {
      read = OpenMesh::IO::IOManager().read(stream, extension, importer, options);
    } catch (const std::bad_alloc&) {
      throw InputError(path, "too large to load (out of memory)");
    } catch (const std::exception& e) {
      throw InputError(path, std::string("cannot be read: ") + e.what());
    }
    if (!read) {
      std::string format = extension;
      for (char& c : format) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      throw InputError(path, "not a readable " + format + " file (truncated or corrupt?)");
    }
  }
  if (!importer.firstProblem.empty()) throw InputError(path, importer.firstProblem);
  if (scan.checked && importer.vertices.size() != scan.vertexCount)
    throw InputError(path, "reader found " + std::to_string(importer.vertices.size()) + " of " +
                               std::to_string(scan.vertexCount) + " vertices (unsupported syntax?)");

  TriangleMesh mesh;
  mesh.vertices.reserve(importer.vertices.size());
  for (std::size_t v = 0; v < importer.vertices.size(); ++v) {
    const glm::dvec3 p = frame.toInternal(importer.vertices[v]);
    const double largest = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    if (std::isfinite(largest) && largest > limits::kCoordinateMetres)
      throw InputError(path, "vertex " + std::to_string(v) + " lies beyond the coordinate limit of 1e6 m" +
                                 (frame.scale != 1.0 ? " after scaling" : "") + " (kCoordinateMetres)");
    if (!representable(p.x) || !representable(p.y) || !representable(p.z))
      throw InputError(path, "vertex " + std::to_string(v) + " has a non-finite coordinate" +
                                 (std::isfinite(importer.vertices[v].x) && std::isfinite(importer.vertices[v].y) &&
                                          std::isfinite(importer.vertices[v].z)
                                      ? " after scaling"
                                      : ""));
    mesh.vertices.emplace_back(p);
  }
  mesh.triangles = std::move(importer.triangles);
  if (mesh.triangles.empty())
    throw InputError(path, mesh.vertices.empty() ? "no vertices and no triangles (not a " + extension + " mesh?)"
                                                 : "no triangles (" + std::to_string(mesh.vertices.size()) +
                                                       " vertices, no faces)");
  return mesh;
}

// ---------------------------------------------------------------------------------------
// Validation. Edges and triangles become integer keys that are sorted, then counted in
// runs: O(n log n) with tiny constants, no adjacency structure.

namespace {

// LSD radix sort on the low `keyBits` bits, 16 bits per pass.
void radixSort(std::vector<std::uint64_t>& keys, int keyBits) {
  std::vector<std::uint64_t> buffer(keys.size());
  for (int shift = 0; shift < keyBits; shift += 16) {
    std::vector<std::size_t> offsets(1u << 16, 0);
    for (std::uint64_t k : keys) ++offsets[(k >> shift) & 0xFFFF];
    std::size_t sum = 0;
    for (std::size_t& o : offsets) {
      const std::size_t count = o;
      o = sum;
      sum += count;
    }
    for (std::uint64_t k : keys) buffer[offsets[(k >> shift) & 0xFFFF]++] = k;
    keys.swap(buffer);
  }
}

int bitsFor(std::size_t count) {
  int bits = 1;
  while (bits < 64 && (std::uint64_t(1) << bits) < count) ++bits;
  return bits;
}

// Sorts keys of `keyBits` significant bits: radix when that is few passes, else std::sort.
void sortKeys(std::vector<std::uint64_t>& keys, int keyBits) {
  if (keys.size() > 4096 && keyBits <= 48) radixSort(keys, keyBits);
  else std::sort(keys.begin(), keys.end());
}

// Calls visit(runLength) for each run of equal values in a sorted range.
template <class Iterator, class Visit>
void forEachRun(Iterator begin, Iterator end, Visit visit) {
  for (Iterator run = begin; run != end;) {
    Iterator next = run;
    while (next != end && *next == *run) ++next;
    visit(static_cast<std::size_t>(next - run));
    run = next;
  }
}

}  // namespace

MeshReport analyseMesh(const TriangleMesh& mesh) {
  MeshReport report;
  report.vertexCount = mesh.vertices.size();
  report.triangleCount = mesh.triangles.size();

  std::vector<bool> finite(mesh.vertices.size());
  bool anyFinite = false;
  glm::vec3 lo(0.0f), hi(0.0f);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const glm::vec3& p = mesh.vertices[v];
    finite[v] = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    if (!finite[v]) {
      ++report.nonFiniteVertices;
      continue;
    }
    lo = anyFinite ? glm::min(lo, p) : p;
    hi = anyFinite ? glm::max(hi, p) : p;
    anyFinite = true;
  }
  report.boundsMin = lo;
  report.boundsMax = hi;

  const std::size_t vertexCount = mesh.vertices.size();
  const int indexBits = bitsFor(vertexCount);
  std::vector<std::uint64_t> edgeKeys;
  edgeKeys.reserve(3 * mesh.triangles.size());
  std::vector<std::array<std::uint32_t, 3>> corners;  // sorted corner sets, for duplicates
  corners.reserve(mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles) {
    if (t.x >= vertexCount || t.y >= vertexCount || t.z >= vertexCount) {
      ++report.degenerateTriangles;  // only a hand-built mesh can get here; loadMesh refuses
      continue;
    }
    std::array<std::uint32_t, 3> c{t.x, t.y, t.z};
    std::sort(c.begin(), c.end());
    corners.push_back(c);
    if (c[0] == c[1] || c[1] == c[2]) {
      ++report.degenerateTriangles;  // repeated index: no edges of its own
      continue;
    }
    if (finite[t.x] && finite[t.y] && finite[t.z]) {
      // Zero area: height below 1e-7 of the longest edge, float rounding of collinear points.
      const glm::dvec3 a(mesh.vertices[t.x]), b(mesh.vertices[t.y]), d(mesh.vertices[t.z]);
      const double longest =
          std::max({glm::dot(b - a, b - a), glm::dot(d - b, d - b), glm::dot(a - d, a - d)});
      const double twiceArea = glm::length(glm::cross(b - a, d - a));
      if (twiceArea <= 1e-7 * longest) ++report.degenerateTriangles;
    }
    edgeKeys.push_back((std::uint64_t(c[0]) << indexBits) | c[1]);
    edgeKeys.push_back((std::uint64_t(c[1]) << indexBits) | c[2]);
    edgeKeys.push_back((std::uint64_t(c[0]) << indexBits) | c[2]);
  }

  sortKeys(edgeKeys, 2 * indexBits);
  forEachRun(edgeKeys.begin(), edgeKeys.end(), [&](std::size_t uses) {
    if (uses == 1) ++report.boundaryEdges;
    else if (uses >= 3) ++report.nonManifoldEdges;
  });

  auto countDuplicates = [&](std::size_t sameSet) { report.duplicateTriangles += sameSet - 1; };
  if (3 * indexBits <= 64) {
    std::vector<std::uint64_t> keys;
    keys.reserve(corners.size());
    for (const auto& c : corners)
      keys.push_back((((std::uint64_t(c[0]) << indexBits) | c[1]) << indexBits) | c[2]);
    corners = {};
    sortKeys(keys, 3 * indexBits);
    forEachRun(keys.begin(), keys.end(), countDuplicates);
  } else {
    std::sort(corners.begin(), corners.end());
    forEachRun(corners.begin(), corners.end(), countDuplicates);
  }
  return report;
}

std::vector<std::string> MeshReport::problems() const {
  std::vector<std::string> lines;
  auto plural = [](std::size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  if (triangleCount == 0) lines.push_back("no triangles");
  if (nonFiniteVertices > 0)
    lines.push_back(plural(nonFiniteVertices, "vertex has", "vertices have") + " a non-finite coordinate");
  if (degenerateTriangles > 0)
    lines.push_back(plural(degenerateTriangles, "degenerate triangle", "degenerate triangles") +
                    " (zero area or a repeated vertex)");
  if (duplicateTriangles > 0)
    lines.push_back(plural(duplicateTriangles, "duplicate triangle", "duplicate triangles") +
                    " (same vertices as an earlier one)");
  if (boundaryEdges > 0)
    lines.push_back(plural(boundaryEdges, "boundary edge", "boundary edges") +
                    " (open surface: normal for terrains and rooms)");
  if (nonManifoldEdges > 0)
    lines.push_back(plural(nonManifoldEdges, "non-manifold edge", "non-manifold edges") +
                    " (shared by three or more triangles)");
  if (downFacingUnderOpenSky > 0)
    lines.push_back(plural(downFacingUnderOpenSky, "face faces", "faces face") +
                    " down with open space above (wound the wrong way?): grasp extraction orients them by free space");
  return lines;
}

void saveObj(const TriangleMesh& mesh, const std::string& path) {
  std::string text;
  text.reserve(40 * mesh.vertices.size() + 30 * mesh.triangles.size());
  char number[64];
  auto append = [&](float value) {
    // Shortest text that reads back as the same float.
    const auto result = std::to_chars(number, number + sizeof number, value);
    text.append(number, result.ptr);
  };
  for (const glm::vec3& v : mesh.vertices) {
    text += "v ";
    append(v.x);
    text += ' ';
    append(v.y);
    text += ' ';
    append(v.z);
    text += '\n';
  }
  for (const glm::uvec3& t : mesh.triangles) {
    text += "f " + std::to_string(t.x + 1) + ' ' + std::to_string(t.y + 1) + ' ' + std::to_string(t.z + 1) + '\n';
  }
  writeTextAtomically(path, text);
}

}  // namespace clamber
