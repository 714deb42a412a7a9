// Planar sections through CGAL's Polygon_mesh_slicer (the only CGAL user in clamber: the
// slicer costs 13-17 s of compile time, so it stays in this one translation unit).
//
// Pipeline: weld coincident vertices and drop degenerate or duplicate triangles (the
// slicer needs connectivity and may assert on degenerate faces), turn the triangle soup
// into a valid Surface_mesh (directly when it is an oriented manifold, else through
// orient_polygon_soup, which flips faces and splits non-manifold vertices), slice, convert to plane coordinates, then re-join open pieces whose
// ends coincide (cuts through a non-manifold or duplicated vertex come out in pieces).
#include "geometry/Slice.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <list>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>
#include <utility>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Surface_mesh.h>
#include <glm/geometric.hpp>

#include "geometry/Error.h"

namespace clamber {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using CgalPolyline = std::vector<Point3>;

bool isFinite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A triangle soup ready for orient_polygon_soup: welded points, no degenerate faces.
struct CleanSoup {
  std::vector<Point3> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  double extent = 0.0;  // bounding-box diagonal, metres (sets the coincidence tolerance)
};

CleanSoup cleanSoup(const TriangleMesh& mesh) {
  CleanSoup soup;
  // Weld by exact coordinates: files that store each face with its own vertices (STL,
  // some OBJ exporters) otherwise look like loose triangles and slice into loose segments.
  struct KeyHash {
    std::size_t operator()(const std::array<std::uint32_t, 3>& k) const {
      return (std::size_t(k[0]) * 73856093u) ^ (std::size_t(k[1]) * 19349663u) ^
             (std::size_t(k[2]) * 83492791u);
    }
  };
  std::unordered_map<std::array<std::uint32_t, 3>, std::size_t, KeyHash> pointOf;
  std::vector<std::size_t> weldedIndex(mesh.vertices.size());
  glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    glm::vec3 p = mesh.vertices[i];
    if (p.x == 0.0f) p.x = 0.0f;  // -0 and +0 are the same point
    if (p.y == 0.0f) p.y = 0.0f;
    if (p.z == 0.0f) p.z = 0.0f;
    std::array<std::uint32_t, 3> key;
    std::memcpy(key.data(), &p.x, sizeof(float));
    std::memcpy(key.data() + 1, &p.y, sizeof(float));
    std::memcpy(key.data() + 2, &p.z, sizeof(float));
    auto [it, inserted] = pointOf.emplace(key, soup.points.size());
    if (inserted) soup.points.emplace_back(p.x, p.y, p.z);
    weldedIndex[i] = it->second;
  }

  std::set<std::array<std::size_t, 3>> seen;  // sorted vertex triples already kept
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (tri[k] >= mesh.vertices.size())
        throw InputError("mesh: triangle " + std::to_string(t) + " uses vertex " +
                         std::to_string(tri[k]) + " of " + std::to_string(mesh.vertices.size()));
    std::array<glm::dvec3, 3> corner;
    for (int k = 0; k < 3; ++k) {
      corner[k] = glm::dvec3(mesh.vertices[tri[k]]);
      if (!isFinite(corner[k]))
        throw InputError("mesh: vertex " + std::to_string(tri[k]) + " has non-finite coordinates");
    }
    const std::array<std::size_t, 3> welded = {weldedIndex[tri[0]], weldedIndex[tri[1]],
                                               weldedIndex[tri[2]]};
    if (welded[0] == welded[1] || welded[1] == welded[2] || welded[0] == welded[2]) continue;
    // Zero area (collinear corners): no plane crossing to contribute, and the slicer's
    // predicates are not meant for such faces.
    const glm::dvec3 areaVector = glm::cross(corner[1] - corner[0], corner[2] - corner[0]);
    if (glm::dot(areaVector, areaVector) == 0.0) continue;
    std::array<std::size_t, 3> sorted = welded;
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) continue;  // the same face twice would count twice
    soup.triangles.push_back(welded);
    for (const glm::dvec3& c : corner) {
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
    }
  }
  if (!soup.triangles.empty()) soup.extent = glm::length(hi - lo);
  return soup;
}

// A valid halfedge mesh for the slicer. Fast path: add the faces as they are, which
// works for any consistently oriented manifold mesh. Otherwise orient_polygon_soup
// (several times slower) flips faces and splits non-manifold vertices until it is one.
SurfaceMesh toSurfaceMesh(CleanSoup& soup) {
  SurfaceMesh surface;
  surface.reserve(soup.points.size(), 3 * soup.triangles.size() / 2, soup.triangles.size());
  for (const Point3& p : soup.points) surface.add_vertex(p);
  bool valid = true;
  for (const std::array<std::size_t, 3>& t : soup.triangles) {
    using Vertex = SurfaceMesh::Vertex_index;
    const SurfaceMesh::Face_index face = surface.add_face(
        Vertex(static_cast<SurfaceMesh::size_type>(t[0])), Vertex(static_cast<SurfaceMesh::size_type>(t[1])),
        Vertex(static_cast<SurfaceMesh::size_type>(t[2])));
    if (face == SurfaceMesh::null_face()) {
      valid = false;
      break;
    }
  }
  if (valid) return surface;

  namespace PMP = CGAL::Polygon_mesh_processing;
  PMP::orient_polygon_soup(soup.points, soup.triangles);
  SurfaceMesh oriented;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.triangles, oriented);
  return oriented;
}

// Points closer than this are the same point: far above the rounding noise of
// intersections computed in double from float vertices, far below any real feature.
double coincidenceTolerance(double extent) { return 1e-9 * std::max(extent, 1.0); }

double distance2(const glm::dvec2& a, const glm::dvec2& b) {
  const glm::dvec2 d = a - b;
  return glm::dot(d, d);
}

// Plane coordinates without repeated consecutive points; a polyline whose ends coincide
// becomes closed (end point dropped) when at least three distinct points remain.
Polyline2 toPlanePolyline(const CgalPolyline& cgal, const PlaneFrame& plane, double tolerance) {
  Polyline2 out;
  const double tolerance2 = tolerance * tolerance;
  for (const Point3& p : cgal) {
    const glm::dvec2 q = plane.toPlane(glm::dvec3(p.x(), p.y(), p.z()));
    if (out.points.empty() || distance2(out.points.back(), q) > tolerance2) out.points.push_back(q);
  }
  if (out.points.size() >= 2 && distance2(out.points.front(), out.points.back()) <= tolerance2) {
    out.points.pop_back();
    out.closed = out.points.size() >= 3;  // a there-and-back pair is just a segment
  }
  return out;
}

// Re-joins open polylines that meet end to end. Ends are clustered within `tolerance`;
// a cluster with exactly two ends is a join, any other count is a real end or a branch.
std::vector<Polyline2> stitchOpen(std::vector<Polyline2> open, double tolerance) {
  const std::size_t endCount = 2 * open.size();
  auto endPoint = [&](std::size_t end) -> const glm::dvec2& {
    const Polyline2& line = open[end / 2];
    return end % 2 == 0 ? line.points.front() : line.points.back();
  };

  // Cluster the ends with a hash grid of cells larger than the tolerance.
  const double cell = 4.0 * tolerance;
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>> endsInCell;
  std::vector<std::size_t> clusterOf(endCount);
  std::vector<std::vector<std::size_t>> clusterEnds;
  for (std::size_t end = 0; end < endCount; ++end) {
    const glm::dvec2& p = endPoint(end);
    const std::int64_t cx = static_cast<std::int64_t>(std::floor(p.x / cell));
    const std::int64_t cy = static_cast<std::int64_t>(std::floor(p.y / cell));
    std::size_t cluster = clusterEnds.size();
    for (std::int64_t dx = -1; dx <= 1 && cluster == clusterEnds.size(); ++dx)
      for (std::int64_t dy = -1; dy <= 1 && cluster == clusterEnds.size(); ++dy) {
        auto it = endsInCell.find({cx + dx, cy + dy});
        if (it == endsInCell.end()) continue;
        for (std::size_t other : it->second)
          if (distance2(endPoint(other), p) <= tolerance * tolerance) {
            cluster = clusterOf[other];
            break;
          }
      }
    if (cluster == clusterEnds.size()) clusterEnds.emplace_back();
    clusterOf[end] = cluster;
    clusterEnds[cluster].push_back(end);
    endsInCell[{cx, cy}].push_back(end);
  }
  auto partner = [&](std::size_t end) -> std::ptrdiff_t {
    const std::vector<std::size_t>& ends = clusterEnds[clusterOf[end]];
    if (ends.size() != 2) return -1;
    return static_cast<std::ptrdiff_t>(ends[0] == end ? ends[1] : ends[0]);
  };

  std::vector<bool> used(open.size(), false);
  std::vector<Polyline2> result;
  // Walks from `entry` (an end of an unused polyline) through joins until a real end,
  // a branch, or a polyline already taken (which closes a loop).
  auto walk = [&](std::size_t entry) {
    Polyline2 chain;
    std::size_t end = entry;
    for (;;) {
      const std::size_t index = end / 2;
      used[index] = true;
      const std::vector<glm::dvec2>& pts = open[index].points;
      const bool forward = end % 2 == 0;
      const std::size_t skip = chain.points.empty() ? 0 : 1;  // shared with the previous piece
      for (std::size_t k = skip; k < pts.size(); ++k)
        chain.points.push_back(forward ? pts[k] : pts[pts.size() - 1 - k]);
      const std::size_t exitEnd = forward ? end + 1 : end - 1;
      const std::ptrdiff_t next = partner(exitEnd);
      if (next < 0) break;
      if (used[static_cast<std::size_t>(next) / 2]) {
        chain.closed = static_cast<std::size_t>(next) == entry;
        break;
      }
      end = static_cast<std::size_t>(next);
    }
    if (chain.closed) {
      chain.points.pop_back();  // the loop's end is its start
      if (chain.points.size() < 3) chain.closed = false;
    }
    result.push_back(std::move(chain));
  };
  for (std::size_t end = 0; end < endCount; ++end)
    if (!used[end / 2] && partner(end) < 0) walk(end);
  for (std::size_t index = 0; index < open.size(); ++index)
    if (!used[index]) walk(2 * index);  // what is left lies on loops
  return result;
}

}  // namespace

// --- Section -----------------------------------------------------------------------------

double Section::totalLength() const {
  double total = 0.0;
  for (const Polyline2& line : polylines) {
    const std::size_t n = line.points.size();
    for (std::size_t i = 1; i < n; ++i) total += glm::length(line.points[i] - line.points[i - 1]);
    if (line.closed && n >= 2) total += glm::length(line.points.front() - line.points.back());
  }
  return total;
}

Section sliceMesh(const TriangleMesh& mesh, const PlaneFrame& plane) {
  Section section;
  section.plane = plane;
  CleanSoup soup = cleanSoup(mesh);
  if (soup.triangles.empty()) return section;

  std::list<CgalPolyline> cgalPolylines;
  try {
    SurfaceMesh surface = toSurfaceMesh(soup);
    // A named object: "Polygon_mesh_slicer<...>(surface)(...)" parses as a declaration.
    CGAL::Polygon_mesh_slicer<SurfaceMesh, Kernel> slicer(surface);
    const Kernel::Plane_3 cgalPlane(Point3(plane.origin.x, plane.origin.y, plane.origin.z),
                                    Kernel::Vector_3(plane.normal.x, plane.normal.y, plane.normal.z));
    slicer(cgalPlane, std::back_inserter(cgalPolylines));
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // CGAL reports broken preconditions as CGAL::Failure_exception (a std::logic_error).
    throw InputError(std::string("mesh: cannot slice: ") + e.what());
  }

  const double tolerance = coincidenceTolerance(soup.extent);
  std::vector<Polyline2> open;
  for (const CgalPolyline& cgal : cgalPolylines) {
    Polyline2 line = toPlanePolyline(cgal, plane, tolerance);
    if (line.closed)
      section.polylines.push_back(std::move(line));
    else if (line.points.size() >= 2)
      open.push_back(std::move(line));
  }
  for (Polyline2& line : stitchOpen(std::move(open), tolerance))
    section.polylines.push_back(std::move(line));
  return section;
}

TriangleMesh extrudeSection(const Section& section, double halfThickness) {
  if (!(halfThickness > 0.0) || !std::isfinite(halfThickness))
    throw InputError("section half thickness must be a positive number of metres");
  TriangleMesh wall;
  const glm::dvec3 offset = halfThickness * section.plane.normal;
  for (const Polyline2& line : section.polylines) {
    const std::size_t n = line.points.size();
    if (n < 2) continue;
    // Two vertices per point (behind and in front of the plane), shared by its segments.
    const auto first = static_cast<unsigned>(wall.vertices.size());
    for (const glm::dvec2& p : line.points) {
      const glm::dvec3 world = section.plane.toWorld(p);
      wall.vertices.emplace_back(world - offset);
      wall.vertices.emplace_back(world + offset);
    }
    const std::size_t segments = line.closed ? n : n - 1;
    for (std::size_t s = 0; s < segments; ++s) {
      const unsigned a = first + 2 * static_cast<unsigned>(s);
      const unsigned b = first + 2 * static_cast<unsigned>((s + 1) % n);
      wall.triangles.emplace_back(a, b, b + 1);
      wall.triangles.emplace_back(a, b + 1, a + 1);
    }
  }
  return wall;
}

}  // namespace clamber
