// Voxelisation (paper 3.2, after RPP [17]): occupancy from an exact triangle/box overlap
// test for surface cells plus an inside test for the rest, and OpenVDB's narrow-band
// distance field. All geometry is done in the frame's continuous index space, where cell
// c covers [c - 0.5, c + 0.5] on each axis (and, on a planar grid, only w = 0).
#include "fields/Voxelize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "fields/SdfVolume.h"
#include "geometry/Error.h"

namespace clamber {

void initializeOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr transformOf(const GridFrame& frame) {
  const double s = frame.voxelSize;
  const glm::dvec3 &u = frame.axisU, &v = frame.axisV, &w = frame.axisW, &o = frame.origin;
  const bool worldAligned = u == glm::dvec3(1, 0, 0) && v == glm::dvec3(0, 1, 0) && w == glm::dvec3(0, 0, 1);
  if (worldAligned) {
    auto transform = openvdb::math::Transform::createLinearTransform(s);
    transform->postTranslate(openvdb::Vec3d(o.x, o.y, o.z));
    return transform;
  }
  // OpenVDB maps row vectors: world = [i j k 1] * M, so the axes are M's rows.
  const openvdb::math::Mat4d m(u.x * s, u.y * s, u.z * s, 0.0,  //
                               v.x * s, v.y * s, v.z * s, 0.0,  //
                               w.x * s, w.y * s, w.z * s, 0.0,  //
                               o.x, o.y, o.z, 1.0);
  return openvdb::math::Transform::createLinearTransform(m);
}

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Budget per narrow-band voxel of meshToVolume: float value + Int32 closest-triangle index,
// in partly filled 8^3 leaves, plus its temporary masks.
constexpr double kSdfBytesPerBandVoxel = 24.0;
// occupancy (1 B) + wavefront distance (4 B) + wavefront BFS queue (4 B) per cell.
constexpr double kBytesPerCell = 9.0;
constexpr double kGiB = double(std::size_t(1) << 30);
// Beyond this the int cell coordinates would overflow; the cap refuses such grids anyway.
constexpr double kMaxIndex = 1.0e9;

void checkVoxelSize(double voxelSize) {
  if (!(voxelSize > 0.0) || !std::isfinite(voxelSize)) {
    char text[64];
    std::snprintf(text, sizeof text, "%g", voxelSize);
    throw InputError("voxel size must be a positive finite number of metres, got " + std::string(text));
  }
}

std::vector<glm::dvec3> toIndexSpace(const TriangleMesh& mesh, const GridFrame& frame) {
  std::vector<glm::dvec3> points(mesh.vertices.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1 << 14),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t n = range.begin(); n != range.end(); ++n)
                        points[n] = frame.toIndex(glm::dvec3(mesh.vertices[n]));
                    });
  return points;
}

// The grid's cell box and the (possibly astronomically large) cell count, before any
// allocation: used by the memory-cap check.
struct GridPlan {
  CellBox box;
  double cellCount = 0.0;
  double bandVoxels = 0.0;  // estimated active voxels of the sdf
};

// Does triangle w-range [w0, w1] come within `reach` cells of the plane w = 0?
bool nearPlane(double w0, double w1, double reach) { return w1 >= -reach && w0 <= reach; }

GridPlan planGrid(const TriangleMesh& mesh, const std::vector<glm::dvec3>& points,
                  const VoxelizeOptions& options) {
  if (mesh.triangles.empty()) throw InputError("mesh has no triangles");
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const glm::dvec3& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError("mesh has a non-finite vertex coordinate");
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const double padding = std::max(0, options.paddingCells);
  glm::dvec3 cellLo = glm::floor(lo + 0.5) - padding, cellHi = glm::floor(hi + 0.5) + padding;
  if (options.planar) cellLo.z = cellHi.z = 0.0;
  const glm::dvec3 dims = cellHi - cellLo + 1.0;

  GridPlan plan;
  plan.cellCount = dims.x * dims.y * dims.z;

  // Narrow band: about 2*band voxels per unit of surface area (index units), limited by
  // the box itself grown by the band.
  const double band = std::max(1.0, options.sdfBandVoxels);
  const double reach = band + 1.0;
  double area = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 &a = points[t.x], &b = points[t.y], &c = points[t.z];
    if (options.planar && !nearPlane(std::min({a.z, b.z, c.z}), std::max({a.z, b.z, c.z}), reach))
      continue;
    area += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  const double thickness = 2.0 * band + 1.0;
  double bandLimit = (dims.x + 2 * band) * (dims.y + 2 * band) *
                     (options.planar ? 2.0 * reach + 1.0 : dims.z + 2 * band);
  plan.bandVoxels = options.withSdf ? std::min(area * thickness, bandLimit) : 0.0;

  const bool indexable = std::max({std::abs(cellLo.x), std::abs(cellLo.y), std::abs(cellLo.z),
                                   std::abs(cellHi.x), std::abs(cellHi.y), std::abs(cellHi.z)}) < kMaxIndex;
  if (indexable) {
    plan.box.min = glm::ivec3(cellLo);
    plan.box.max = glm::ivec3(cellHi);
  } else {
    plan.cellCount = std::max(plan.cellCount, kMaxIndex * kMaxIndex);  // refused below
  }
  return plan;
}

double estimateBytes(const GridPlan& plan) {
  return plan.cellCount * kBytesPerCell + plan.bandVoxels * kSdfBytesPerBandVoxel;
}

// "2.98e10" for large counts, plain digits below a million.
std::string formatCount(double count) {
  char text[64];
  if (count < 1.0e6) {
    std::snprintf(text, sizeof text, "%.0f", count);
    return text;
  }
  int exponent = int(std::floor(std::log10(count)));
  double mantissa = count / std::pow(10.0, exponent);
  if (std::round(mantissa * 100.0) >= 1000.0) {
    mantissa /= 10.0;
    ++exponent;
  }
  std::snprintf(text, sizeof text, "%.2f", mantissa);
  std::string digits = text;
  while (digits.back() == '0') digits.pop_back();
  if (digits.back() == '.') digits.pop_back();
  return digits + "e" + std::to_string(exponent);
}

void checkMemory(const GridPlan& plan, const VoxelizeOptions& options) {
  const double bytes = estimateBytes(plan);
  if (bytes <= double(options.memoryCapBytes)) return;
  char text[256];
  std::snprintf(text, sizeof text, "voxel size %g m needs %.1f GiB for %s cells, more than the %g GiB cap",
                options.frame.voxelSize, bytes / kGiB, formatCount(plan.cellCount).c_str(),
                double(options.memoryCapBytes) / kGiB);
  throw InputError(text);
}

// Akenine-Möller's separating-axis test: does the triangle (a, b, c) overlap the box
// centred at the origin with half-extents h? Touching counts as overlap. h.z may be 0
// (a planar grid's cell is a square in the plane w = 0).
bool triangleOverlapsBox(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& h) {
  // Box face normals: the triangle's bounding box against the box.
  for (int axis = 0; axis < 3; ++axis) {
    if (std::min({a[axis], b[axis], c[axis]}) > h[axis]) return false;
    if (std::max({a[axis], b[axis], c[axis]}) < -h[axis]) return false;
  }
  // Triangle plane against the box.
  const glm::dvec3 e0 = b - a, e1 = c - b, e2 = a - c;
  const glm::dvec3 normal = glm::cross(e0, e1);
  const double planeRadius = glm::dot(h, glm::abs(normal));
  if (std::abs(glm::dot(normal, a)) > planeRadius) return false;
  // Cross products of the box axes with the triangle edges.
  const glm::dvec3 edges[3] = {e0, e1, e2};
  for (const glm::dvec3& e : edges) {
    const glm::dvec3 axes[3] = {{0.0, -e.z, e.y}, {e.z, 0.0, -e.x}, {-e.y, e.x, 0.0}};
    for (const glm::dvec3& axis : axes) {
      const double pa = glm::dot(axis, a), pb = glm::dot(axis, b), pc = glm::dot(axis, c);
      const double radius = glm::dot(h, glm::abs(axis));
      if (std::min({pa, pb, pc}) > radius || std::max({pa, pb, pc}) < -radius) return false;
    }
  }
  return true;
}

// Cells [first, last] whose closed extent [c - 0.5, c + 0.5] meets [lo, hi].
inline int firstCell(double lo) { return int(std::ceil(lo - 0.5)); }
inline int lastCell(double hi) { return int(std::floor(hi + 0.5)); }

// Marks every cell a triangle passes through. Triangles are bucketed into slabs along the
// slowest-varying grid axis (k in 3D, j on a planar grid); each slab is one task that owns
// its layers, so writes never race.
void markSurfaceCells(const TriangleMesh& mesh, const std::vector<glm::dvec3>& points, bool planar,
                      DenseGrid<std::uint8_t>& occupancy) {
  const CellBox box = occupancy.box;
  const int slabAxis = planar ? 1 : 2;
  const int layers = box.dims()[slabAxis];
  const int slabThickness = std::max(1, (layers + 63) / 64);
  const int slabCount = (layers + slabThickness - 1) / slabThickness;
  const glm::dvec3 half(0.5, 0.5, planar ? 0.0 : 0.5);

  auto slabRange = [&](const glm::uvec3& t, int& first, int& last) {
    const glm::dvec3 &a = points[t.x], &b = points[t.y], &c = points[t.z];
    if (planar && (std::min({a.z, b.z, c.z}) > 0.0 || std::max({a.z, b.z, c.z}) < 0.0)) return false;
    const double lo = std::min({a[slabAxis], b[slabAxis], c[slabAxis]});
    const double hi = std::max({a[slabAxis], b[slabAxis], c[slabAxis]});
    first = (std::max(firstCell(lo), box.min[slabAxis]) - box.min[slabAxis]) / slabThickness;
    last = (std::min(lastCell(hi), box.max[slabAxis]) - box.min[slabAxis]) / slabThickness;
    return first <= last;
  };

  // Counting sort of triangle indices into slabs.
  std::vector<std::size_t> start(slabCount + 1, 0);
  for (const glm::uvec3& t : mesh.triangles) {
    int first, last;
    if (slabRange(t, first, last))
      for (int s = first; s <= last; ++s) ++start[s + 1];
  }
  for (int s = 0; s < slabCount; ++s) start[s + 1] += start[s];
  std::vector<std::uint32_t> members(start[slabCount]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t n = 0; n < mesh.triangles.size(); ++n) {
      int first, last;
      if (slabRange(mesh.triangles[n], first, last))
        for (int s = first; s <= last; ++s) members[fill[s]++] = std::uint32_t(n);
    }
  }

  tbb::parallel_for(tbb::blocked_range<int>(0, slabCount, 1), [&](const tbb::blocked_range<int>& slabs) {
    for (int s = slabs.begin(); s != slabs.end(); ++s) {
      const int layerLo = box.min[slabAxis] + s * slabThickness;
      const int layerHi = std::min(box.max[slabAxis], layerLo + slabThickness - 1);
      for (std::size_t m = start[s]; m < start[s + 1]; ++m) {
        const glm::uvec3& t = mesh.triangles[members[m]];
        const glm::dvec3 &a = points[t.x], &b = points[t.y], &c = points[t.z];
        glm::ivec3 lo(firstCell(std::min({a.x, b.x, c.x})), firstCell(std::min({a.y, b.y, c.y})),
                      firstCell(std::min({a.z, b.z, c.z})));
        glm::ivec3 hi(lastCell(std::max({a.x, b.x, c.x})), lastCell(std::max({a.y, b.y, c.y})),
                      lastCell(std::max({a.z, b.z, c.z})));
        if (planar) lo.z = hi.z = 0;
        // A triangle inside one cell's extent overlaps it: no test needed (most triangles
        // of a fine mesh). Decided before the slab clipping below.
        const bool single = lo == hi;
        lo = glm::max(lo, box.min);
        hi = glm::min(hi, box.max);
        lo[slabAxis] = std::max(lo[slabAxis], layerLo);
        hi[slabAxis] = std::min(hi[slabAxis], layerHi);
        for (int k = lo.z; k <= hi.z; ++k)
          for (int j = lo.y; j <= hi.y; ++j)
            for (int i = lo.x; i <= hi.x; ++i) {
              std::uint8_t& cell = occupancy.at({i, j, k});
              if (cell) continue;
              const glm::dvec3 centre(i, j, k);
              if (single || triangleOverlapsBox(a - centre, b - centre, c - centre, half)) cell = 1;
            }
      }
    }
  });
}

// Closed meshes: a cell the surface misses is occupied iff its centre is inside a solid.
// Inside means a positive winding number along a scan line (an entering crossing counts +1,
// leaving -1, by the side the triangle faces), so touching or overlapping solids count as
// their union, and air enclosed by walls, floor and ceiling stays free (a level set's flood
// fill from outside would call a closed room solid). Scan lines are offset by a tiny,
// irrational-looking fraction of a cell so that they do not run exactly through the edges
// and vertices of meshes built on the grid.
constexpr double kScanOffsetA = 1.234567e-4, kScanOffsetB = 1.734521e-4;

// A scan line's crossing with the surface at index coordinate `at`: +1 entering, -1 leaving.
struct Crossing {
  double at;
  int step;
};

// Calls inside(cell) for every cell index in [first, last] whose centre has a positive
// winding number along the line (crossings sorted in place).
template <class Inside>
void sweepWinding(std::vector<Crossing>& crossings, int first, int last, const Inside& inside) {
  if (crossings.empty()) return;
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& l, const Crossing& r) { return l.at < r.at; });
  int winding = 0;
  std::size_t next = 0;
  for (int cell = first; cell <= last; ++cell) {
    while (next < crossings.size() && crossings[next].at < cell) winding += crossings[next++].step;
    if (winding > 0) inside(cell);
  }
}

// 3D: vertical (j) scan lines through the cell centres of each (i, k) column.
void fillInteriorByWinding(const TriangleMesh& mesh, const std::vector<glm::dvec3>& points,
                           DenseGrid<std::uint8_t>& occupancy) {
  const CellBox box = occupancy.box;
  const glm::ivec3 dims = box.dims();
  std::vector<std::vector<Crossing>> columns(std::size_t(dims.x) * std::size_t(dims.z));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 &a = points[t.x], &b = points[t.y], &c = points[t.z];
    const glm::dvec3 normal = glm::cross(b - a, c - a);
    if (normal.y == 0.0) continue;  // vertical faces do not cross vertical lines
    const int step = normal.y < 0.0 ? 1 : -1;  // facing down: the line enters going up
    const int iLo = std::max(box.min.x, int(std::ceil(std::min({a.x, b.x, c.x}) - kScanOffsetA)));
    const int iHi = std::min(box.max.x, int(std::floor(std::max({a.x, b.x, c.x}) - kScanOffsetA)));
    const int kLo = std::max(box.min.z, int(std::ceil(std::min({a.z, b.z, c.z}) - kScanOffsetB)));
    const int kHi = std::min(box.max.z, int(std::floor(std::max({a.z, b.z, c.z}) - kScanOffsetB)));
    for (int k = kLo; k <= kHi; ++k)
      for (int i = iLo; i <= iHi; ++i) {
        const double x = i + kScanOffsetA, z = k + kScanOffsetB;
        // Barycentric test in the x-z projection.
        const double d = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
        const double u = ((b.x - x) * (c.z - z) - (c.x - x) * (b.z - z)) / d;
        const double v = ((c.x - x) * (a.z - z) - (a.x - x) * (c.z - z)) / d;
        const double w = 1.0 - u - v;
        if (u < 0.0 || v < 0.0 || w < 0.0) continue;
        columns[std::size_t(k - box.min.z) * std::size_t(dims.x) + std::size_t(i - box.min.x)].push_back(
            {u * a.y + v * b.y + w * c.y, step});
      }
  }
  tbb::parallel_for(tbb::blocked_range<int>(box.min.z, box.max.z + 1), [&](const tbb::blocked_range<int>& ks) {
    for (int k = ks.begin(); k != ks.end(); ++k)
      for (int i = box.min.x; i <= box.max.x; ++i)
        sweepWinding(columns[std::size_t(k - box.min.z) * std::size_t(dims.x) + std::size_t(i - box.min.x)], box.min.y,
                     box.max.y, [&](int j) { occupancy.at({i, j, k}) = 1; });
  });
}

// Planar grid: rows (i scan lines) through the cell centres of each j, crossing the plane's
// section. Vertices count as above the plane when w > 0, else below, so that neighbouring
// triangles agree on every crossing (a shared edge gives the same point).
void fillPlanarInteriorByWinding(const TriangleMesh& mesh, const std::vector<glm::dvec3>& points,
                                 DenseGrid<std::uint8_t>& occupancy) {
  const CellBox box = occupancy.box;
  std::vector<std::vector<Crossing>> rows(std::size_t(box.dims().y));
  for (const glm::uvec3& t : mesh.triangles) {
    const std::uint32_t ids[3] = {t.x, t.y, t.z};
    const glm::dvec3 normal = glm::cross(points[t.y] - points[t.x], points[t.z] - points[t.x]);
    if (normal.x == 0.0) continue;  // parallel to the rows
    const int step = normal.x < 0.0 ? 1 : -1;  // facing -u: a row running +u enters here
    glm::dvec2 ends[2];
    int endCount = 0;
    for (int e = 0; e < 3; ++e) {
      std::uint32_t p = ids[e], q = ids[(e + 1) % 3];
      if ((points[p].z > 0.0) == (points[q].z > 0.0)) continue;
      if (p > q) std::swap(p, q);
      const glm::dvec3 &a = points[p], &b = points[q];
      const double s = a.z / (a.z - b.z);
      if (endCount < 2) ends[endCount++] = glm::dvec2(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y));
    }
    if (endCount != 2) continue;
    const glm::dvec2 &a = ends[0], &b = ends[1];
    if (a.y == b.y) continue;
    const double vLo = std::min(a.y, b.y), vHi = std::max(a.y, b.y);
    for (int j = std::max(box.min.y, int(std::ceil(vLo - kScanOffsetA))); j <= box.max.y && j + kScanOffsetA < vHi; ++j) {
      const double y = j + kScanOffsetA;
      if (y < vLo) continue;
      const double s = (y - a.y) / (b.y - a.y);
      rows[std::size_t(j - box.min.y)].push_back({a.x + s * (b.x - a.x), step});
    }
  }
  for (int j = box.min.y; j <= box.max.y; ++j)
    sweepWinding(rows[std::size_t(j - box.min.y)], box.min.x, box.max.x, [&](int i) { occupancy.at({i, j, 0}) = 1; });
}

// The mesh is closed when every edge is used by exactly two triangles: the criterion of
// MeshReport::closed() (geometry/Mesh.h), computed here with a parallel sort because
// analyseMesh's serial pass (duplicates, degeneracy, bounds) costs ~0.3 s per million
// triangles that voxelize() does not need. Triangles with a repeated index have no edges.
bool isClosed(const TriangleMesh& mesh) {
  std::vector<std::uint64_t> edges(3 * mesh.triangles.size(), ~std::uint64_t(0));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangles.size(), 1 << 14),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t n = range.begin(); n != range.end(); ++n) {
                        const glm::uvec3& t = mesh.triangles[n];
                        if (t.x == t.y || t.y == t.z || t.x == t.z) continue;
                        auto key = [](std::uint32_t a, std::uint32_t b) {
                          return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
                        };
                        edges[3 * n] = key(t.x, t.y);
                        edges[3 * n + 1] = key(t.y, t.z);
                        edges[3 * n + 2] = key(t.z, t.x);
                      }
                    });
  tbb::parallel_sort(edges.begin(), edges.end());
  for (std::size_t n = 0; n < edges.size() && edges[n] != ~std::uint64_t(0);) {
    std::size_t run = 1;
    while (n + run < edges.size() && edges[n + run] == edges[n]) ++run;
    if (run != 2) return false;
    n += run;
  }
  return true;
}

// meshToVolume's mesh interface over index-space vertices and (optionally) a subset of
// the triangles.
struct IndexSpaceMesh {
  const std::vector<glm::dvec3>& points;
  const std::vector<glm::uvec3>& triangles;
  const std::vector<std::uint32_t>* subset;  // null: all triangles

  std::size_t polygonCount() const { return subset ? subset->size() : triangles.size(); }
  std::size_t pointCount() const { return points.size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t v, openvdb::Vec3d& position) const {
    const glm::uvec3& t = triangles[subset ? (*subset)[n] : n];
    const glm::dvec3& p = points[t[int(v)]];
    position = openvdb::Vec3d(p.x, p.y, p.z);
  }
};

openvdb::FloatGrid::Ptr computeSdf(const TriangleMesh& mesh, const std::vector<glm::dvec3>& points,
                                   const VoxelizeOptions& options, bool closed) {
  const float band = float(std::max(1.0, options.sdfBandVoxels));
  const auto transform = transformOf(options.frame);
  std::vector<std::uint32_t> nearTriangles;
  if (options.planar) {
    // Only what reaches the plane's band matters for the layer k = 0.
    const double reach = band + 1.0;
    for (std::size_t n = 0; n < mesh.triangles.size(); ++n) {
      const glm::uvec3& t = mesh.triangles[n];
      const double w0 = std::min({points[t.x].z, points[t.y].z, points[t.z].z});
      const double w1 = std::max({points[t.x].z, points[t.y].z, points[t.z].z});
      if (nearPlane(w0, w1, reach)) nearTriangles.push_back(std::uint32_t(n));
    }
  }
  const IndexSpaceMesh adapter{points, mesh.triangles, options.planar ? &nearTriangles : nullptr};
  openvdb::FloatGrid::Ptr grid;
  if (adapter.polygonCount() == 0) {
    grid = openvdb::FloatGrid::create(float(band * options.frame.voxelSize));
    grid->setTransform(transform);
  } else {
    // Same conversion as tools::meshToLevelSet / meshToUnsignedDistanceField, without
    // their copy of the vertices into world space and back.
    const int flags = closed ? 0 : openvdb::tools::UNSIGNED_DISTANCE_FIELD;
    grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *transform, band, band, flags);
  }
  grid->setName("sdf");
  grid->setGridClass(openvdb::GRID_LEVEL_SET);  // also for unsigned fields (CONTRACT)
  return grid;
}

}  // namespace

std::size_t estimateVoxelizeBytes(const TriangleMesh& mesh, const VoxelizeOptions& options) {
  checkVoxelSize(options.frame.voxelSize);
  const GridPlan plan = planGrid(mesh, toIndexSpace(mesh, options.frame), options);
  const double bytes = estimateBytes(plan);
  return bytes >= double(std::numeric_limits<std::size_t>::max()) ? std::numeric_limits<std::size_t>::max()
                                                                  : std::size_t(bytes);
}

VoxelField voxelize(const TriangleMesh& mesh, const VoxelizeOptions& options) {
  const Clock::time_point start = Clock::now();
  checkVoxelSize(options.frame.voxelSize);
  const std::vector<glm::dvec3> points = toIndexSpace(mesh, options.frame);
  const GridPlan plan = planGrid(mesh, points, options);
  checkMemory(plan, options);
  initializeOpenVdb();

  VoxelField field;
  field.frame = options.frame;
  field.planar = options.planar;
  field.signedDistance = isClosed(mesh);

  if (options.withSdf) {
    const Clock::time_point sdfStart = Clock::now();
    auto sdf = std::make_shared<SdfVolume>();
    sdf->grid = computeSdf(mesh, points, options, field.signedDistance);
    field.sdf = sdf;
    field.sdfSeconds = secondsSince(sdfStart);
  }

  const Clock::time_point occupancyStart = Clock::now();
  field.occupancy = DenseGrid<std::uint8_t>(plan.box, 0);
  markSurfaceCells(mesh, points, options.planar, field.occupancy);
  if (field.signedDistance) {
    if (options.planar)
      fillPlanarInteriorByWinding(mesh, points, field.occupancy);
    else
      fillInteriorByWinding(mesh, points, field.occupancy);
  }
  field.occupancySeconds = secondsSince(occupancyStart);
  field.buildSeconds = secondsSince(start);
  return field;
}

}  // namespace clamber
