#include "geometry/InputFile.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "geometry/Error.h"
#include "geometry/Limits.h"

namespace clamber {

namespace {

std::string mebibytes(std::uint64_t bytes) {
  char text[48];
  std::snprintf(text, sizeof text, "%.0f MiB", double(bytes) / double(1 << 20));
  return text;
}

std::size_t lineOf(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + std::size_t(std::count(text.begin(), text.begin() + long(offset), '\n'));
}

// The index of the quote that closes the JSON string opening at text[open] (text.size()
// when unclosed): every scan below skips strings, whose brackets and digits are text.
std::size_t closingQuote(const std::string& text, std::size_t open) {
  std::size_t i = open + 1;
  while (i < text.size() && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
  return std::min(i, text.size());
}

// nlohmann's number-overflow error carries no position: find the first number literal
// outside strings that does not fit a double, for the user's line number.
std::string findOverflowingNumber(const std::string& text, std::size_t& line) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      i = closingQuote(text, i);
      continue;
    }
    if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      std::size_t end = i + 1;
      while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) ||
                                   std::strchr("+-.eE", text[end])))
        ++end;
      const std::string literal = text.substr(i, end - i);
      errno = 0;
      const double value = std::strtod(literal.c_str(), nullptr);
      if (errno == ERANGE && std::isinf(value)) {
        line = lineOf(text, i);
        return literal.size() > 24 ? literal.substr(0, 24) + "..." : literal;
      }
      i = end - 1;
    }
  }
  line = 0;
  return {};
}

// The deepest nesting of arrays and objects in `text`, outside strings. A linear pre-scan:
// nlohmann's parser callback would do it too, but its DOM builder then rescans the parent
// container at every closing brace (quadratic: a 10^5-frame motion took 20 s to refuse).
int jsonNestingDepth(const std::string& text) {
  int depth = 0, deepest = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      i = closingQuote(text, i);
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

std::string readInputFile(const std::string& path, std::uint64_t maxBytes, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(path, "cannot open " + what + " (no such file)");
  if (fs::is_directory(status)) throw InputError(path, "is a folder, not a " + what);
  // A device (/dev/zero, /dev/urandom) never ends: refused at once. Pipes are read up to the limit.
  if (fs::is_character_file(status) || fs::is_block_file(status))
    throw InputError(path, "is a device, not a regular file (" + what + ")");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw InputError(path, "cannot open " + what + " (" + std::strerror(errno) + ")");
  std::string bytes;
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > maxBytes)
      throw InputError(path, what + " is " + std::to_string(size) + " bytes, over the limit of " +
                                 std::to_string(maxBytes) + " (" + mebibytes(maxBytes) + ")");
    if (!ec) bytes.reserve(std::size_t(size));
  }
  // Chunked, whatever the reported size: devices and pipes report 0 and never end.
  char chunk[1 << 16];
  while (true) {
    const std::size_t got = std::fread(chunk, 1, sizeof chunk, file.get());
    if (got > 0) {
      if (bytes.size() + got > maxBytes)
        throw InputError(path, what + " is over the limit of " + std::to_string(maxBytes) +
                                   " bytes (" + mebibytes(maxBytes) + ")");
      bytes.append(chunk, got);
    }
    if (got < sizeof chunk) {
      if (std::ferror(file.get())) throw InputError(path, "read error in " + what);
      break;
    }
  }
  return bytes;
}

nlohmann::ordered_json parseJsonDocument(const std::string& text, const std::string& path) {
  using Json = nlohmann::ordered_json;
  if (jsonNestingDepth(text) > limits::kJsonDepth)
    throw InputError(path, "JSON nested deeper than " + std::to_string(limits::kJsonDepth) +
                               " levels (limit kJsonDepth)");
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(path, "line " + std::to_string(lineOf(text, e.byte)) + ": malformed JSON");
  } catch (const Json::out_of_range& e) {
    std::size_t line = 0;
    const std::string literal = findOverflowingNumber(text, line);
    if (!literal.empty())
      throw InputError(path, "line " + std::to_string(line) + ": number " + literal +
                                 " is out of range (beyond +-1.8e308)");
    throw InputError(path, "a number is out of range");
  } catch (const Json::exception&) {
    throw InputError(path, "malformed JSON");
  }
}

nlohmann::ordered_json readJsonFile(const std::string& path, const std::string& what) {
  return parseJsonDocument(readInputFile(path, limits::kJsonFileBytes, what), path);
}

}  // namespace clamber
