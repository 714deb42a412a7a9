// Automatic grasp points from surface geometry (paper 3; method and figures in docs/grasps.md).
//
// 3D, in three passes over plain arrays (no halfedge structure: it must take ~1 s for 1M triangles):
//  1. load: a world-aligned XZ lattice at `spacing`, each lattice point projected vertically onto
//     the up-facing triangles above which it lies; kept when a foot fits around it on the same
//     surface and nothing is within freeHeight above it (triangles steeper than the slope limit
//     but inside the friction cone give friction holds the same way). Vertical "column" queries
//     go through an XZ bucket grid of all non-vertical triangles.
//  2. edges: vertices welded by exact position, edges keyed by sorted vertex pairs; a convex,
//     roughly horizontal edge whose normals differ by more than edgeAngleDeg, free on both sides
//     for a hand, is pendent, or hybrid when a foot, or at least a toe, fits on its upper face
//     beside it. Blunter convex edges are walked across (face to face, in the plane normal to
//     the edge) over rimWidth: a rounded or chamfered rim holds at its middle.
//  3. bars: connected closed parts thin across their long (PCA) axis give pendent points along
//     their underside (round bars have no sharp edges).
// Then points closer than mergeFraction * spacing are merged (hybrid > pendent > load).
// Last, lips (docs/grasps.md, pass 5): convex roughly horizontal edges where, over a hand's
// neighbourhood walked across the surface, a slab's underside (facing down) meets its side,
// with lipHangRoom of free space below: pendent points to hang from, after all the others
// (so their indices stay).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>

#include <glm/geometric.hpp>

#include "geometry/Collision.h"
#include "geometry/Error.h"
#include "geometry/Grasps.h"
#include "geometry/Orientation.h"

namespace clamber {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
// More lattice samples than this means the spacing is far too small for the mesh.
constexpr double kMaxLatticeSamples = 5e7;

void checkParams(const GraspParams& p) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("grasp parameters: ") + what);
  };
  require(p.slopeLimitDeg > 0 && p.slopeLimitDeg < 90, "slopeLimitDeg must be in (0, 90)");
  require(p.frictionConeDeg >= p.slopeLimitDeg && p.frictionConeDeg < 90, "frictionConeDeg must be in [slopeLimitDeg, 90)");
  require(p.spacing > 0 && std::isfinite(p.spacing), "spacing must be > 0");
  require(p.footLength > 0 && p.footWidth > 0 && std::isfinite(p.footLength) && std::isfinite(p.footWidth),
          "footLength and footWidth must be > 0");
  require(p.toeLength > 0 && p.toeLength <= p.footLength, "toeLength must be in (0, footLength]");
  require(p.footHeightTolerance > 0, "footHeightTolerance must be > 0");
  require(p.footLift > 0, "footLift must be > 0");
  require(p.freeHeight > p.footLift && std::isfinite(p.freeHeight), "freeHeight must exceed footLift");
  require(p.handWidth > 0 && std::isfinite(p.handWidth), "handWidth must be > 0");
  require(p.edgeAngleDeg > 0 && p.edgeAngleDeg < 180, "edgeAngleDeg must be in (0, 180)");
  require(p.rimWidth > 0 && p.rimWidth <= 0.5, "rimWidth must be in (0, 0.5] m");
  require(p.edgeMaxRise >= 0 && p.edgeMaxRise <= 1, "edgeMaxRise must be in [0, 1]");
  require(p.barMaxThickness > 0 && std::isfinite(p.barMaxThickness), "barMaxThickness must be > 0");
  require(p.barMinLength >= 0 && std::isfinite(p.barMinLength), "barMinLength must be >= 0");
  require(p.mergeFraction > 0 && p.mergeFraction <= 1, "mergeFraction must be in (0, 1]");
  require(p.lipHangRoom > 0 && std::isfinite(p.lipHangRoom), "lipHangRoom must be > 0");
}

// Score of an edge hold from the cosine between its faces' normals: 0.5 .. 0.9, highest
// from 90 degrees on; below a bar's 1.0, so a bar's centre line wins over its own edges.
double edgeHoldScore(double cosAngle) {
  const double angle = std::acos(std::clamp(cosAngle, -1.0, 1.0));
  return 0.5 + 0.4 * std::min(1.0, angle / (0.5 * kPi));
}

int typePriority(GraspType type) {
  switch (type) {
    case GraspType::Hybrid: return 2;
    case GraspType::Pendent: return 1;
    case GraspType::Load: return 0;
  }
  return 0;
}

// Lattice values (i + 1/2) * spacing in [lo, hi): offset by half a spacing so that geometry
// aligned to round coordinates does not put samples exactly on its edges.
template <class F>
void forLatticeValues(double lo, double hi, double spacing, F&& f) {
  const double first = std::ceil(lo / spacing - 0.5);
  for (double i = first;; i += 1.0) {
    const double c = (i + 0.5) * spacing;
    if (c >= hi) break;
    if (c >= lo) f(c);
  }
}

// Cell keys of a uniform 3D grid, 21 bits per axis (wrapping far out only costs extra
// comparisons, never a wrong answer: distances are always checked).
std::uint64_t cellKey(std::int64_t i, std::int64_t j, std::int64_t k) {
  return (static_cast<std::uint64_t>(i & 0x1FFFFF) << 42) | (static_cast<std::uint64_t>(j & 0x1FFFFF) << 21) |
         static_cast<std::uint64_t>(k & 0x1FFFFF);
}

// Keeps the best of points closer than `radius` (greedy in priority order: hybrid, pendent,
// load, then score), then restores the generation order. Points are bucketed once, sorted
// by cell, with an open-addressing table from cell to its run (unordered_map was the
// slowest step on a million-triangle mesh).
std::vector<GraspPoint> mergeClosePoints(const std::vector<GraspPoint>& points, double radius) {
  const std::size_t count = points.size();
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const int pa = typePriority(points[a].type), pb = typePriority(points[b].type);
    if (pa != pb) return pa > pb;
    return points[a].score > points[b].score;
  });
  auto cellOf = [radius](double x) { return static_cast<std::int64_t>(std::floor(x / radius)); };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> byCell(count);
  for (std::uint32_t i = 0; i < count; ++i)
    byCell[i] = {cellKey(cellOf(points[i].p.x), cellOf(points[i].p.y), cellOf(points[i].p.z)), i};
  std::sort(byCell.begin(), byCell.end());

  struct Slot {
    std::uint64_t key = ~0ull;  // keys use 63 bits: ~0 is free
    std::uint32_t begin = 0, end = 0;
  };
  int tableBits = 4;
  while ((std::size_t{1} << tableBits) < 2 * count) ++tableBits;
  const std::size_t tableSize = std::size_t{1} << tableBits;
  std::vector<Slot> table(tableSize);
  auto slotOf = [&](std::uint64_t key) {
    // Fibonacci hashing: the high bits of the product mix all three cell coordinates.
    std::size_t s = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - tableBits));
    while (table[s].key != ~0ull && table[s].key != key) s = (s + 1) & (tableSize - 1);
    return s;
  };
  for (std::size_t b = 0; b < count;) {
    std::size_t e = b + 1;
    while (e < count && byCell[e].first == byCell[b].first) ++e;
    Slot& slot = table[slotOf(byCell[b].first)];
    slot = {byCell[b].first, static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)};
    b = e;
  }

  // Most points have no kept neighbour: a dense XZ map of the cells holding a kept point
  // answers that without touching the table (when the area allows one of <= 16M cells).
  std::int64_t minI = 0, minK = 0, mapColumns = 0, mapRows = 0;
  if (count > 0) {
    std::int64_t maxI = 0, maxK = 0;
    minI = maxI = cellOf(points[0].p.x);
    minK = maxK = cellOf(points[0].p.z);
    for (const GraspPoint& g : points) {
      minI = std::min(minI, cellOf(g.p.x)), maxI = std::max(maxI, cellOf(g.p.x));
      minK = std::min(minK, cellOf(g.p.z)), maxK = std::max(maxK, cellOf(g.p.z));
    }
    mapColumns = maxI - minI + 3;  // a border cell on each side
    mapRows = maxK - minK + 3;
    if (static_cast<double>(mapColumns) * static_cast<double>(mapRows) > 16e6) mapColumns = mapRows = 0;
  }
  std::vector<char> keptMap(static_cast<std::size_t>(mapColumns * mapRows), 0);
  auto mapIndex = [&](std::int64_t i, std::int64_t k) {
    return static_cast<std::size_t>((k - minK + 1) * mapColumns + (i - minI + 1));
  };

  std::vector<char> kept(count, 0);
  const double radius2 = radius * radius;
  for (std::uint32_t index : order) {
    const glm::dvec3& p = points[index].p;
    const std::int64_t ci = cellOf(p.x), cj = cellOf(p.y), ck = cellOf(p.z);
    if (!keptMap.empty()) {
      bool anyKeptNear = false;
      for (std::int64_t dk = -1; dk <= 1; ++dk)
        for (std::int64_t di = -1; di <= 1; ++di) anyKeptNear = anyKeptNear || keptMap[mapIndex(ci + di, ck + dk)];
      if (!anyKeptNear) {
        kept[index] = 1;
        keptMap[mapIndex(ci, ck)] = 1;
        continue;
      }
    }
    bool close = false;
    for (std::int64_t di = -1; di <= 1 && !close; ++di)
      for (std::int64_t dj = -1; dj <= 1 && !close; ++dj)
        for (std::int64_t dk = -1; dk <= 1 && !close; ++dk) {
          const Slot& slot = table[slotOf(cellKey(ci + di, cj + dj, ck + dk))];
          if (slot.key == ~0ull) continue;
          for (std::uint32_t e = slot.begin; e < slot.end; ++e) {
            const std::uint32_t other = byCell[e].second;
            if (!kept[other]) continue;
            const glm::dvec3 d = points[other].p - p;
            if (glm::dot(d, d) < radius2) {
              close = true;
              break;
            }
          }
        }
    if (!close) {
      kept[index] = 1;
      if (!keptMap.empty()) keptMap[mapIndex(ci, ck)] = 1;
    }
  }
  std::vector<GraspPoint> out;
  for (std::size_t i = 0; i < count; ++i)
    if (kept[i]) out.push_back(points[i]);
  return out;
}

// ------------------------------------------------------------------------------------------
// 3D

struct Face {
  glm::dvec3 a, b, c;
  glm::dvec3 normal;  // unit, from the winding (outward for an outward-wound solid)
  bool valid = false;
};

// The mesh's triangles as Faces, made on demand from the float vertices: only the normals
// are stored (a full copy in doubles was 100 MB and a tenth of the time on 1M triangles).
class FaceTable {
 public:
  explicit FaceTable(const TriangleMesh& mesh) : mesh_(mesh), normals_(mesh.triangles.size(), glm::dvec3(0.0)) {
    for (std::size_t t = 0; t < normals_.size(); ++t) {
      const Face f = corners(t);
      const glm::dvec3 cross = glm::cross(f.b - f.a, f.c - f.a);
      const double length = glm::length(cross);
      if (length > 1e-14 && std::isfinite(length)) normals_[t] = cross / length;
    }
    dropRepeatedFaces();
  }
  std::size_t size() const { return normals_.size(); }
  bool valid(std::size_t t) const { return normals_[t] != glm::dvec3(0.0); }
  const glm::dvec3& normal(std::size_t t) const { return normals_[t]; }
  Face operator[](std::size_t t) const {
    Face f = corners(t);
    f.normal = normals_[t];
    f.valid = valid(t);
    return f;
  }

 private:
  // A face repeated in the file (the same three corner positions, either winding) counts
  // once, as its first copy: copies add no geometry, and every copy lengthened each column
  // query through it (4,000 copies of one triangle took 14 s, quadratic). O(n log n).
  void dropRepeatedFaces() {
    using Key = std::array<float, 9>;
    auto keyOf = [&](std::size_t t) {
      const glm::uvec3& tri = mesh_.triangles[t];
      std::array<glm::vec3, 3> p{mesh_.vertices[tri.x], mesh_.vertices[tri.y], mesh_.vertices[tri.z]};
      std::sort(p.begin(), p.end(), [](const glm::vec3& u, const glm::vec3& v) {
        return std::tie(u.x, u.y, u.z) < std::tie(v.x, v.y, v.z);
      });
      return Key{p[0].x, p[0].y, p[0].z, p[1].x, p[1].y, p[1].z, p[2].x, p[2].y, p[2].z};
    };
    std::vector<std::pair<Key, std::size_t>> keys;
    keys.reserve(normals_.size());
    for (std::size_t t = 0; t < normals_.size(); ++t)
      if (valid(t)) keys.emplace_back(keyOf(t), t);
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i].first == keys[i - 1].first) normals_[keys[i].second] = glm::dvec3(0.0);
  }

  Face corners(std::size_t t) const {
    const glm::uvec3& tri = mesh_.triangles[t];
    Face f;
    f.a = glm::dvec3(mesh_.vertices[tri.x]);
    f.b = glm::dvec3(mesh_.vertices[tri.y]);
    f.c = glm::dvec3(mesh_.vertices[tri.z]);
    return f;
  }
  const TriangleMesh& mesh_;
  std::vector<glm::dvec3> normals_;
};

// Height of the plane of `face` above (x, z); the face must not be vertical.
double heightOnPlane(const Face& face, double x, double z) {
  return face.a.y - (face.normal.x * (x - face.a.x) + face.normal.z * (z - face.a.z)) / face.normal.y;
}

// True when (x, z) lies in the face's XZ projection (edges included, within a hair).
bool insideXZ(const Face& f, double x, double z) {
  const double d1 = (f.b.x - f.a.x) * (z - f.a.z) - (f.b.z - f.a.z) * (x - f.a.x);
  const double d2 = (f.c.x - f.b.x) * (z - f.b.z) - (f.c.z - f.b.z) * (x - f.b.x);
  const double d3 = (f.a.x - f.c.x) * (z - f.c.z) - (f.a.z - f.c.z) * (x - f.c.x);
  const double scale = 1e-12 * (1.0 + std::abs(x) + std::abs(z));
  const bool hasNegative = d1 < -scale || d2 < -scale || d3 < -scale;
  const bool hasPositive = d1 > scale || d2 > scale || d3 > scale;
  return !(hasNegative && hasPositive);
}

// XZ bucket grid of the non-vertical triangles, for vertical ("column") queries.
class ColumnGrid {
 public:
  ColumnGrid(const FaceTable& faces, double preferredCell) : faces_(faces) {
    glm::dvec2 lo(HUGE_VAL), hi(-HUGE_VAL);
    std::size_t count = 0;
    for (std::size_t t = 0; t < faces.size(); ++t) {
      if (!usable(t)) continue;
      const Face f = faces[t];
      ++count;
      for (const glm::dvec3* v : {&f.a, &f.b, &f.c}) {
        lo = glm::min(lo, glm::dvec2(v->x, v->z));
        hi = glm::max(hi, glm::dvec2(v->x, v->z));
      }
    }
    if (count == 0) return;
    origin_ = lo;
    const double extentX = hi.x - lo.x, extentZ = hi.y - lo.y;
    // Enough cells for a few triangles each, never so many that empty cells dominate.
    const double cellBudget = std::max<double>(1024.0, 4.0 * static_cast<double>(count));
    cell_ = std::max({preferredCell, std::sqrt(std::max(extentX * extentZ, 1e-12) / cellBudget),
                      std::max(extentX, extentZ) / cellBudget});
    columns_ = static_cast<int>(std::floor(extentX / cell_)) + 1;
    rows_ = static_cast<int>(std::floor(extentZ / cell_)) + 1;
    start_.assign(static_cast<std::size_t>(columns_) * rows_ + 1, 0);
    auto forCells = [&](const Face& f, auto&& visit) {
      const double minX = std::min({f.a.x, f.b.x, f.c.x}), maxX = std::max({f.a.x, f.b.x, f.c.x});
      const double minZ = std::min({f.a.z, f.b.z, f.c.z}), maxZ = std::max({f.a.z, f.b.z, f.c.z});
      const int i0 = clampColumn(minX), i1 = clampColumn(maxX), k0 = clampRow(minZ), k1 = clampRow(maxZ);
      for (int k = k0; k <= k1; ++k)
        for (int i = i0; i <= i1; ++i) visit(static_cast<std::size_t>(k) * columns_ + i);
    };
    for (std::size_t t = 0; t < faces.size(); ++t)
      if (usable(t)) forCells(faces[t], [&](std::size_t c) { ++start_[c + 1]; });
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    entries_.resize(start_.back());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t t = 0; t < faces.size(); ++t)
      if (usable(t)) forCells(faces[t], [&](std::size_t c) { entries_[fill[c]++] = static_cast<std::uint32_t>(t); });
  }

  // Calls visit(triangle, height) for each non-vertical triangle above or below (x, z).
  template <class F>
  void forColumn(double x, double z, F&& visit) const {
    if (start_.empty()) return;
    const double fi = (x - origin_.x) / cell_, fk = (z - origin_.y) / cell_;
    if (!(fi >= -1e-9 && fk >= -1e-9 && fi < columns_ + 1e-9 && fk < rows_ + 1e-9)) return;
    const std::size_t c = static_cast<std::size_t>(clampRow(z)) * columns_ + clampColumn(x);
    for (std::uint32_t e = start_[c]; e < start_[c + 1]; ++e) {
      const std::uint32_t t = entries_[e];
      const Face f = faces_[t];
      if (insideXZ(f, x, z)) visit(t, heightOnPlane(f, x, z));
    }
  }

 private:
  bool usable(std::size_t t) const { return faces_.valid(t) && std::abs(faces_.normal(t).y) > 1e-6; }
  int clampColumn(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - origin_.x) / cell_)), 0, columns_ - 1);
  }
  int clampRow(double z) const {
    return std::clamp(static_cast<int>(std::floor((z - origin_.y) / cell_)), 0, rows_ - 1);
  }

  const FaceTable& faces_;
  glm::dvec2 origin_{0.0};
  double cell_ = 1.0;
  int columns_ = 0, rows_ = 0;
  std::vector<std::uint32_t> start_;  // CSR offsets per cell
  std::vector<std::uint32_t> entries_;
};

// Cells of the XZ plane near an obstacle: lets foot-room tests skip the segment queries
// on open ground (most of a large terrain), where they cannot hit anything.
class XZMask {
 public:
  // Marks every cell within `margin` of each box [lo, hi] (XZ of the boxes' bounds).
  XZMask(const std::vector<std::pair<glm::dvec2, glm::dvec2>>& boxes, double margin, double preferredCell) {
    if (boxes.empty()) return;
    glm::dvec2 lo(HUGE_VAL), hi(-HUGE_VAL);
    for (const auto& box : boxes) {
      lo = glm::min(lo, box.first - margin);
      hi = glm::max(hi, box.second + margin);
    }
    origin_ = lo;
    cell_ = std::max({preferredCell, std::sqrt((hi.x - lo.x) * (hi.y - lo.y) / 4e6),
                      std::max(hi.x - lo.x, hi.y - lo.y) / 4e6});  // at most ~4M cells
    columns_ = static_cast<int>((hi.x - lo.x) / cell_) + 1;
    rows_ = static_cast<int>((hi.y - lo.y) / cell_) + 1;
    marked_.assign(static_cast<std::size_t>(columns_) * rows_, 0);
    for (const auto& box : boxes) {
      const int i0 = index(box.first.x - margin, origin_.x, columns_), i1 = index(box.second.x + margin, origin_.x, columns_);
      const int k0 = index(box.first.y - margin, origin_.y, rows_), k1 = index(box.second.y + margin, origin_.y, rows_);
      for (int k = k0; k <= k1; ++k)
        std::fill(marked_.begin() + static_cast<std::ptrdiff_t>(k) * columns_ + i0,
                  marked_.begin() + static_cast<std::ptrdiff_t>(k) * columns_ + i1 + 1, char{1});
    }
  }
  // True when a cell overlapping the rectangle [lo, hi] is marked.
  bool anyMarked(const glm::dvec2& lo, const glm::dvec2& hi) const {
    if (marked_.empty()) return false;
    if (hi.x < origin_.x || hi.y < origin_.y || lo.x > origin_.x + columns_ * cell_ || lo.y > origin_.y + rows_ * cell_)
      return false;
    const int i0 = index(lo.x, origin_.x, columns_), i1 = index(hi.x, origin_.x, columns_);
    const int k0 = index(lo.y, origin_.y, rows_), k1 = index(hi.y, origin_.y, rows_);
    for (int k = k0; k <= k1; ++k)
      for (int i = i0; i <= i1; ++i)
        if (marked_[static_cast<std::size_t>(k) * columns_ + i]) return true;
    return false;
  }
  bool marked(double x, double z) const {
    if (marked_.empty()) return false;
    const double fi = (x - origin_.x) / cell_, fk = (z - origin_.y) / cell_;
    if (!(fi >= 0 && fk >= 0 && fi < columns_ && fk < rows_)) return false;
    return marked_[static_cast<std::size_t>(fk) * columns_ + static_cast<std::size_t>(fi)] != 0;
  }

 private:
  int index(double x, double origin, int count) const {
    return std::clamp(static_cast<int>(std::floor((x - origin) / cell_)), 0, count - 1);
  }
  glm::dvec2 origin_{0.0};
  double cell_ = 1.0;
  int columns_ = 0, rows_ = 0;
  std::vector<char> marked_;
};

struct ColumnSample {
  bool supported = false;   // an up-facing triangle within tolerance of the expected height
  double height = 0.0;      // of that triangle
  int face = -1;
  bool inside = false;      // the first surface above faces up: we are inside a solid
  double clearAbove = HUGE_VAL;  // from the lifted point to the first surface above
};

// An edge or bar point before the probes that need the collision world.
struct Candidate {
  GraspPoint grasp;                 // type Pendent, score of the hold
  std::array<glm::dvec3, 2> probes;  // hand-sized probe points that must be free
  int probeCount = 0;
  bool mayBeHybrid = false;         // the upper face is load-bearing: try a foot beside the edge
  glm::dvec3 footPoint{0.0};        // where that foot would stand, on the upper face's plane
  glm::dvec3 inward{0.0};           // unit, in the upper face, from the edge into that face
  glm::dvec3 along{0.0};            // unit edge direction
  // Where the upper face begins (the toe's samples start here) and which face it is: the
  // edge point and its upper face for a sharp edge; the rounded rim's top end otherwise.
  glm::dvec3 toeBase{0.0};
  int upperFace = -1;
};

// One step of a cross-section walk over the surface (roundedRim): the walk crossed the edge
// between two faces at `point`, `arc` metres from the start, turning by `turn` [rad]
// (convex positive, concave negative).
struct Crossing {
  glm::dvec3 point{0.0};
  double arc = 0.0, turn = 0.0;
  int from = -1, to = -1;  // faces before and after
};

class Extractor {
 public:
  Extractor(const TriangleMesh& mesh, const GraspParams& params)
      : mesh_(mesh), params_(params), cosSlope_(std::cos(params.slopeLimitDeg * kDegree)),
        cosFriction_(std::cos(params.frictionConeDeg * kDegree) - GraspParams::kConeCosineTolerance), faces_(mesh) {}

  std::vector<GraspPoint> run() {
    std::vector<GraspPoint> points;
    if (faces_.size() == 0) return points;
    checkLatticeSize();
    points.reserve(static_cast<std::size_t>(1.1 * expectedLoadPoints_) + 1024);
    columns_ = std::make_unique<ColumnGrid>(faces_, 0.5 * params_.spacing);
    weldAndConnect();
    std::vector<Candidate> holds;  // edge and bar points, before their free-space probes
    std::vector<Candidate> lips;   // lip points, likewise
    addEdgeCandidates(holds, lips);
    addBarCandidates(holds);
    // By face, then position: the order (and so the merge) does not depend on how the
    // vertices are numbered or shared.
    std::sort(holds.begin(), holds.end(), [](const Candidate& x, const Candidate& y) {
      if (x.grasp.face != y.grasp.face) return x.grasp.face < y.grasp.face;
      const glm::dvec3 &p = x.grasp.p, &q = y.grasp.p;
      if (p.x != q.x) return p.x < q.x;
      if (p.y != q.y) return p.y < q.y;
      return p.z < q.z;
    });
    std::sort(lips.begin(), lips.end(), [](const Candidate& x, const Candidate& y) {
      const glm::dvec3 &p = x.grasp.p, &q = y.grasp.p;
      if (p.x != q.x) return p.x < q.x;
      if (p.y != q.y) return p.y < q.y;
      return p.z < q.z;
    });
    buildCollisionWorld(holds, lips);
    addLoadPoints(points);
    for (const Candidate& hold : holds) finishHold(hold, points);
    const double mergeRadius = params_.mergeFraction * params_.spacing;
    points = mergeClosePoints(points, mergeRadius);
    appendLips(lips, mergeRadius, points);
    return points;
  }

 private:
  bool upFacing(const Face& f) const { return f.valid && f.normal.y >= cosSlope_; }
  double handProbe() const { return 0.5 * params_.handWidth; }

  void refuseTooManySamples(double samples) const {
    if (samples > kMaxLatticeSamples)
      throw InputError("grasp parameters: spacing " + std::to_string(params_.spacing) +
                       " m is too small for this mesh (more than 5e7 edge samples)");
  }

  void checkLatticeSize() {
    double area = 0.0;
    for (std::size_t t = 0; t < faces_.size(); ++t)
      if (const Face f = faces_[t]; f.valid && f.normal.y >= cosFriction_) area += 0.5 * std::abs(glm::cross(f.b - f.a, f.c - f.a).y);
    expectedLoadPoints_ = area / (params_.spacing * params_.spacing);
    if (expectedLoadPoints_ > kMaxLatticeSamples)
      throw InputError("grasp parameters: spacing " + std::to_string(params_.spacing) +
                       " m is too small for this mesh (more than 5e7 lattice samples)");
  }

  // One vertical query at (x, z): the support near `expectedHeight` (a triangle whose normal
  // has at least `supportCosine` of up: the slope limit, or the friction cone for friction
  // holds), and what lies above `expectedHeight + footLift`.
  ColumnSample column(double x, double z, double expectedHeight) const { return column(x, z, expectedHeight, cosSlope_); }
  ColumnSample column(double x, double z, double expectedHeight, double supportCosine) const {
    ColumnSample s;
    double bestGap = params_.footHeightTolerance;
    double firstAbove = HUGE_VAL;
    bool firstFacesUp = false;
    const double lifted = expectedHeight + params_.footLift;
    columns_->forColumn(x, z, [&](std::uint32_t t, double h) {
      const double normalY = faces_.normal(t).y;  // non-vertical, hence valid
      const double gap = std::abs(h - expectedHeight);
      if (normalY >= supportCosine && gap <= bestGap) {
        bestGap = gap;
        s.supported = true;
        s.height = h;
        s.face = static_cast<int>(t);
      }
      if (h > lifted && h < firstAbove) {
        firstAbove = h;
        firstFacesUp = normalY > 0.0;
      }
    });
    s.inside = firstAbove < HUGE_VAL && firstFacesUp;
    s.clearAbove = firstAbove - lifted;
    return s;
  }

  // How many of the four foot orientations fit around point p on `face` (0..4): every
  // footprint sample supported on the same surface, not inside a solid, and reachable from
  // p without crossing a surface (a wall between them).
  int footOrientationsThatFit(const glm::dvec3& p, const Face& face, double supportCosine) const {
    const double halfLength = 0.5 * params_.footLength, halfWidth = 0.5 * params_.footWidth;
    const glm::vec3 liftedP(p + glm::dvec3(0.0, params_.footLift, 0.0));
    const bool checkSegments = nearObstacle_->marked(p.x, p.z);
    int fitting = 0;
    for (int orientation = 0; orientation < 4; ++orientation) {
      const double angle = orientation * 0.25 * kPi;
      const glm::dvec2 along(std::cos(angle), std::sin(angle)), across(-along.y, along.x);
      // The four corners and the two ends (heel and toe) of the footprint.
      const std::array<glm::dvec2, 6> offsets = {
          halfLength * along + halfWidth * across,  halfLength * along - halfWidth * across,
          -halfLength * along + halfWidth * across, -halfLength * along - halfWidth * across,
          halfLength * along, -halfLength * along};
      bool fits = true;
      for (const glm::dvec2& offset : offsets) {
        const double x = p.x + offset.x, z = p.z + offset.y;
        const ColumnSample s = column(x, z, heightOnPlane(face, x, z), supportCosine);
        if (!s.supported || s.inside) {
          fits = false;
          break;
        }
        const glm::vec3 liftedQ(glm::dvec3(x, s.height + params_.footLift, z));
        if (checkSegments && world_->segmentHits(liftedP, liftedQ)) {
          fits = false;
          break;
        }
      }
      fitting += fits ? 1 : 0;
    }
    return fitting;
  }

  // Foothold score at p on `face` in [0, 1], or a negative value when p is no foothold.
  // A face steeper than the slope limit but inside the friction cone gives friction holds:
  // the foot's room is judged on faces within the cone, and flatness is 0.
  double footholdScore(const glm::dvec3& p, const Face& face) const {
    const double supportCosine = face.normal.y >= cosSlope_ ? cosSlope_ : cosFriction_;
    const ColumnSample here = column(p.x, p.z, p.y, supportCosine);
    if (here.inside || here.clearAbove < params_.freeHeight - params_.footLift) return -1.0;
    const int fitting = footOrientationsThatFit(p, face, supportCosine);
    if (fitting == 0) return -1.0;
    const double flatness = std::clamp((face.normal.y - cosSlope_) / (1.0 - cosSlope_), 0.0, 1.0);
    return 0.5 * flatness + 0.5 * fitting / 4.0;
  }

  void addLoadPoints(std::vector<GraspPoint>& points) const {
    const double spacing = params_.spacing;
    for (std::size_t t = 0; t < faces_.size(); ++t) {
      if (!faces_.valid(t) || faces_.normal(t).y < cosFriction_) continue;
      const Face f = faces_[t];
      const double minX = std::min({f.a.x, f.b.x, f.c.x}), maxX = std::max({f.a.x, f.b.x, f.c.x});
      const double minZ = std::min({f.a.z, f.b.z, f.c.z}), maxZ = std::max({f.a.z, f.b.z, f.c.z});
      // Closed ranges: a lattice point on a shared edge comes from both faces and is merged.
      forLatticeValues(minX, std::nextafter(maxX, HUGE_VAL), spacing, [&](double x) {
        forLatticeValues(minZ, std::nextafter(maxZ, HUGE_VAL), spacing, [&](double z) {
          if (!insideXZ(f, x, z)) return;
          const glm::dvec3 p(x, heightOnPlane(f, x, z), z);
          const double score = footholdScore(p, f);
          if (score < 0.0) return;
          GraspPoint g;
          g.p = p;
          g.n = f.normal;
          g.type = GraspType::Load;
          g.score = score;
          g.face = static_cast<int>(t);
          points.push_back(g);
        });
      });
    }
  }

  // Vertices welded by exact position (STL soups and per-solid OBJ groups alike), and the
  // connected parts, for edges and bars.
  void weldAndConnect() {
    const std::size_t vertexCount = mesh_.vertices.size();
    std::vector<std::uint32_t> order(vertexCount);
    std::iota(order.begin(), order.end(), 0u);
    auto less = [&](std::uint32_t a, std::uint32_t b) {
      const glm::vec3 &p = mesh_.vertices[a], &q = mesh_.vertices[b];
      if (p.x != q.x) return p.x < q.x;
      if (p.y != q.y) return p.y < q.y;
      return p.z < q.z;
    };
    std::sort(order.begin(), order.end(), less);
    weld_.assign(vertexCount, 0);
    for (std::size_t i = 0; i < vertexCount; ++i)
      weld_[order[i]] = (i > 0 && !less(order[i - 1], order[i])) ? weld_[order[i - 1]] : order[i];

    parent_.resize(vertexCount);
    std::iota(parent_.begin(), parent_.end(), 0u);
    for (std::size_t t = 0; t < faces_.size(); ++t) {
      if (!faces_.valid(t)) continue;
      const glm::uvec3& tri = mesh_.triangles[t];
      unite(weld_[tri.x], weld_[tri.y]);
      unite(weld_[tri.x], weld_[tri.z]);
    }
  }

  std::uint32_t findRoot(std::uint32_t v) {
    while (parent_[v] != v) {
      parent_[v] = parent_[parent_[v]];
      v = parent_[v];
    }
    return v;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = findRoot(a);
    b = findRoot(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

  // The vertex of face t that is not on the edge (a, b) (welded ids).
  glm::dvec3 oppositeVertex(std::size_t t, std::uint32_t a, std::uint32_t b) const {
    const glm::uvec3& tri = mesh_.triangles[t];
    const Face& f = faces_[t];
    const glm::dvec3 corners[3] = {f.a, f.b, f.c};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t w = weld_[tri[k]];
      if (w != a && w != b) return corners[k];
    }
    return corners[0];
  }

  void addEdgeCandidates(std::vector<Candidate>& holds, std::vector<Candidate>& lips) {
    struct HalfEdge {
      std::uint64_t key;  // (min welded vertex << 32) | max
      std::uint32_t face;
      bool forward;       // first vertex in winding order is the smaller id
      int corner;         // the edge runs from corner `corner` of the face to the next one
    };
    std::vector<HalfEdge> edges;
    edges.reserve(3 * faces_.size());
    for (std::size_t t = 0; t < faces_.size(); ++t) {
      if (!faces_.valid(t)) continue;
      const glm::uvec3& tri = mesh_.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = weld_[tri[k]], b = weld_[tri[(k + 1) % 3]];
        if (a == b) continue;
        const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
        edges.push_back({key, static_cast<std::uint32_t>(t), a < b, k});
      }
    }
    std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
      return x.key != y.key ? x.key < y.key : x.face < y.face;
    });
    openPart_.assign(mesh_.vertices.size(), 0);
    const double cosEdge = std::cos(params_.edgeAngleDeg * kDegree);
    // Neighbours across manifold edges (two faces, opposite winding), for the rim walks.
    neighbour_.assign(3 * faces_.size(), -1);
    for (std::size_t begin = 0; begin < edges.size();) {
      std::size_t end = begin + 1;
      while (end < edges.size() && edges[end].key == edges[begin].key) ++end;
      if (end - begin == 2 && edges[begin].forward != edges[begin + 1].forward) {
        neighbour_[3 * edges[begin].face + edges[begin].corner] = static_cast<int>(edges[begin + 1].face);
        neighbour_[3 * edges[begin + 1].face + edges[begin + 1].corner] = static_cast<int>(edges[begin].face);
      }
      begin = end;
    }
    for (std::size_t begin = 0; begin < edges.size();) {
      std::size_t end = begin + 1;
      while (end < edges.size() && edges[end].key == edges[begin].key) ++end;
      const auto a = static_cast<std::uint32_t>(edges[begin].key >> 32);
      const auto b = static_cast<std::uint32_t>(edges[begin].key & 0xFFFFFFFFu);
      if (end - begin == 1) openPart_[findRoot(a)] = 1;
      // Pairs of faces that meet with opposite winding along the edge: the two sides of one
      // consistently oriented surface. Where solids touch, more faces share an edge; the
      // free-space probes reject the buried pairs.
      if (end - begin <= 8)
        for (std::size_t i = begin; i < end; ++i)
          for (std::size_t j = i + 1; j < end; ++j)
            if (edges[i].forward != edges[j].forward)
              sampleEdge(edges[i].face, edges[j].face, a, b, cosEdge, holds);
      if (end - begin == 2 && edges[begin].forward != edges[begin + 1].forward) {
        sampleRoundedRim(edges[begin].face, edges[begin + 1].face, a, b, cosEdge, holds);
        sampleLip(edges[begin].face, edges[begin + 1].face, a, b, lips);
      }
      begin = end;
    }
  }

  void sampleEdge(std::size_t t1, std::size_t t2, std::uint32_t a, std::uint32_t b, double cosEdge,
                  std::vector<Candidate>& holds) const {
    const Face &f1 = faces_[t1], &f2 = faces_[t2];
    const double cosAngle = glm::dot(f1.normal, f2.normal);
    if (cosAngle >= cosEdge) return;
    const glm::dvec3 A(mesh_.vertices[a]), B(mesh_.vertices[b]);
    const glm::dvec3 along = B - A;
    const double length = glm::length(along);
    if (length < 1e-9) return;
    const glm::dvec3 direction = along / length;
    if (std::abs(direction.y) >= params_.edgeMaxRise) return;
    // Convex: the second face lies behind the first face's plane.
    if (glm::dot(f1.normal, oppositeVertex(t2, a, b) - A) >= -1e-9 * length) return;
    const glm::dvec3 sum = f1.normal + f2.normal;
    if (glm::length(sum) < 1e-9) return;  // a knife edge (two faces back to back)
    const glm::dvec3 normal = glm::normalize(sum);
    const bool firstIsUpper = f1.normal.y >= f2.normal.y;
    const std::size_t upperIndex = firstIsUpper ? t1 : t2;
    const Face& upper = faces_[upperIndex];
    // A hand hooks over an edge from above: the upper face must face up. (The underside
    // corners of a slab are no hold; bars are held by their own pass below.)
    if (upper.normal.y <= 0.0) return;
    const double edgeScore = edgeHoldScore(cosAngle);
    const double probe = handProbe();

    // Samples on the lattice of the edge's dominant horizontal axis, half-open so a chain of
    // collinear short edges is sampled once at the spacing.
    const int axis = std::abs(direction.x) >= std::abs(direction.z) ? 0 : 2;
    const double lo = std::min(A[axis], B[axis]), hi = std::max(A[axis], B[axis]);
    refuseTooManySamples(holds.size() + (hi - lo) / params_.spacing);
    forLatticeValues(lo, hi, params_.spacing, [&](double c) {
      const double s = (c - A[axis]) / (B[axis] - A[axis]);
      const glm::dvec3 p = A + s * along;
      Candidate hold;
      hold.grasp.p = p;
      hold.grasp.n = normal;
      hold.grasp.type = GraspType::Pendent;
      hold.grasp.score = edgeScore;
      hold.grasp.face = static_cast<int>(upperIndex);
      // A hand fits on both faces at the edge (rejects edges buried against another solid).
      hold.probes = {p + f1.normal * probe, p + f2.normal * probe};
      hold.probeCount = 2;
      if (upFacing(upper)) {
        // Hybrid when a foot fits on the upper face right beside the edge.
        glm::dvec3 inward = glm::cross(upper.normal, direction);
        if (glm::dot(inward, oppositeVertex(upperIndex, a, b) - A) < 0.0) inward = -inward;
        inward = glm::normalize(inward);
        hold.mayBeHybrid = true;
        hold.footPoint = p + inward * (0.5 * params_.footWidth + 0.01);
        hold.inward = inward;
        hold.along = direction;
        hold.toeBase = p;
        hold.upperFace = static_cast<int>(upperIndex);
      }
      holds.push_back(hold);
    });
  }

  // The corner of face t where the edge (a, b) (welded ids) starts, or -1.
  int cornerOf(std::size_t t, std::uint32_t a, std::uint32_t b) const {
    const glm::uvec3& tri = mesh_.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = weld_[tri[k]], v = weld_[tri[(k + 1) % 3]];
      if ((u == a && v == b) || (u == b && v == a)) return k;
    }
    return -1;
  }

  // Signed turn [rad] of the surface from face f to its neighbour g across their shared
  // edge at `onEdge`: positive where it bulges outward (g lies behind f's plane).
  double turnBetween(std::size_t f, std::size_t g, const glm::dvec3& onEdge) const {
    const Face ff = faces_[f], fg = faces_[g];
    const double angle = std::acos(std::clamp(glm::dot(ff.normal, fg.normal), -1.0, 1.0));
    const glm::dvec3 corners[3] = {fg.a, fg.b, fg.c};
    double behind = 0.0;  // the corner of g farthest from f's plane decides
    for (const glm::dvec3& c : corners) {
      const double d = glm::dot(ff.normal, c - onEdge);
      if (std::abs(d) > std::abs(behind)) behind = d;
    }
    return behind < 0.0 ? angle : -angle;
  }

  // Walks the surface from `start` (on corner edge `entry` of face `face`) across the face
  // and on, in the plane through `start` normal to `along`, for up to `length` metres of
  // arc. Records each edge crossed; returns the face the walk ends on (at `length`, or where
  // the surface has no manifold neighbour, or the plane leaves it through a corner).
  int walkCrossSection(std::size_t face, int entry, const glm::dvec3& start, const glm::dvec3& along, double length,
                       std::vector<Crossing>& crossings) const {
    glm::dvec3 at = start;
    double arc = 0.0;
    for (int steps = 0; steps < 256; ++steps) {
      const Face f = faces_[face];
      const glm::dvec3 corners[3] = {f.a, f.b, f.c};
      double side[3];
      for (int k = 0; k < 3; ++k) side[k] = glm::dot(corners[k] - start, along);
      int exit = -1;
      glm::dvec3 exitPoint(0.0);
      for (int k = 0; k < 3 && exit < 0; ++k) {
        if (k == entry) continue;
        const double s0 = side[k], s1 = side[(k + 1) % 3];
        if ((s0 >= 0.0) == (s1 >= 0.0) || s0 == s1) continue;
        exit = k;
        exitPoint = corners[k] + (s0 / (s0 - s1)) * (corners[(k + 1) % 3] - corners[k]);
      }
      if (exit < 0) return static_cast<int>(face);
      const double step = glm::length(exitPoint - at);
      if (arc + step >= length) return static_cast<int>(face);
      arc += step;
      const int next = neighbour_[3 * face + static_cast<std::size_t>(exit)];
      if (next < 0 || !faces_.valid(static_cast<std::size_t>(next))) return static_cast<int>(face);
      Crossing c;
      c.point = exitPoint;
      c.arc = arc;
      c.from = static_cast<int>(face);
      c.to = next;
      c.turn = turnBetween(face, static_cast<std::size_t>(next), exitPoint);
      crossings.push_back(c);
      // Enter the neighbour through the edge just crossed.
      const glm::uvec3& here = mesh_.triangles[face];
      entry = cornerOf(static_cast<std::size_t>(next), weld_[here[exit]], weld_[here[(exit + 1) % 3]]);
      if (entry < 0) return next;
      face = static_cast<std::size_t>(next);
      at = exitPoint;
    }
    return static_cast<int>(face);
  }

  // A convex, roughly level edge (a..b between faces t1 and t2) to walk across: where it
  // runs, the faces' corners on it, and the axis its lattice samples follow.
  struct LevelEdge {
    glm::dvec3 A{0.0}, along{0.0}, direction{0.0};
    int corner1 = -1, corner2 = -1, axis = 0;
    double lo = 0.0, hi = 0.0;
  };
  std::optional<LevelEdge> convexLevelEdge(std::size_t t1, std::size_t t2, std::uint32_t a, std::uint32_t b) const {
    LevelEdge edge;
    edge.A = glm::dvec3(mesh_.vertices[a]);
    edge.along = glm::dvec3(mesh_.vertices[b]) - edge.A;
    const double length = glm::length(edge.along);
    if (length < 1e-9) return std::nullopt;
    edge.direction = edge.along / length;
    if (std::abs(edge.direction.y) >= params_.edgeMaxRise) return std::nullopt;
    if (turnBetween(t1, t2, edge.A + 0.5 * edge.along) <= 0.0) return std::nullopt;  // concave
    edge.corner1 = cornerOf(t1, a, b);
    edge.corner2 = cornerOf(t2, a, b);
    if (edge.corner1 < 0 || edge.corner2 < 0) return std::nullopt;
    edge.axis = std::abs(edge.direction.x) >= std::abs(edge.direction.z) ? 0 : 2;
    const glm::dvec3 B = edge.A + edge.along;
    edge.lo = std::min(edge.A[edge.axis], B[edge.axis]);
    edge.hi = std::max(edge.A[edge.axis], B[edge.axis]);
    return edge;
  }

  // Calls f(p, path, end1, end2, middle) at each lattice sample p of the edge: `path` is the
  // surface's cross-section through p, `reach` metres each way, in order from its end on face
  // t1's side (end1) to its end on t2's side (end2); path[middle] is the edge itself.
  template <typename F>
  void forEachCrossSection(std::size_t t1, std::size_t t2, const LevelEdge& edge, double reach, F&& f) const {
    std::vector<Crossing> side1, side2, path;
    forLatticeValues(edge.lo, edge.hi, params_.spacing, [&](double c) {
      const double s = (c - edge.A[edge.axis]) / edge.along[edge.axis];
      const glm::dvec3 p = edge.A + s * edge.along;
      side1.clear();
      side2.clear();
      const int end1 = walkCrossSection(t1, edge.corner1, p, edge.direction, reach, side1);
      const int end2 = walkCrossSection(t2, edge.corner2, p, edge.direction, reach, side2);
      path.assign(side1.rbegin(), side1.rend());
      const std::size_t middle = path.size();
      Crossing here;
      here.point = p;
      here.from = static_cast<int>(t1);
      here.to = static_cast<int>(t2);
      here.turn = turnBetween(t1, t2, p);
      path.push_back(here);
      path.insert(path.end(), side2.begin(), side2.end());
      f(p, path, end1, end2, middle);
    });
  }

  // The cross-section's middle bend: the crossing (with weight(x) > 0) whose own half-turn
  // mark lies nearest half the total weighted turn; ties within 1e-5 rad (the normals come
  // from float vertices) go to the higher point when preferHigher, else the lower.
  template <typename W>
  static std::size_t middleBend(const std::vector<Crossing>& path, double total, std::size_t fallback, bool preferHigher,
                                W&& weight) {
    std::size_t best = fallback;
    double bestOffset = HUGE_VAL, before = 0.0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const double w = weight(path[i]);
      const double offset = std::abs(before + 0.5 * w - 0.5 * total);
      const bool better = preferHigher ? path[i].point.y > path[best].point.y : path[i].point.y < path[best].point.y;
      if (w > 1e-6 && (offset < bestOffset - 1e-5 || (offset < bestOffset + 1e-5 && better))) {
        best = i;
        bestOffset = offset;
      }
      before += w;
    }
    return best;
  }

  // Rounded and chamfered rims (as rimWidth in 2D): from a convex, roughly horizontal edge
  // too blunt to hold on its own, the surface is walked across in the plane normal to the
  // edge, rimWidth/2 each way; when its blunt turns over that stretch sum to more than
  // edgeAngleDeg it is a rim. The hold goes on the edge of the stretch where half the turn
  // is reached (the rim's middle: every edge across one rim finds the same one, so their
  // points coincide and merge), normal the bisector of the stretch's two end faces.
  void sampleRoundedRim(std::size_t t1, std::size_t t2, std::uint32_t a, std::uint32_t b, double cosEdge,
                        std::vector<Candidate>& holds) const {
    const Face &f1 = faces_[t1], &f2 = faces_[t2];
    const double cosAngle = glm::dot(f1.normal, f2.normal);
    // Sharp edges hold on their own (sampleEdge); below 1 degree an edge is part of a smooth
    // surface, not of a rim a hand could find (and a terrain has millions of those).
    if (cosAngle < cosEdge || cosAngle > std::cos(1.0 * kDegree)) return;
    if (f1.normal.y <= 0.0 && f2.normal.y <= 0.0) return;  // the rim must rise to a top
    const std::optional<LevelEdge> edge = convexLevelEdge(t1, t2, a, b);
    if (!edge) return;
    const glm::dvec3 direction = edge->direction;
    const double threshold = params_.edgeAngleDeg * kDegree;
    refuseTooManySamples(holds.size() + (edge->hi - edge->lo) / params_.spacing);
    forEachCrossSection(t1, t2, *edge, 0.5 * params_.rimWidth, [&](const glm::dvec3&, const std::vector<Crossing>& path,
                                                                    int end1, int end2, std::size_t) {
      auto blunt = [&](const Crossing& x) { return x.turn > threshold ? 0.0 : x.turn; };
      double total = 0.0;
      for (const Crossing& x : path) total += blunt(x);
      if (total <= threshold) return;
      // The rim's middle (ties: the higher bend, where a hand hooks over). Flat crossings (a
      // quad's diagonal) are no bend: on a chamfer the middle would fall anywhere along one.
      const std::size_t best = middleBend(path, total, path.size() - 1, /*preferHigher=*/true, blunt);
      const Face &e1 = faces_[static_cast<std::size_t>(end1)], &e2 = faces_[static_cast<std::size_t>(end2)];
      const glm::dvec3 sum = e1.normal + e2.normal;
      if (glm::length(sum) < 1e-9) return;
      const bool firstEndIsUpper = e1.normal.y >= e2.normal.y;
      const Face& upper = firstEndIsUpper ? e1 : e2;
      if (upper.normal.y <= 0.0) return;  // a hand hooks over a rim from above
      const Crossing& rim = path[best];
      const std::size_t rimFrom = static_cast<std::size_t>(rim.from), rimTo = static_cast<std::size_t>(rim.to);
      Candidate hold;
      hold.grasp.p = rim.point;
      hold.grasp.n = glm::normalize(sum);
      hold.grasp.type = GraspType::Pendent;
      hold.grasp.score = edgeHoldScore(std::cos(std::min(total, kPi)));
      hold.grasp.face = static_cast<int>(faces_.normal(rimFrom).y >= faces_.normal(rimTo).y ? rimFrom : rimTo);
      // Off one facet the probe would meet the rim curving away: probe along the rim's normal.
      hold.probes[0] = rim.point + hold.grasp.n * handProbe();
      hold.probeCount = 1;
      if (upFacing(upper)) {
        // The top begins where the stretch enters the upper end face (or at the rim, when
        // the rim's own edge borders it).
        const int upperEnd = firstEndIsUpper ? end1 : end2;
        glm::dvec3 base = rim.point;
        for (const Crossing& x : path)
          if (x.to == upperEnd || x.from == upperEnd) {
            base = x.point;
            if (firstEndIsUpper) break;  // the first crossing touching it from t1's side
          }
        glm::dvec3 inward = glm::cross(upper.normal, direction);
        if (glm::length(inward) < 1e-9) return;
        const glm::dvec3 upperCentre = (upper.a + upper.b + upper.c) / 3.0;
        if (glm::dot(inward, upperCentre - base) < 0.0) inward = -inward;
        inward = glm::normalize(inward);
        hold.mayBeHybrid = true;
        hold.footPoint = base + inward * (0.5 * params_.footWidth + 0.01);
        hold.inward = inward;
        hold.along = direction;
        hold.toeBase = base;
        hold.upperFace = upperEnd;
      }
      holds.push_back(hold);
    });
  }

  // Lips (to hang from a slab's edge, hooked from below): from a convex, roughly horizontal
  // edge the surface is walked across, as for a rounded rim, over a hand's neighbourhood
  // (0.6 rimWidth each way: a hand's half-width and a little); it is a lip when the walk's
  // end faces are an underside (facing down, within the slope limit) and a side (neither
  // floor nor ceiling: so a slab or a jug thinner than that neighbourhood is held over its
  // top edge instead) and the surface turns by more than edgeAngleDeg between them. The hold
  // goes on the stretch's middle bend (sharp or blunt), only from the edge that is that bend,
  // normal the bisector of the end faces. Room below for a hanging body is judged in
  // appendLips.
  void sampleLip(std::size_t t1, std::size_t t2, std::uint32_t a, std::uint32_t b, std::vector<Candidate>& lips) const {
    // Nothing faces down here (most edges of a terrain): decided on the stored normals alone.
    if (faces_.normal(t1).y >= 0.0 && faces_.normal(t2).y >= 0.0) return;
    const Face &f1 = faces_[t1], &f2 = faces_[t2];
    if (glm::dot(f1.normal, f2.normal) > std::cos(1.0 * kDegree)) return;  // part of a smooth surface
    const std::optional<LevelEdge> edge = convexLevelEdge(t1, t2, a, b);
    if (!edge) return;
    const double threshold = params_.edgeAngleDeg * kDegree;
    refuseTooManySamples(lips.size() + (edge->hi - edge->lo) / params_.spacing);
    forEachCrossSection(t1, t2, *edge, 0.6 * params_.rimWidth, [&](const glm::dvec3& p, const std::vector<Crossing>& path,
                                                                    int end1, int end2, std::size_t here) {
      const Face &e1 = faces_[static_cast<std::size_t>(end1)], &e2 = faces_[static_cast<std::size_t>(end2)];
      const Face& under = e1.normal.y <= e2.normal.y ? e1 : e2;
      const Face& side = e1.normal.y <= e2.normal.y ? e2 : e1;
      if (under.normal.y > -cosSlope_ || std::abs(side.normal.y) >= cosSlope_) return;
      double total = 0.0;
      for (const Crossing& x : path) total += x.turn;
      if (total <= threshold) return;
      // The middle bend (ties: the lower, nearer the underside a hand hooks).
      const std::size_t best =
          middleBend(path, total, here, /*preferHigher=*/false, [](const Crossing& x) { return x.turn; });
      if (best != here) return;  // the edge that is the middle bend makes the point
      Candidate lip;
      lip.grasp.p = p;
      lip.grasp.n = glm::normalize(e1.normal + e2.normal);
      lip.grasp.type = GraspType::Pendent;
      lip.grasp.score = edgeHoldScore(std::cos(std::min(total, kPi)));
      lip.grasp.face = static_cast<int>(f1.normal.y >= f2.normal.y ? t1 : t2);
      // Room for the hand: under the underside and against the side at a sharp lip (one
      // bend); along the normal at a rounded one (off one face the probe would meet the
      // rounding curving away). The last probe is the one out from the side.
      int bends = 0;
      for (const Crossing& x : path) bends += x.turn > 1e-6;
      if (bends == 1) {
        lip.probes = {p + under.normal * handProbe(), p + side.normal * handProbe()};
        lip.probeCount = 2;
      } else {
        lip.probes = {p + lip.grasp.n * handProbe(), p + lip.grasp.n * handProbe()};
        lip.probeCount = 1;
      }
      lips.push_back(lip);
    });
  }

  // Keeps the lips whose hand probes are free and that have lipHangRoom of free space
  // straight below the side's probe (a hanging body's column, out from the side) and a
  // surface somewhere below it (the world's own underside is no lip); merged
  // among themselves, and none within `radius` of a point already found (a bar's underside,
  // a jug's top edge win).
  void appendLips(const std::vector<Candidate>& lips, double radius, std::vector<GraspPoint>& points) const {
    std::vector<GraspPoint> kept;
    const float probe = static_cast<float>(handProbe());
    for (const Candidate& lip : lips) {
      bool free = true;
      for (int k = 0; k < lip.probeCount; ++k)
        free = free && world_->pointDistance(glm::vec3(lip.probes[static_cast<std::size_t>(k)]), probe) >= 0.9f * probe;
      if (!free) continue;
      const glm::dvec3& out = lip.probes[1];
      bool over = false;  // over something (a floor, a pit's bottom): the mesh's own underside is no lip
      columns_->forColumn(out.x, out.z, [&](std::uint32_t, double h) {
        if (h < out.y) over = true;
        if (h < out.y && h > out.y - params_.lipHangRoom) free = false;
      });
      if (free && over) kept.push_back(lip.grasp);
    }
    if (kept.empty()) return;
    kept = mergeClosePoints(kept, radius);
    // The points found before, bucketed by cell of `radius`, for the nearness test.
    auto cellOf = [radius](double x) { return static_cast<std::int64_t>(std::floor(x / radius)); };
    std::vector<std::uint64_t> cells;
    cells.reserve(points.size());
    for (const GraspPoint& g : points) cells.push_back(cellKey(cellOf(g.p.x), cellOf(g.p.y), cellOf(g.p.z)));
    std::vector<std::size_t> order(points.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return cells[x] < cells[y]; });
    std::vector<std::uint64_t> sortedCells;
    for (std::size_t i : order) sortedCells.push_back(cells[i]);
    for (const GraspPoint& g : kept) {
      bool near = false;
      for (std::int64_t i = cellOf(g.p.x) - 1; i <= cellOf(g.p.x) + 1 && !near; ++i)
        for (std::int64_t j = cellOf(g.p.y) - 1; j <= cellOf(g.p.y) + 1 && !near; ++j)
          for (std::int64_t k = cellOf(g.p.z) - 1; k <= cellOf(g.p.z) + 1 && !near; ++k) {
            const std::uint64_t key = cellKey(i, j, k);
            auto run = std::equal_range(sortedCells.begin(), sortedCells.end(), key);
            for (auto it = run.first; it != run.second && !near; ++it)
              near = glm::length(points[order[std::size_t(it - sortedCells.begin())]].p - g.p) < radius;
          }
      if (!near) points.push_back(g);  // (order indexes the points before these)
    }
  }

  // The collision world holds what the probes and foot-room segments can meet: every
  // triangle that is not load-bearing (walls, undersides), and load-bearing ones near a
  // hand probe (of a hold or a lip). Smooth terrain (most of a big mesh) stays out, which
  // keeps the Embree build small.
  void buildCollisionWorld(const std::vector<Candidate>& holds, const std::vector<Candidate>& lips) {
    const double reach = handProbe() * 1.01;
    const double cell = 2.0 * reach;
    auto cellOf = [cell](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
    std::vector<glm::dvec3> probes;
    for (const std::vector<Candidate>* group : {&holds, &lips})
      for (const Candidate& hold : *group)
        for (int k = 0; k < hold.probeCount; ++k) probes.push_back(hold.probes[static_cast<std::size_t>(k)]);
    std::vector<std::uint64_t> probeCells;
    for (const glm::dvec3& p : probes) probeCells.push_back(cellKey(cellOf(p.x), cellOf(p.y), cellOf(p.z)));
    std::sort(probeCells.begin(), probeCells.end());
    probeCells.erase(std::unique(probeCells.begin(), probeCells.end()), probeCells.end());

    std::vector<std::pair<glm::dvec2, glm::dvec2>> probeBoxes;
    for (const glm::dvec3& p : probes) probeBoxes.emplace_back(glm::dvec2(p.x, p.z), glm::dvec2(p.x, p.z));
    const XZMask probeMask(probeBoxes, reach, cell);  // a cheap first test for the 1M triangles
    auto nearAProbe = [&](const Face& f) {
      if (!probeMask.anyMarked(glm::dvec2(std::min({f.a.x, f.b.x, f.c.x}), std::min({f.a.z, f.b.z, f.c.z})),
                               glm::dvec2(std::max({f.a.x, f.b.x, f.c.x}), std::max({f.a.z, f.b.z, f.c.z}))))
        return false;
      const glm::dvec3 lo = glm::min(f.a, glm::min(f.b, f.c)) - reach, hi = glm::max(f.a, glm::max(f.b, f.c)) + reach;
      const std::int64_t i0 = cellOf(lo.x), i1 = cellOf(hi.x), j0 = cellOf(lo.y), j1 = cellOf(hi.y);
      const std::int64_t k0 = cellOf(lo.z), k1 = cellOf(hi.z);
      const double cellCount = double(i1 - i0 + 1) * double(j1 - j0 + 1) * double(k1 - k0 + 1);
      if (cellCount > static_cast<double>(probes.size())) {
        for (const glm::dvec3& p : probes)
          if (p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z) return true;
        return false;
      }
      for (std::int64_t i = i0; i <= i1; ++i)
        for (std::int64_t j = j0; j <= j1; ++j)
          for (std::int64_t k = k0; k <= k1; ++k)
            if (std::binary_search(probeCells.begin(), probeCells.end(), cellKey(i, j, k))) return true;
      return false;
    };

    TriangleMesh obstacles;
    obstacles.vertices = mesh_.vertices;
    for (std::size_t t = 0; t < faces_.size(); ++t) {
      if (!faces_.valid(t)) continue;
      const Face f = faces_[t];
      if (!upFacing(f) || (!probes.empty() && nearAProbe(f))) obstacles.triangles.push_back(mesh_.triangles[t]);
    }
    world_ = std::make_unique<CollisionWorld>(obstacles);
    std::vector<std::pair<glm::dvec2, glm::dvec2>> boxes;
    for (const glm::uvec3& tri : obstacles.triangles) {
      glm::dvec2 lo(HUGE_VAL), hi(-HUGE_VAL);
      for (int k = 0; k < 3; ++k) {
        const glm::vec3& v = mesh_.vertices[tri[k]];
        lo = glm::min(lo, glm::dvec2(v.x, v.z));
        hi = glm::max(hi, glm::dvec2(v.x, v.z));
      }
      boxes.emplace_back(lo, hi);
    }
    const double footReach = 0.5 * std::hypot(params_.footLength, params_.footWidth) + 0.01;
    nearObstacle_ = std::make_unique<XZMask>(boxes, footReach, std::max(0.05, 0.5 * params_.spacing));
  }

  // A toe fits on the upper face beside an edge point: samples at 1/4 .. 4/4 of toeLength
  // inward, on the edge's line and footWidth/2 to either side of it, each supported by the
  // same surface and not inside a solid, and none behind a wall from the first one.
  bool toeFits(const Candidate& hold) const {
    const Face upper = faces_[static_cast<std::size_t>(hold.upperFace)];
    const double halfWidth = 0.5 * params_.footWidth;
    glm::vec3 first(0.0f);
    bool haveFirst = false;
    for (double t : {0.25, 0.5, 0.75, 1.0})
      for (double side : {0.0, -1.0, 1.0}) {
        const glm::dvec3 q = hold.toeBase + hold.inward * (t * params_.toeLength) + hold.along * (side * halfWidth);
        const ColumnSample s = column(q.x, q.z, heightOnPlane(upper, q.x, q.z));
        if (!s.supported || s.inside) return false;
        const glm::vec3 lifted(glm::dvec3(q.x, s.height + params_.footLift, q.z));
        if (!haveFirst) {
          first = lifted;
          haveFirst = true;
        } else if (world_->segmentHits(first, lifted)) {
          return false;
        }
      }
    return true;
  }

  // Keeps an edge or bar point whose probes are free; an edge becomes hybrid when a foot
  // fits beside it, or at least a toe (a jug: scored as half a foothold).
  void finishHold(const Candidate& hold, std::vector<GraspPoint>& points) const {
    const float probe = static_cast<float>(handProbe());
    for (int k = 0; k < hold.probeCount; ++k)
      if (world_->pointDistance(glm::vec3(hold.probes[static_cast<std::size_t>(k)]), probe) < 0.9f * probe) return;
    GraspPoint g = hold.grasp;
    if (hold.mayBeHybrid) {
      const glm::dvec3 q = hold.footPoint;
      const ColumnSample s = column(q.x, q.z, q.y);
      if (s.supported) {
        const Face& under = faces_[static_cast<std::size_t>(s.face)];
        const double foot = footholdScore(glm::dvec3(q.x, s.height, q.z), under);
        if (foot >= 0.0) {
          g.type = GraspType::Hybrid;
          g.score = 0.5 * g.score + 0.5 * foot;
        }
      }
      if (g.type != GraspType::Hybrid && toeFits(hold)) {
        g.type = GraspType::Hybrid;
        g.score = 0.5 * g.score + 0.25;
      }
    }
    points.push_back(g);
  }

  // Symmetric 3x3 eigenvectors by Jacobi rotations; columns of `vectors`, values descending.
  static void eigenSymmetric(double m[3][3], double values[3], glm::dvec3 vectors[3]) {
    double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int sweep = 0; sweep < 50; ++sweep) {
      const double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
      if (off < 1e-30) break;
      for (int p = 0; p < 2; ++p)
        for (int q = p + 1; q < 3; ++q) {
          if (std::abs(m[p][q]) < 1e-300) continue;
          const double theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
          const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
          const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
          for (int k = 0; k < 3; ++k) {  // m = J^T m J
            const double mkp = m[k][p], mkq = m[k][q];
            m[k][p] = c * mkp - s * mkq;
            m[k][q] = s * mkp + c * mkq;
          }
          for (int k = 0; k < 3; ++k) {
            const double mpk = m[p][k], mqk = m[q][k];
            m[p][k] = c * mpk - s * mqk;
            m[q][k] = s * mpk + c * mqk;
          }
          for (int k = 0; k < 3; ++k) {
            const double vkp = v[k][p], vkq = v[k][q];
            v[k][p] = c * vkp - s * vkq;
            v[k][q] = s * vkp + c * vkq;
          }
        }
    }
    int index[3] = {0, 1, 2};
    std::sort(index, index + 3, [&](int x, int y) { return m[x][x] > m[y][y]; });
    for (int i = 0; i < 3; ++i) {
      values[i] = m[index[i]][index[i]];
      vectors[i] = glm::dvec3(v[0][index[i]], v[1][index[i]], v[2][index[i]]);
    }
  }

  void addBarCandidates(std::vector<Candidate>& holds) {
    // Welded vertices grouped by part.
    const std::size_t vertexCount = mesh_.vertices.size();
    std::vector<char> used(vertexCount, 0);
    for (std::size_t t = 0; t < faces_.size(); ++t)
      if (faces_.valid(t))
        for (int k = 0; k < 3; ++k) used[weld_[mesh_.triangles[t][k]]] = 1;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> byPart;  // (root, vertex)
    for (std::uint32_t v = 0; v < vertexCount; ++v)
      if (used[v]) byPart.emplace_back(findRoot(v), v);
    std::sort(byPart.begin(), byPart.end());
    for (std::size_t begin = 0; begin < byPart.size();) {
      std::size_t end = begin;
      while (end < byPart.size() && byPart[end].first == byPart[begin].first) ++end;
      const std::uint32_t root = byPart[begin].first;
      if (!openPart_[root] && end - begin >= 4) sampleBar(root, byPart, begin, end, holds);
      begin = end;
    }
  }

  void sampleBar(std::uint32_t root, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& byPart,
                 std::size_t begin, std::size_t end, std::vector<Candidate>& holds) {
    glm::dvec3 mean(0.0);
    for (std::size_t i = begin; i < end; ++i) mean += glm::dvec3(mesh_.vertices[byPart[i].second]);
    mean /= static_cast<double>(end - begin);
    double covariance[3][3] = {};
    for (std::size_t i = begin; i < end; ++i) {
      const glm::dvec3 d = glm::dvec3(mesh_.vertices[byPart[i].second]) - mean;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) covariance[r][c] += d[r] * d[c];
    }
    double values[3];
    glm::dvec3 axes[3];
    eigenSymmetric(covariance, values, axes);
    const glm::dvec3 axis = glm::normalize(axes[0]);
    if (std::abs(axis.y) >= params_.edgeMaxRise) return;
    glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
    for (std::size_t i = begin; i < end; ++i) {
      const glm::dvec3 d = glm::dvec3(mesh_.vertices[byPart[i].second]) - mean;
      for (int k = 0; k < 3; ++k) {
        const double x = glm::dot(d, axes[k]);
        lo[k] = std::min(lo[k], x);
        hi[k] = std::max(hi[k], x);
      }
    }
    const glm::dvec3 extent = hi - lo;
    if (extent[1] > params_.barMaxThickness || extent[2] > params_.barMaxThickness) return;
    if (extent[0] < params_.barMinLength) return;
    const glm::dvec3 centre = mean + axes[1] * (0.5 * (lo[1] + hi[1])) + axes[2] * (0.5 * (lo[2] + hi[2]));
    // Along the axis, clear of the end caps by half a hand, on the dominant-axis lattice.
    const double margin = std::min(0.5 * params_.handWidth, 0.25 * extent[0]);
    const glm::dvec3 first = centre + axis * (lo[0] + margin), last = centre + axis * (hi[0] - margin);
    const int dominant = std::abs(axis.x) >= std::abs(axis.z) ? 0 : 2;
    const double from = std::min(first[dominant], last[dominant]), to = std::max(first[dominant], last[dominant]);
    const double probe = handProbe();
    refuseTooManySamples(holds.size() + (to - from) / params_.spacing);
    forLatticeValues(from, to, params_.spacing, [&](double c) {
      const double s = (c - centre[dominant]) / axis[dominant];
      const glm::dvec3 onAxis = centre + axis * s;
      // The underside: the lowest surface of this part straight below the axis.
      int best = -1;
      double bestHeight = HUGE_VAL;
      columns_->forColumn(onAxis.x, onAxis.z, [&](std::uint32_t t, double h) {
        if (h < bestHeight && h <= onAxis.y + 1e-9 && findRootConst(weld_[mesh_.triangles[t].x]) == root &&
            faces_.normal(t).y < 0.0) {
          bestHeight = h;
          best = static_cast<int>(t);
        }
      });
      if (best < 0) return;
      const Face& f = faces_[static_cast<std::size_t>(best)];
      const glm::dvec3 p(onAxis.x, bestHeight, onAxis.z);
      Candidate hold;
      hold.grasp.p = p;
      hold.grasp.n = f.normal;
      hold.grasp.type = GraspType::Pendent;
      hold.grasp.score = 1.0;  // a bar is the best handhold: preferred over its own edges when merged
      hold.grasp.face = best;
      hold.probes[0] = p + f.normal * probe;  // room for the hand under the bar
      hold.probeCount = 1;
      holds.push_back(hold);
    });
  }

  std::uint32_t findRootConst(std::uint32_t v) const {
    while (parent_[v] != v) v = parent_[v];
    return v;
  }

  const TriangleMesh& mesh_;
  const GraspParams& params_;
  const double cosSlope_, cosFriction_;
  FaceTable faces_;
  std::unique_ptr<ColumnGrid> columns_;
  std::unique_ptr<CollisionWorld> world_;
  std::unique_ptr<XZMask> nearObstacle_;
  double expectedLoadPoints_ = 0.0;      // lattice points on load-bearing area (an upper bound)  // where the world has a triangle within a foot's reach
  std::vector<std::uint32_t> weld_;    // vertex -> representative vertex at the same position
  std::vector<std::uint32_t> parent_;  // union-find over representatives: connected parts
  std::vector<char> openPart_;         // by part root: has a boundary edge
  std::vector<int> neighbour_;         // 3 * face + corner -> the face across that edge, or -1
};

// ------------------------------------------------------------------------------------------
// 2D

struct Segment2 {
  glm::dvec2 a, b;
};

double cross2(const glm::dvec2& x, const glm::dvec2& y) { return x.x * y.y - x.y * y.x; }

double segmentDistance(const glm::dvec2& p, const Segment2& s) {
  const glm::dvec2 d = s.b - s.a;
  const double length2 = glm::dot(d, d);
  const double t = length2 > 0 ? std::clamp(glm::dot(p - s.a, d) / length2, 0.0, 1.0) : 0.0;
  return glm::length(p - (s.a + t * d));
}

bool segmentsCross(const glm::dvec2& p, const glm::dvec2& q, const Segment2& s) {
  const double d1 = cross2(q - p, s.a - p), d2 = cross2(q - p, s.b - p);
  const double d3 = cross2(s.b - s.a, p - s.a), d4 = cross2(s.b - s.a, q - s.a);
  return ((d1 <= 0 && d2 >= 0) || (d1 >= 0 && d2 <= 0)) && ((d3 <= 0 && d4 >= 0) || (d3 >= 0 && d4 <= 0));
}

class SectionExtractor {
 public:
  SectionExtractor(const Section& section, const GraspParams& params, const std::vector<glm::dvec2>& freePoints)
      : section_(section), params_(params), cosSlope_(std::cos(params.slopeLimitDeg * kDegree)),
        cosFriction_(std::cos(params.frictionConeDeg * kDegree) - GraspParams::kConeCosineTolerance),
        sides_(orientSectionByFreeSpace(section, freePoints)) {
    for (const Polyline2& line : section.polylines) {
      const std::size_t n = line.points.size();
      const std::size_t count = line.closed ? (n >= 3 ? n : 0) : (n >= 2 ? n - 1 : 0);
      for (std::size_t i = 0; i < count; ++i) {
        const Segment2 s{line.points[i], line.points[(i + 1) % n]};
        all_.push_back(s);
        if (line.closed) closed_.push_back(s);
      }
    }
  }

  std::vector<GraspPoint> run() {
    std::vector<GraspPoint> points;
    for (std::size_t i = 0; i < section_.polylines.size(); ++i) addPolyline(static_cast<int>(i), points);
    return mergeClosePoints(points, params_.mergeFraction * params_.spacing);
  }

 private:
  // Even-odd over all closed polylines.
  bool insideSolid(const glm::dvec2& p) const {
    bool inside = false;
    for (const Segment2& s : closed_)
      if ((s.a.y > p.y) != (s.b.y > p.y)) {
        const double x = s.a.x + (p.y - s.a.y) * (s.b.x - s.a.x) / (s.b.y - s.a.y);
        if (x > p.x) inside = !inside;
      }
    return inside;
  }
  double distanceToSection(const glm::dvec2& p) const {
    double best = HUGE_VAL;
    for (const Segment2& s : all_) best = std::min(best, segmentDistance(p, s));
    return best;
  }
  bool verticalClear(const glm::dvec2& p, double from, double to) const {
    const glm::dvec2 a(p.x, p.y + from), b(p.x, p.y + to);
    for (const Segment2& s : all_)
      if (segmentsCross(a, b, s)) return false;
    return true;
  }
  bool handFits(const glm::dvec2& p, const glm::dvec2& normal) const {
    const double probe = 0.5 * params_.handWidth;
    const glm::dvec2 q = p + normal * probe;
    return !insideSolid(q) && distanceToSection(q) >= 0.9 * probe;
  }
  bool footSampleFree(const glm::dvec2& p) const {
    return !insideSolid(p + glm::dvec2(0.0, params_.footLift));
  }

  GraspPoint makePoint(const glm::dvec2& p, const glm::dvec2& n, GraspType type, double score, int line) const {
    GraspPoint g;
    g.p = section_.plane.toWorld(p);
    g.n = glm::normalize(n.x * section_.plane.u + n.y * section_.plane.v);
    g.type = type;
    g.score = score;
    g.polyline = line;
    return g;
  }

  // A walkable run: consecutive up-facing segments, as a chain of points with arc lengths.
  struct Run {
    std::vector<glm::dvec2> points;
    std::vector<double> arc;  // arc length at each point
    std::vector<glm::dvec2> normals;  // per segment
    double length() const { return arc.back(); }
    glm::dvec2 at(double s) const {
      const std::size_t i = std::min<std::size_t>(
          std::upper_bound(arc.begin(), arc.end(), s) - arc.begin(), arc.size() - 1);
      const std::size_t k = i == 0 ? 1 : i;
      const double span = arc[k] - arc[k - 1];
      const double t = span > 0 ? std::clamp((s - arc[k - 1]) / span, 0.0, 1.0) : 0.0;
      return points[k - 1] + t * (points[k] - points[k - 1]);
    }
  };

  // A foot of footLength centred at arc position s fits on the run, clear of solids.
  bool footFits(const Run& run, double s) const {
    const double half = 0.5 * params_.footLength;
    if (s - half < -1e-9 || s + half > run.length() + 1e-9) return false;
    for (double t : {-1.0, -0.5, 0.0, 0.5, 1.0})
      if (!footSampleFree(run.at(s + t * half))) return false;
    return true;
  }

  // `length` of the run next to its start (atStart) or end is free to stand on: a whole
  // foot (footLength) or a toe (toeLength).
  bool roomBeside(const Run& run, bool atStart, double length) const {
    if (run.length() < length - 1e-9) return false;
    for (double t : {0.25, 0.5, 0.75, 1.0}) {
      const double s = atStart ? t * length : run.length() - t * length;
      if (!footSampleFree(run.at(s))) return false;
    }
    return true;
  }

  // A holdable rim of a polyline: the vertex where the hand goes, the segments that bound
  // the rimWidth stretch around it, and the surface's total turn across it [rad].
  struct Rim {
    std::size_t vertex = 0, before = 0, after = 0;
    double turn = 0.0;
  };

  // A sharp vertex (one convex turn beyond edgeAngleDeg) is a rim on its own, as it always
  // was. Blunt convex vertices whose surrounding rimWidth of arc turns by more than
  // edgeAngleDeg in all (blunt turns only: convex positive, concave negative) make rounded
  // or chamfered rims: neighbouring ones (within rimWidth / 2) are one rim, held at the
  // vertex of the largest turn, ties at the one nearest the middle of the group.
  std::vector<Rim> findRims(const Polyline2& line, std::size_t segmentCount,
                            const std::vector<glm::dvec2>& normals) const {
    const std::vector<glm::dvec2>& pts = line.points;
    const std::size_t n = pts.size();
    const bool closed = line.closed;
    const std::size_t vertexCount = n;
    // Arc length at each vertex (closed: of the loop, with `perimeter` for wrap-around).
    std::vector<double> arc(vertexCount + 1, 0.0);
    for (std::size_t i = 0; i < segmentCount; ++i) arc[i + 1] = arc[i] + glm::length(pts[(i + 1) % n] - pts[i]);
    const double perimeter = arc[segmentCount];
    // Signed turn at each interior vertex.
    std::vector<double> turn(vertexCount, 0.0);
    std::vector<char> convex(vertexCount, 0);
    for (std::size_t v = closed ? 0 : 1; v < (closed ? n : n - 1); ++v) {
      const std::size_t in = (v + segmentCount - 1) % segmentCount, out = v % segmentCount;
      const glm::dvec2 n1 = normals[in], n2 = normals[out];
      if (glm::dot(n1, n1) == 0.0 || glm::dot(n2, n2) == 0.0) continue;
      const double angle = std::acos(std::clamp(glm::dot(n1, n2), -1.0, 1.0));
      const glm::dvec2 d2 = pts[(v + 1) % n] - pts[v];
      convex[v] = glm::dot(n1, d2) < 0.0;
      turn[v] = convex[v] ? angle : -angle;
    }
    const double threshold = params_.edgeAngleDeg * kDegree;
    std::vector<Rim> rims;
    std::vector<char> sharp(vertexCount, 0);
    for (std::size_t v = 0; v < vertexCount; ++v)
      if (convex[v] && turn[v] > threshold) {
        sharp[v] = 1;
        rims.push_back({v, (v + segmentCount - 1) % segmentCount, v % segmentCount, turn[v]});
      }
    auto bluntTurn = [&](std::size_t u) { return sharp[u] ? 0.0 : turn[u]; };
    const double half = 0.5 * params_.rimWidth;
    auto arcDistance = [&](std::size_t a, std::size_t b) {  // along the line, a before b
      double d = arc[b] - arc[a];
      if (closed && d < 0) d += perimeter;
      return d;
    };
    // The stretch around v: vertices within `half` before and after it, and the segments
    // that hold its two ends.
    struct Window {
      double turn = 0.0;
      std::size_t before = 0, after = 0;
    };
    auto window = [&](std::size_t v) {
      Window w;
      w.turn = bluntTurn(v);
      std::size_t steps = 0, u = v, segment = (v + segmentCount - 1) % segmentCount;
      while (steps++ < vertexCount) {  // backwards
        if (!closed && u == 0) break;
        const std::size_t previous = closed ? (u + n - 1) % n : u - 1;
        if (previous == v || arcDistance(previous, v) > half) break;
        u = previous;
        w.turn += bluntTurn(u);
        segment = (u + segmentCount - 1) % segmentCount;
        if (!closed && u == 0) segment = 0;
      }
      w.before = segment;
      steps = 0, u = v, segment = v % segmentCount;
      while (steps++ < vertexCount) {  // forwards
        if (!closed && u + 1 >= n) break;
        const std::size_t next = (u + 1) % n;
        if (next == v || arcDistance(v, next) > half) break;
        u = next;
        w.turn += bluntTurn(u);
        segment = closed ? u % segmentCount : std::min(u, segmentCount - 1);
      }
      w.after = segment;
      return w;
    };
    std::vector<Window> windows(vertexCount);
    std::vector<char> candidate(vertexCount, 0);
    for (std::size_t v = 0; v < vertexCount; ++v)
      if (convex[v] && !sharp[v]) {
        windows[v] = window(v);
        candidate[v] = windows[v].turn > threshold;
      }
    // Group candidates that follow one another within `half`; a closed loop's groups
    // start after a gap so a group never wraps into two.
    std::size_t first = 0;
    if (closed) {
      bool found = false;
      for (std::size_t v = 0; v < n && !found; ++v)
        if (candidate[v] && !candidate[(v + n - 1) % n]) first = v, found = true;
    }
    std::vector<std::size_t> group;
    auto flush = [&] {
      if (group.empty()) return;
      const double middle = 0.5 * arcDistance(group.front(), group.back());
      std::size_t best = group.front();
      double bestTurn = -HUGE_VAL, bestOffset = HUGE_VAL;
      for (std::size_t v : group) {
        const double offset = std::abs(arcDistance(group.front(), v) - middle);
        if (windows[v].turn > bestTurn + 1e-9 || (windows[v].turn > bestTurn - 1e-9 && offset < bestOffset)) {
          best = v;
          bestTurn = windows[v].turn;
          bestOffset = offset;
        }
      }
      rims.push_back({best, windows[best].before, windows[best].after, windows[best].turn});
      group.clear();
    };
    for (std::size_t step = 0; step < vertexCount; ++step) {
      const std::size_t v = (first + step) % vertexCount;
      if (!candidate[v]) continue;
      if (!group.empty() && arcDistance(group.back(), v) > half) flush();
      group.push_back(v);
    }
    flush();
    return rims;
  }

  void addPolyline(int index, std::vector<GraspPoint>& points) const {
    const Polyline2& line = section_.polylines[static_cast<std::size_t>(index)];
    const std::vector<glm::dvec2>& pts = line.points;
    const std::size_t n = pts.size();
    const std::size_t segmentCount = line.closed ? (n >= 3 ? n : 0) : (n >= 2 ? n - 1 : 0);
    if (segmentCount == 0) return;
    // Outward side of each segment: a closed loop's outside; on an open polyline, where
    // the free space is, segment by segment (geometry/Orientation.h).
    const std::vector<signed char>& sides = sides_.side[static_cast<std::size_t>(index)];
    std::vector<glm::dvec2> normals(segmentCount);
    // walkable: within the slope limit; bearing: within the friction cone (friction holds).
    std::vector<char> walkable(segmentCount), bearing(segmentCount);
    for (std::size_t i = 0; i < segmentCount; ++i) {
      const glm::dvec2 d = pts[(i + 1) % n] - pts[i];
      const double length = glm::length(d);
      normals[i] = length > 0 ? double(sides[i]) * glm::dvec2(d.y, -d.x) / length : glm::dvec2(0.0);
      walkable[i] = length > 0 && normals[i].y >= cosSlope_;
      bearing[i] = length > 0 && normals[i].y >= cosFriction_;
    }

    // Runs of load-bearing segments (within the friction cone); a closed loop starts after
    // one that is not.
    std::size_t start = 0;
    if (line.closed) {
      for (std::size_t i = 0; i < segmentCount; ++i)
        if (!bearing[i]) {
          start = (i + 1) % segmentCount;
          break;
        }
    }
    std::vector<int> runOfSegment(segmentCount, -1);
    std::vector<Run> runs;
    std::vector<std::vector<std::size_t>> runSegments;
    for (std::size_t step = 0; step < segmentCount; ++step) {
      const std::size_t i = (start + step) % segmentCount;
      if (!bearing[i]) continue;
      const std::size_t previous = (i + segmentCount - 1) % segmentCount;
      const bool continues = step > 0 && bearing[previous] && (line.closed || i > 0) &&
                             runOfSegment[previous] == static_cast<int>(runs.size()) - 1 && !runs.empty();
      if (!continues) {
        runs.emplace_back();
        runSegments.emplace_back();
        runs.back().points.push_back(pts[i]);
        runs.back().arc.push_back(0.0);
      }
      Run& run = runs.back();
      const glm::dvec2 next = pts[(i + 1) % n];
      run.arc.push_back(run.arc.back() + glm::length(next - run.points.back()));
      run.points.push_back(next);
      run.normals.push_back(normals[i]);
      runSegments.back().push_back(i);
      runOfSegment[i] = static_cast<int>(runs.size()) - 1;
    }

    // Footholds on the run's a-lattice (a is monotonic along a walkable run).
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const Run& run = runs[r];
      if (run.length() < params_.footLength - 1e-9) continue;
      for (std::size_t k = 0; k + 1 < run.points.size(); ++k) {
        const glm::dvec2 a = run.points[k], b = run.points[k + 1];
        const double lo = std::min(a.x, b.x), hi = std::max(a.x, b.x);
        forLatticeValues(lo, hi, params_.spacing, [&](double c) {
          const double t = (c - a.x) / (b.x - a.x);
          const glm::dvec2 p = a + t * (b - a);
          const double s = run.arc[k] + t * (run.arc[k + 1] - run.arc[k]);
          if (!footFits(run, s)) return;
          if (!verticalClear(p, params_.footLift, params_.freeHeight)) return;
          const double flatness = std::clamp((run.normals[k].y - cosSlope_) / (1.0 - cosSlope_), 0.0, 1.0);
          points.push_back(makePoint(p, run.normals[k], GraspType::Load, 0.5 + 0.5 * flatness, index));
        });
      }
    }

    // Holdable rims: the surface's total turn over a hand-sized stretch (rimWidth of arc,
    // centred on a convex vertex) must exceed edgeAngleDeg, so a rounded or chamfered rim
    // made of many blunt facets holds like one sharp corner.
    const std::vector<Rim> rims = findRims(line, segmentCount, normals);
    for (const Rim& rim : rims) {
      const glm::dvec2 n1 = normals[rim.before], n2 = normals[rim.after];
      const glm::dvec2 sum = n1 + n2;
      if (glm::length(sum) < 1e-9) continue;
      const glm::dvec2 p = pts[rim.vertex];
      // A sharp corner: a hand fits on both faces. A rim of several facets curves away
      // under a probe off one face, so there the hand is probed along the rim's normal.
      const bool sharp = rim.before == (rim.vertex + segmentCount - 1) % segmentCount && rim.after == rim.vertex % segmentCount;
      if (sharp ? !handFits(p, n1) || !handFits(p, n2) : !handFits(p, glm::normalize(sum))) continue;
      const std::size_t upper = n1.y >= n2.y ? rim.before : rim.after;
      if (normals[upper].y <= 0.0) continue;  // a hand hooks over a rim from above
      const double edgeScore = edgeHoldScore(std::cos(std::min(rim.turn, kPi)));  // a sum may pass 180 deg
      GraspType type = GraspType::Pendent;
      double score = edgeScore;
      if (walkable[upper] && runOfSegment[upper] >= 0) {
        const Run& run = runs[static_cast<std::size_t>(runOfSegment[upper])];
        // The rim is where the run starts (the segment after it is the upper one) or ends.
        // A whole foot beside it scores as a ledge; a toe's room (a jug) as half of one.
        if (roomBeside(run, upper == rim.after, params_.footLength)) {
          type = GraspType::Hybrid;
          score = 0.5 * edgeScore + 0.5;
        } else if (roomBeside(run, upper == rim.after, params_.toeLength)) {
          type = GraspType::Hybrid;
          score = 0.5 * edgeScore + 0.25;
        }
      }
      points.push_back(makePoint(p, glm::normalize(sum), type, score, index));
    }

    // Thin closed polygons (bar cross-sections): one pendent point at the lowest point.
    if (line.closed) addBarPoint(index, line, points);
  }

  void addBarPoint(int index, const Polyline2& line, std::vector<GraspPoint>& points) const {
    const std::vector<glm::dvec2>& pts = line.points;
    const std::size_t n = pts.size();
    if (n < 3) return;
    std::vector<glm::dvec2> directions;
    for (int k = 0; k < 36; ++k) directions.emplace_back(std::cos(k * kPi / 36), std::sin(k * kPi / 36));
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dvec2 d = pts[(i + 1) % n] - pts[i];
      if (glm::length(d) > 0) directions.push_back(glm::normalize(glm::dvec2(-d.y, d.x)));
    }
    auto width = [&](const glm::dvec2& direction) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (const glm::dvec2& p : pts) {
        lo = std::min(lo, glm::dot(p, direction));
        hi = std::max(hi, glm::dot(p, direction));
      }
      return hi - lo;
    };
    double thinnest = HUGE_VAL;
    glm::dvec2 thinDirection(0.0, 1.0);
    for (const glm::dvec2& d : directions) {
      const double w = width(d);
      if (w < thinnest) thinnest = w, thinDirection = d;
    }
    if (thinnest > params_.barMaxThickness) return;
    if (width(glm::dvec2(-thinDirection.y, thinDirection.x)) > 2.0 * params_.barMaxThickness) return;
    double lowest = HUGE_VAL;
    for (const glm::dvec2& p : pts) lowest = std::min(lowest, p.y);
    double minA = HUGE_VAL, maxA = -HUGE_VAL;
    for (const glm::dvec2& p : pts)
      if (p.y <= lowest + 1e-9) minA = std::min(minA, p.x), maxA = std::max(maxA, p.x);
    const glm::dvec2 p(0.5 * (minA + maxA), lowest);
    if (!handFits(p, glm::dvec2(0.0, -1.0))) return;
    points.push_back(makePoint(p, glm::dvec2(0.0, -1.0), GraspType::Pendent, 1.0, index));
  }

  const Section& section_;
  const GraspParams& params_;
  const double cosSlope_, cosFriction_;
  const SectionSides sides_;
  std::vector<Segment2> all_, closed_;
};

}  // namespace

std::vector<GraspPoint> extractGrasps(const TriangleMesh& mesh, const GraspParams& params) {
  checkParams(params);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!std::isfinite(mesh.vertices[v].x) || !std::isfinite(mesh.vertices[v].y) || !std::isfinite(mesh.vertices[v].z))
      throw InputError("mesh: vertex " + std::to_string(v) + " is not finite");
  for (const glm::uvec3& t : mesh.triangles)
    if (t.x >= mesh.vertices.size() || t.y >= mesh.vertices.size() || t.z >= mesh.vertices.size())
      throw InputError("mesh: a triangle has a vertex index out of range");
  // Outward normals are what the load and edge tests read: fix faces wound the wrong way.
  TriangleMesh oriented = mesh;
  orientByFreeSpace(oriented);
  Extractor extractor(oriented, params);
  return extractor.run();
}

std::vector<GraspPoint> extractSectionGrasps(const Section& section, const GraspParams& params,
                                             const std::vector<glm::dvec3>& freePoints) {
  checkParams(params);
  std::vector<glm::dvec2> inPlane;
  for (const glm::dvec3& p : freePoints) inPlane.push_back(section.plane.toPlane(p));
  SectionExtractor extractor(section, params, inPlane);
  return extractor.run();
}

}  // namespace clamber
