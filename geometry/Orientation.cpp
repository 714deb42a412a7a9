#include "geometry/Orientation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/Collision.h"

namespace clamber {

namespace {

constexpr float kDownFacing = -0.17f;  // normal.y below this: facing down by more than ~10 deg

std::vector<std::size_t> downFacingUnderOpenSky(const TriangleMesh& mesh) {
  std::vector<std::size_t> faces;
  if (mesh.triangles.empty()) return faces;
  glm::vec3 lo(HUGE_VALF), hi(-HUGE_VALF);
  for (const glm::vec3& v : mesh.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const float extent = glm::length(hi - lo);
  const float lift = 1e-4f * extent + 1e-5f;  // off the face itself, well below any real gap
  std::vector<std::size_t> candidates;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    const glm::vec3 n = glm::cross(mesh.vertices[t.y] - mesh.vertices[t.x], mesh.vertices[t.z] - mesh.vertices[t.x]);
    const float length = glm::length(n);
    if (length > 0.0f && n.y / length < kDownFacing) candidates.push_back(f);
  }
  if (candidates.empty()) return faces;
  const CollisionWorld world(mesh);
  for (std::size_t f : candidates) {
    const glm::uvec3& t = mesh.triangles[f];
    const glm::vec3 centre = (mesh.vertices[t.x] + mesh.vertices[t.y] + mesh.vertices[t.z]) / 3.0f;
    const glm::vec3 from(centre.x, centre.y + lift, centre.z);
    const glm::vec3 to(centre.x, hi.y + 1.0f, centre.z);
    if (!world.segmentHits(from, to)) faces.push_back(f);
  }
  return faces;
}

}  // namespace

std::size_t countDownFacingUnderOpenSky(const TriangleMesh& mesh) { return downFacingUnderOpenSky(mesh).size(); }

std::size_t orientByFreeSpace(TriangleMesh& mesh) {
  const std::size_t count = mesh.triangles.size();
  if (count == 0) return 0;
  // Weld by exact position (a soup of separate faces, as STL stores them, joins here too).
  std::map<std::array<float, 3>, unsigned> weld;
  std::vector<unsigned> id(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const glm::vec3& p = mesh.vertices[v];
    id[v] = weld.emplace(std::array<float, 3>{p.x, p.y, p.z}, unsigned(weld.size())).first->second;
  }
  // Edges shared by exactly two faces; each face's direction along it (+1 from the lower id).
  struct Use {
    std::size_t face;
    int direction;
  };
  std::map<std::pair<unsigned, unsigned>, std::vector<Use>> edges;
  for (std::size_t f = 0; f < count; ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    const unsigned corner[3] = {id[t.x], id[t.y], id[t.z]};
    for (int k = 0; k < 3; ++k) {
      const unsigned a = corner[k], b = corner[(k + 1) % 3];
      if (a == b) continue;
      edges[{std::min(a, b), std::max(a, b)}].push_back({f, a < b ? 1 : -1});
    }
  }
  std::vector<std::vector<Use>> across(count);  // neighbour and whether it runs the same way
  for (const auto& [key, uses] : edges) {
    if (uses.size() != 2 || uses[0].face == uses[1].face) continue;  // open or non-manifold
    const int same = uses[0].direction == uses[1].direction ? 1 : 0;
    across[uses[0].face].push_back({uses[1].face, same});
    across[uses[1].face].push_back({uses[0].face, same});
  }
  // Components wound consistently: flipped[f] relative to the input, from the component's
  // first face (breadth first; a non-orientable strip keeps the first verdict met).
  std::vector<int> component(count, -1);
  std::vector<char> flipped(count, 0);
  int components = 0;
  for (std::size_t seed = 0; seed < count; ++seed) {
    if (component[seed] >= 0) continue;
    std::vector<std::size_t> queue{seed};
    component[seed] = components;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::size_t f = queue[head];
      for (const Use& n : across[f])
        if (component[n.face] < 0) {
          component[n.face] = components;
          flipped[n.face] = char(flipped[f] ^ n.direction);  // same way along the edge: flip it
          queue.push_back(n.face);
        }
    }
    ++components;
  }
  // Evidence per component, by area, in its consistent winding: faces under open sky whose
  // normal points down (wound the wrong way) against those whose normal points up.
  glm::vec3 lo(HUGE_VALF), hi(-HUGE_VALF);
  for (const glm::vec3& v : mesh.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const float lift = 1e-4f * glm::length(hi - lo) + 1e-5f;
  const CollisionWorld world(mesh);
  std::vector<double> wrong(std::size_t(components), 0.0), right(std::size_t(components), 0.0);
  for (std::size_t f = 0; f < count; ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    glm::vec3 n = glm::cross(mesh.vertices[t.y] - mesh.vertices[t.x], mesh.vertices[t.z] - mesh.vertices[t.x]);
    const float length = glm::length(n);
    if (!(length > 0.0f)) continue;
    if (flipped[f]) n = -n;
    if (std::abs(n.y / length) <= -kDownFacing) continue;  // steep: no verdict
    const glm::vec3 centre = (mesh.vertices[t.x] + mesh.vertices[t.y] + mesh.vertices[t.z]) / 3.0f;
    if (world.segmentHits(glm::vec3(centre.x, centre.y + lift, centre.z), glm::vec3(centre.x, hi.y + 1.0f, centre.z)))
      continue;
    (n.y < 0.0f ? wrong : right)[std::size_t(component[f])] += 0.5 * double(length);
  }
  // A component with evidence takes its consistent winding, turned over as a whole when more
  // of its open-sky area faces down; one without any keeps the input's.
  std::size_t changed = 0;
  for (std::size_t f = 0; f < count; ++f) {
    const std::size_t c = std::size_t(component[f]);
    if (wrong[c] == 0.0 && right[c] == 0.0) continue;
    if ((flipped[f] != 0) != (wrong[c] > right[c])) {
      std::swap(mesh.triangles[f].y, mesh.triangles[f].z);
      ++changed;
    }
  }
  return changed;
}

namespace {

constexpr double kSideWindow = 1.0;  // m of arc either side of a segment whose verdicts it follows
constexpr double kVerdictSpacing = 0.25;  // m between a segment's verdict points
constexpr double kThinGap = 0.3;     // m: less room than this between two surfaces is no free space

// The old whole-polyline rule: the side whose normals point up on the whole. The sum of the
// right normals' y is -(total dx), so it is the sign of front.x - back.x.
signed char wholePolylineSide(const Polyline2& line) {
  return line.points.front().x - line.points.back().x >= 0.0 ? 1 : -1;
}

constexpr double kReachCell = 0.05;     // m: the flood's grid (the planner's voxel)
constexpr double kReachMargin = 1.0;    // m of path: a side this much nearer the free points is free
constexpr double kReachProbe = 0.3;     // m: how far off a segment a side's free cell is looked for
// A side counts as reached when its path is at most this times its grid (L1) distance from the
// nearest free point plus kReachDetour: a way over steps and round a corner, not one out of the
// level and back in through the void beyond its surfaces.
constexpr double kReachStretch = 1.25;
constexpr double kReachDetour = 2.0;  // m
constexpr std::size_t kReachCells = 4'000'000;  // at most (a coarser grid for a larger section)

// The section's free space as the points known free reach it: 4-connected cells of a grid that
// no segment crosses, each with its path length (in cells) from the nearest free point.
class Reach {
 public:
  Reach(const Section& section, const std::vector<glm::dvec2>& freePoints) {
    lo_ = glm::dvec2(HUGE_VAL), hi_ = glm::dvec2(-HUGE_VAL);
    for (const Polyline2& line : section.polylines)
      for (const glm::dvec2& p : line.points) lo_ = glm::min(lo_, p), hi_ = glm::max(hi_, p);
    for (const glm::dvec2& p : freePoints) lo_ = glm::min(lo_, p), hi_ = glm::max(hi_, p);
    const bool anyOpen = std::any_of(section.polylines.begin(), section.polylines.end(), [](const Polyline2& line) { return !line.closed; });
    if (!(lo_.x <= hi_.x) || freePoints.empty() || !anyOpen) return;  // closed polylines keep their winding
    lo_ -= glm::dvec2(1.0), hi_ += glm::dvec2(1.0);  // room to flood around the section's ends
    const glm::dvec2 size = hi_ - lo_;
    cell_ = std::max(kReachCell, std::sqrt(size.x * size.y / double(kReachCells)));
    nx_ = int(std::ceil(size.x / cell_)) + 1, ny_ = int(std::ceil(size.y / cell_)) + 1;
    std::vector<char> blocked(std::size_t(nx_) * std::size_t(ny_), 0);
    for (const Polyline2& line : section.polylines) {
      const std::size_t n = line.points.size();
      const std::size_t count = line.closed ? (n >= 3 ? n : 0) : (n >= 2 ? n - 1 : 0);
      for (std::size_t i = 0; i < count; ++i) {
        const glm::dvec2 a = line.points[i], b = line.points[(i + 1) % n];
        const int steps = int(std::ceil(2.0 * glm::length(b - a) / cell_)) + 1;
        for (int k = 0; k <= steps; ++k) blocked[index(a + (double(k) / steps) * (b - a))] = 1;
      }
    }
    distance_.assign(blocked.size(), -1);
    std::vector<std::size_t> queue;
    for (const glm::dvec2& p : freePoints) {
      const std::size_t c = index(p);
      if (!blocked[c] && distance_[c] < 0) distance_[c] = 0, queue.push_back(c), sources_.push_back(c);
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::size_t c = queue[head];
      const int x = int(c % std::size_t(nx_)), y = int(c / std::size_t(nx_));
      const std::size_t next[4] = {c - 1, c + 1, c - std::size_t(nx_), c + std::size_t(nx_)};
      const bool inside[4] = {x > 0, x + 1 < nx_, y > 0, y + 1 < ny_};
      for (int k = 0; k < 4; ++k)
        if (inside[k] && !blocked[next[k]] && distance_[next[k]] < 0) {
          distance_[next[k]] = distance_[c] + 1;
          queue.push_back(next[k]);
        }
    }
    blocked_ = std::move(blocked);
  }
  bool empty() const { return distance_.empty(); }
  // Path length (m) from the free points to the first open cell off `p` along `normal` (within
  // kReachProbe); -1 when that cell is not reached or only the long way round (kReachStretch),
  // -2 when every cell there is blocked.
  double along(const glm::dvec2& p, const glm::dvec2& normal) const {
    for (double off = 0.75 * cell_; off <= kReachProbe; off += 0.5 * cell_) {
      const std::size_t c = index(p + off * normal);
      if (blocked_[c]) continue;
      if (distance_[c] < 0) return -1.0;
      long l1 = -1;
      for (std::size_t s : sources_) {
        const long d = std::labs(long(c % std::size_t(nx_)) - long(s % std::size_t(nx_))) +
                       std::labs(long(c / std::size_t(nx_)) - long(s / std::size_t(nx_)));
        if (l1 < 0 || d < l1) l1 = d;
      }
      const double path = cell_ * distance_[c];
      return path <= kReachStretch * cell_ * double(l1) + kReachDetour ? path : -1.0;
    }
    return -2.0;
  }

 private:
  std::size_t index(const glm::dvec2& p) const {
    const int x = std::clamp(int((p.x - lo_.x) / cell_), 0, nx_ - 1), y = std::clamp(int((p.y - lo_.y) / cell_), 0, ny_ - 1);
    return std::size_t(y) * std::size_t(nx_) + std::size_t(x);
  }
  glm::dvec2 lo_{0.0}, hi_{0.0};
  double cell_ = kReachCell;
  int nx_ = 0, ny_ = 0;
  std::vector<char> blocked_;
  std::vector<int> distance_;
  std::vector<std::size_t> sources_;  // the free points' cells
};

// A segment with free space on both sides, each reached the short way and neither 1 m sooner,
// is a slab seen edge on (a floating platform, a table top, a ledge whose front and underside
// the cut missed): a person stands on it, so its top is the outward side, unless it is
// steeper than this (normal.y at most 0.17, ~80 degrees: a thin wall, no top to stand on).
constexpr double kSlabSlope = 0.17;

// +1: the right side (d.y, -d.x) of the segment a -> b is free by the reach, -1 the left,
// 0 no verdict; a weighted sum over points every kVerdictSpacing along it.
double reachVerdict(const Reach& reach, const glm::dvec2& a, const glm::dvec2& b) {
  const double length = glm::length(b - a);
  if (reach.empty() || !(length > 0.0)) return 0.0;
  const glm::dvec2 right = glm::dvec2(b.y - a.y, a.x - b.x) / length;
  const double rightUp = right.y;
  const int samples = std::max(1, int(std::ceil(length / kVerdictSpacing)));
  double sum = 0.0;
  for (int k = 0; k < samples; ++k) {
    const glm::dvec2 m = a + ((k + 0.5) / samples) * (b - a);
    const double r = reach.along(m, right), l = reach.along(m, -right);
    int side = 0;
    if (r >= 0.0 && l < 0.0) side = 1;
    else if (l >= 0.0 && r < 0.0) side = -1;
    else if (r >= 0.0 && l >= 0.0 && std::abs(r - l) >= kReachMargin) side = r < l ? 1 : -1;
    else if (r >= 0.0 && l >= 0.0 && std::abs(rightUp) > kSlabSlope) side = rightUp > 0.0 ? 1 : -1;
    sum += side * length / samples;
  }
  return sum;
}

}  // namespace

SectionSides orientSectionByFreeSpace(const Section& section, const std::vector<glm::dvec2>& freePoints) {
  const Reach reach(section, freePoints);
  struct Open {
    glm::dvec2 a, b;
    std::size_t line;
  };
  std::vector<Open> open;
  for (std::size_t l = 0; l < section.polylines.size(); ++l) {
    const Polyline2& line = section.polylines[l];
    if (!line.closed)
      for (std::size_t i = 0; i + 1 < line.points.size(); ++i) open.push_back({line.points[i], line.points[i + 1], l});
  }
  // Segments of the same polyline as `self` crossed by the vertical line x below height y
  // (half-open in x, so a line through a shared vertex counts it once), leaving out `self`;
  // and the gaps to the nearest crossing below and above (infinite when there is none). Only
  // the segment's own chain counts: game levels are built of overlapping brushes, and a floor
  // cut as its own polyline runs on under a ledge or a block standing on it.
  struct Vertical {
    std::size_t below = 0;
    double gapBelow = HUGE_VAL, gapAbove = HUGE_VAL;
  };
  auto vertical = [&](double x, double y, std::size_t self) {
    Vertical v;
    for (std::size_t k = 0; k < open.size(); ++k) {
      if (k == self || open[k].line != open[self].line) continue;
      const Open& s = open[k];
      if ((s.a.x > x) == (s.b.x > x)) continue;
      const double t = (x - s.a.x) / (s.b.x - s.a.x);
      const double h = s.a.y + t * (s.b.y - s.a.y);
      if (h < y) {
        ++v.below;
        v.gapBelow = std::min(v.gapBelow, y - h);
      } else {
        v.gapAbove = std::min(v.gapAbove, h - y);
      }
    }
    return v;
  };

  SectionSides result;
  std::size_t openIndex = 0;
  for (const Polyline2& line : section.polylines) {
    const std::size_t n = line.points.size();
    std::vector<signed char>& sides = result.side.emplace_back();
    if (line.closed) {
      double area2 = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 &p = line.points[i], &q = line.points[(i + 1) % n];
        area2 += p.x * q.y - p.y * q.x;
      }
      sides.assign(n >= 3 ? n : 0, area2 >= 0.0 ? 1 : -1);
      continue;
    }
    const std::size_t count = n >= 2 ? n - 1 : 0;
    // Weighted verdicts (+w: right side outward) and where each segment begins and ends
    // along the arc.
    std::vector<double> verdict(count, 0.0), begin(count, 0.0), end(count, 0.0);
    double arc = 0.0;
    for (std::size_t i = 0; i < count; ++i, ++openIndex) {
      const glm::dvec2 a = line.points[i], b = line.points[i + 1];
      const double length = glm::length(b - a);
      begin[i] = arc;
      arc += length;
      end[i] = arc;
      const double dx = b.x - a.x;
      if (std::abs(dx) < 1e-9 || !(length > 0.0)) continue;
      // Verdicts at points every kVerdictSpacing along it (a long floor may run on under a
      // block for part of its length), each weighted by its share of the horizontal extent.
      const int samples = std::max(1, static_cast<int>(std::ceil(std::abs(dx) / kVerdictSpacing)));
      const bool rightIsUp = dx < 0.0;  // right normal (d.y, -d.x) / length has y = -dx / length
      for (int k = 0; k < samples; ++k) {
        const glm::dvec2 m = a + ((k + 0.5) / samples) * (b - a);
        const Vertical v = vertical(m.x, m.y, openIndex);
        // Parity, unless one side is too thin for a body (kThinGap) and the other is not (a
        // slab whose top and underside are one chain).
        bool freeAbove = v.below % 2 == 0;
        if (v.gapBelow < kThinGap && v.gapAbove >= kThinGap) freeAbove = true;
        if (v.gapAbove < kThinGap && v.gapBelow >= kThinGap) freeAbove = false;
        verdict[i] += (freeAbove == rightIsUp ? 1.0 : -1.0) * std::abs(dx) / samples;
      }
    }
    // Prefix sums over segments, then the segments that reach within kSideWindow of arc of
    // this one (begin and end increase along the polyline).
    std::vector<double> prefix(count + 1, 0.0);
    for (std::size_t i = 0; i < count; ++i) prefix[i + 1] = prefix[i] + verdict[i];
    const signed char fallback = count == 0 ? 1 : (prefix[count] > 0.0 ? 1 : prefix[count] < 0.0 ? -1 : wholePolylineSide(line));
    sides.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t lo = std::lower_bound(end.begin(), end.end(), begin[i] - kSideWindow) - end.begin();
      const std::size_t hi = std::upper_bound(begin.begin(), begin.end(), end[i] + kSideWindow) - begin.begin();
      const double sum = prefix[hi] - prefix[lo];
      sides[i] = sum > 0.0 ? 1 : sum < 0.0 ? -1 : fallback;
      const double reached = reachVerdict(reach, line.points[i], line.points[i + 1]);
      if (reached != 0.0) {
        const signed char side = reached > 0.0 ? 1 : -1;
        if (side != sides[i]) ++result.reachOverruled;
        sides[i] = side;
        ++result.byReach;
      }
      ++result.openSegments;
      if (sides[i] != wholePolylineSide(line)) ++result.reorientedSegments;
    }
  }
  return result;
}

}  // namespace clamber
