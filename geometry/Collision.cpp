// CollisionWorld on Embree 3: one device, one scene, one triangle geometry.
//
// Rays (segmentHits, insideClosed) use Embree's ray kernels directly. Distance queries
// (pointDistance, capsule*) use rtcPointQuery only as a BVH traversal that hands us
// candidate primitive ids; the exact distances are computed here from a flat array of
// precomputed triangle records, so the callbacks never touch Embree's buffers.
//
// Capsule queries (the planner's hot path): rtcPointQuery around the axis midpoint with
// radius halfLength + reach hands over candidates; each is culled three ways before the
// exact segment-triangle distance: triangle AABB against the axis box grown by reach,
// the triangle's bounding sphere against the axis, then the triangle's plane against
// both axis endpoints. The exact test stops at the first feature that is close enough
// (capsuleIntersects); clearance queries shrink reach and the query sphere as they go.
// Measured (callgrind, 193k-triangle room, capsules near the floor): Embree's traversal
// is about 60% of a yes/no query and the callbacks 40%; the sphere cull cut 18-28% of
// instructions; an occluded-ray prefilter along the axis and a two-stage (thin shell
// first) clearance search both cost more than they saved, and Morton-ordering the triangle
// records left simulated cache misses unchanged, so none of the three is used.
//
// Conventions the header leaves open:
// - An empty mesh is a valid world that nothing hits (distances report their maximum,
//   insideClosed is false). Out-of-range indices or non-finite vertices throw InputError.
// - capsuleIntersects means axis distance < radius - tolerance (clearance < -tolerance),
//   so a capsule with radius <= tolerance never intersects; use segmentHits for the axis.
// - A zero-length segment in segmentHits is a point: it hits within 1e-6 m of the surface.
// - Degenerate (zero-area) triangles are kept and measured as their edges; rays ignore them.
//
// Threads: every query keeps its state on the stack; the world is immutable after
// construction. Embree wants flush-to-zero / denormals-are-zero in every thread that
// traverses; each query sets those MXCSR bits if the calling thread has not, and
// restores the caller's mode on return (one stmxcsr when the bits are already set).
#include "geometry/Collision.h"

#include <embree3/rtcore.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/Error.h"

namespace clamber {
namespace {

constexpr unsigned kFlushAndDenormalsZero = 0x8040;  // MXCSR FTZ (bit 15) | DAZ (bit 6)

// Sets FTZ/DAZ for the duration of one query when the calling thread has not.
class DenormalGuard {
 public:
  DenormalGuard() : saved_(_mm_getcsr()) {
    if ((saved_ & kFlushAndDenormalsZero) != kFlushAndDenormalsZero)
      _mm_setcsr(saved_ | kFlushAndDenormalsZero);
  }
  ~DenormalGuard() {
    if ((saved_ & kFlushAndDenormalsZero) != kFlushAndDenormalsZero) _mm_setcsr(saved_);
  }
  DenormalGuard(const DenormalGuard&) = delete;
  DenormalGuard& operator=(const DenormalGuard&) = delete;

 private:
  unsigned saved_;
};

// Everything the distance tests need about one triangle, computed once.
struct TriangleRecord {
  glm::vec3 v0, v1, v2;
  glm::vec3 edge01, edge12, edge20;  // v1-v0, v2-v1, v0-v2
  float edge01Sq, edge12Sq, edge20Sq;
  glm::vec3 normal;                  // unit; zero for a degenerate triangle
  // Barycentric projection onto the plane: inside test for a point in the plane.
  float dot00, dot01, dot11, inverseDenominator;
  bool degenerate;
};

// The hot per-triangle data the culls read, apart from the exact-test record.
struct alignas(16) Bounds {
  __m128 lower, upper;     // axis-aligned box as (x, y, z, 0): one SSE compare per side
  glm::vec3 centre;        // centroid
  float radius;            // bounding sphere about the centroid
};

inline float clamp01(float x) { return std::min(1.0f, std::max(0.0f, x)); }

// Squared distance between segments p1+s*d1 and p2+t*d2, s,t in [0,1]
// (Ericson, Real-Time Collision Detection, 5.1.9). d1Sq = |d1|^2, d2Sq = |d2|^2.
inline float segmentSegmentDistanceSq(const glm::vec3& p1, const glm::vec3& d1, float d1Sq,
                                       const glm::vec3& p2, const glm::vec3& d2, float d2Sq) {
  constexpr float kTiny = 1e-12f;
  const glm::vec3 r = p1 - p2;
  const float f = glm::dot(d2, r);
  float s, t;
  if (d1Sq <= kTiny && d2Sq <= kTiny) {
    return glm::dot(r, r);
  }
  if (d1Sq <= kTiny) {
    s = 0.0f;
    t = clamp01(f / d2Sq);
  } else {
    const float c = glm::dot(d1, r);
    if (d2Sq <= kTiny) {
      t = 0.0f;
      s = clamp01(-c / d1Sq);
    } else {
      const float b = glm::dot(d1, d2);
      const float denominator = d1Sq * d2Sq - b * b;
      s = denominator > 0.0f ? clamp01((b * f - c * d2Sq) / denominator) : 0.0f;
      t = (b * s + f) / d2Sq;
      if (t < 0.0f) {
        t = 0.0f;
        s = clamp01(-c / d1Sq);
      } else if (t > 1.0f) {
        t = 1.0f;
        s = clamp01((b - c) / d1Sq);
      }
    }
  }
  const glm::vec3 between = r + d1 * s - d2 * t;
  return glm::dot(between, between);
}

// True when point q (assumed in or near the triangle's plane) projects inside it.
inline bool projectsInside(const TriangleRecord& tri, const glm::vec3& q) {
  const glm::vec3 w = q - tri.v0;
  const float dot20 = glm::dot(w, tri.edge01);
  const float dot21 = -glm::dot(w, tri.edge20);  // edge v2-v0 = -edge20
  const float u = (tri.dot11 * dot20 - tri.dot01 * dot21) * tri.inverseDenominator;
  const float v = (tri.dot00 * dot21 - tri.dot01 * dot20) * tri.inverseDenominator;
  return u >= 0.0f && v >= 0.0f && u + v <= 1.0f;
}

// Squared distance from the segment a + s*axis (s in [0,1]) to the triangle, or a value
// known to be below `stopBelowSq` as soon as one is found (pass 0 for the exact minimum).
// The minimum is 0 when the segment crosses the triangle; otherwise it is attained at an
// axis endpoint projecting inside the triangle, or between the segment and an edge.
inline float segmentTriangleDistanceSq(const TriangleRecord& tri, const glm::vec3& a,
                                       const glm::vec3& axis, float axisSq,
                                       float distanceA, float distanceB, float stopBelowSq) {
  float best = std::numeric_limits<float>::infinity();
  if (!tri.degenerate) {
    if ((distanceA <= 0.0f && distanceB >= 0.0f) || (distanceA >= 0.0f && distanceB <= 0.0f)) {
      const float denominator = distanceA - distanceB;
      const float s = denominator != 0.0f ? distanceA / denominator : 0.0f;
      if (projectsInside(tri, a + axis * s)) return 0.0f;
    }
    if (projectsInside(tri, a)) best = std::min(best, distanceA * distanceA);
    if (projectsInside(tri, a + axis)) best = std::min(best, distanceB * distanceB);
    if (best < stopBelowSq) return best;
  }
  best = std::min(best, segmentSegmentDistanceSq(a, axis, axisSq, tri.v0, tri.edge01, tri.edge01Sq));
  if (best < stopBelowSq) return best;
  best = std::min(best, segmentSegmentDistanceSq(a, axis, axisSq, tri.v1, tri.edge12, tri.edge12Sq));
  if (best < stopBelowSq) return best;
  best = std::min(best, segmentSegmentDistanceSq(a, axis, axisSq, tri.v2, tri.edge20, tri.edge20Sq));
  return best;
}

inline float pointTriangleDistanceSq(const TriangleRecord& tri, const glm::vec3& p) {
  return segmentTriangleDistanceSq(tri, p, glm::vec3(0.0f), 0.0f,
                                   glm::dot(tri.normal, p - tri.v0),
                                   glm::dot(tri.normal, p - tri.v0), 0.0f);
}

inline __m128 toSse(const glm::vec3& v) { return _mm_setr_ps(v.x, v.y, v.z, 0.0f); }

inline bool boundsOverlap(const Bounds& box, __m128 lower, __m128 upper) {
  const __m128 overlap = _mm_and_ps(_mm_cmple_ps(box.lower, upper), _mm_cmpge_ps(box.upper, lower));
  return (_mm_movemask_ps(overlap) & 7) == 7;
}

// Per-query state of a capsule search (lives on the caller's stack).
struct CapsuleSearch {
  const TriangleRecord* triangles;
  const Bounds* bounds;
  glm::vec3 a, axis;
  float axisSq, inverseAxisSq;  // inverseAxisSq = 0 for a zero-length axis
  float halfLength;
  float reach;           // current cull distance from the axis (shrinks in clearance queries)
  __m128 lower, upper;     // the axis's box grown by reach
  float stopBelowSq;     // intersects: stop at the first triangle closer than this (squared)
  bool stopAtFirst;
  bool found = false;

  void setReach(float newReach) {
    reach = newReach;
    const glm::vec3 b = a + axis;
    lower = toSse(glm::min(a, b) - glm::vec3(reach));
    upper = toSse(glm::max(a, b) + glm::vec3(reach));
  }
};

// Squared distance from point p to the segment a + s*axis, s in [0,1].
inline float pointSegmentDistanceSq(const glm::vec3& p, const glm::vec3& a, const glm::vec3& axis,
                                    float inverseAxisSq) {
  const glm::vec3 w = p - a;
  const float s = clamp01(glm::dot(w, axis) * inverseAxisSq);
  const glm::vec3 between = w - axis * s;
  return glm::dot(between, between);
}

bool capsuleCallback(RTCPointQueryFunctionArguments* args) {
  CapsuleSearch& search = *static_cast<CapsuleSearch*>(args->userPtr);
  if (search.found && search.stopAtFirst) return false;
  const unsigned id = args->primID;
  const float reach = search.reach;
  const Bounds& box = search.bounds[id];
  if (!boundsOverlap(box, search.lower, search.upper)) return false;
  // The triangle lies in its bounding sphere: axis-to-centre distance minus the sphere
  // radius bounds the distance from below (tight for the small triangles of fine meshes).
  const float sphereReach = reach + box.radius;
  if (pointSegmentDistanceSq(box.centre, search.a, search.axis, search.inverseAxisSq) >=
      sphereReach * sphereReach)
    return false;
  const TriangleRecord& tri = search.triangles[id];
  const float distanceA = glm::dot(tri.normal, search.a - tri.v0);
  const float distanceB = distanceA + glm::dot(tri.normal, search.axis);
  // Both ends on one side of the plane and farther than reach: the whole axis is.
  if (!tri.degenerate && ((distanceA >= reach && distanceB >= reach) ||
                          (distanceA <= -reach && distanceB <= -reach)))
    return false;
  const float reachSq = reach * reach;
  const float distanceSq =
      segmentTriangleDistanceSq(tri, search.a, search.axis, search.axisSq, distanceA, distanceB,
                                search.stopAtFirst ? search.stopBelowSq : 0.0f);
  if (search.stopAtFirst) {
    if (distanceSq >= search.stopBelowSq) return false;
    search.found = true;
    args->query->radius = 0.0f;  // nothing more to learn: shrink the traversal to a point
    return true;
  }
  if (distanceSq >= reachSq) return false;
  search.found = true;
  search.setReach(std::sqrt(distanceSq));
  args->query->radius = search.halfLength + search.reach;
  return true;
}

struct PointSearch {
  const TriangleRecord* triangles;
  const Bounds* bounds;
  glm::vec3 p;
  float best, bestSq;
};

bool pointCallback(RTCPointQueryFunctionArguments* args) {
  PointSearch& search = *static_cast<PointSearch*>(args->userPtr);
  const Bounds& box = search.bounds[args->primID];
  const glm::vec3 toCentre = box.centre - search.p;
  const float sphereReach = search.best + box.radius;
  if (glm::dot(toCentre, toCentre) >= sphereReach * sphereReach) return false;
  const float distanceSq = pointTriangleDistanceSq(search.triangles[args->primID], search.p);
  if (distanceSq >= search.bestSq) return false;
  search.bestSq = distanceSq;
  search.best = std::sqrt(distanceSq);
  args->query->radius = search.best;
  return true;
}

void throwOnEmbreeError(RTCDevice device, const char* what) {
  const RTCError code = rtcGetDeviceError(device);
  if (code != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("collision: Embree error ") + std::to_string(code) +
                             " in " + what);
}

}  // namespace

struct CollisionWorld::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<TriangleRecord> triangles;
  std::vector<Bounds> bounds;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  // Runs the capsule search from search.reach; leaves the result in search.found/reach.
  void searchCapsule(CapsuleSearch& search, const Capsule& capsule) const {
    search.triangles = triangles.data();
    search.bounds = bounds.data();
    search.a = capsule.a;
    search.axis = capsule.b - capsule.a;
    search.axisSq = glm::dot(search.axis, search.axis);
    search.inverseAxisSq = search.axisSq > 0.0f ? 1.0f / search.axisSq : 0.0f;
    search.halfLength = 0.5f * std::sqrt(search.axisSq);
    search.setReach(search.reach);
    const glm::vec3 middle = 0.5f * (capsule.a + capsule.b);
    RTCPointQuery query;
    query.x = middle.x;
    query.y = middle.y;
    query.z = middle.z;
    query.time = 0.0f;
    query.radius = search.halfLength + search.reach;
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(scene, &query, &context, capsuleCallback, &search);
  }
};

CollisionWorld::CollisionWorld(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  const std::size_t vertexCount = mesh.vertices.size();
  for (std::size_t v = 0; v < vertexCount; ++v) {
    const glm::vec3& p = mesh.vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError("collision: vertex " + std::to_string(v) + " is not finite");
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3& tri = mesh.triangles[t];
    if (tri.x >= vertexCount || tri.y >= vertexCount || tri.z >= vertexCount)
      throw InputError("collision: triangle " + std::to_string(t) +
                       " has a vertex index out of range (" + std::to_string(vertexCount) +
                       " vertices)");
  }

  DenormalGuard denormals;
  Impl& impl = *impl_;
  impl.device = rtcNewDevice(nullptr);
  if (!impl.device)
    throw std::runtime_error("collision: cannot create an Embree device (error " +
                             std::to_string(rtcGetDeviceError(nullptr)) + ")");
  impl.scene = rtcNewScene(impl.device);
  rtcSetSceneBuildQuality(impl.scene, RTC_BUILD_QUALITY_HIGH);
  // Robust traversal: rays along box faces and edges (insideClosed) must not slip through.
  rtcSetSceneFlags(impl.scene, RTC_SCENE_FLAG_ROBUST);

  impl.triangles.reserve(mesh.triangles.size());
  impl.bounds.reserve(mesh.triangles.size());
  for (const glm::uvec3& index : mesh.triangles) {
    TriangleRecord tri;
    tri.v0 = mesh.vertices[index.x];
    tri.v1 = mesh.vertices[index.y];
    tri.v2 = mesh.vertices[index.z];
    tri.edge01 = tri.v1 - tri.v0;
    tri.edge12 = tri.v2 - tri.v1;
    tri.edge20 = tri.v0 - tri.v2;
    tri.edge01Sq = glm::dot(tri.edge01, tri.edge01);
    tri.edge12Sq = glm::dot(tri.edge12, tri.edge12);
    tri.edge20Sq = glm::dot(tri.edge20, tri.edge20);
    const glm::vec3 edge02 = -tri.edge20;
    const glm::vec3 cross = glm::cross(tri.edge01, edge02);
    const float crossLength = glm::length(cross);
    tri.dot00 = tri.edge01Sq;
    tri.dot01 = glm::dot(tri.edge01, edge02);
    tri.dot11 = tri.edge20Sq;
    const float denominator = tri.dot00 * tri.dot11 - tri.dot01 * tri.dot01;
    // Degenerate (zero-area) triangles are just their edges: the edge tests cover them.
    const float longestSq = std::max({tri.edge01Sq, tri.edge12Sq, tri.edge20Sq});
    tri.degenerate = !(crossLength > 1e-7f * longestSq) || !(denominator > 0.0f);
    tri.normal = tri.degenerate ? glm::vec3(0.0f) : cross / crossLength;
    tri.inverseDenominator = tri.degenerate ? 0.0f : 1.0f / denominator;
    impl.triangles.push_back(tri);
    Bounds box;
    box.lower = toSse(glm::min(glm::min(tri.v0, tri.v1), tri.v2));
    box.upper = toSse(glm::max(glm::max(tri.v0, tri.v1), tri.v2));
    box.centre = (tri.v0 + tri.v1 + tri.v2) / 3.0f;
    box.radius = std::sqrt(std::max({glm::dot(tri.v0 - box.centre, tri.v0 - box.centre),
                                     glm::dot(tri.v1 - box.centre, tri.v1 - box.centre),
                                     glm::dot(tri.v2 - box.centre, tri.v2 - box.centre)})) *
                     (1.0f + 1e-6f) + 1e-7f;  // rounding margin: the sphere must contain the triangle
    impl.bounds.push_back(box);
  }

  // An empty mesh is a valid, empty world: nothing is ever hit (no geometry attached).
  if (!mesh.triangles.empty()) {
    RTCGeometry geometry = rtcNewGeometry(impl.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertexCount));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    if (!vertices || !indices) {
      rtcReleaseGeometry(geometry);
      throwOnEmbreeError(impl.device, "buffer allocation");
      throw std::bad_alloc();
    }
    for (std::size_t v = 0; v < vertexCount; ++v) {
      vertices[3 * v + 0] = mesh.vertices[v].x;
      vertices[3 * v + 1] = mesh.vertices[v].y;
      vertices[3 * v + 2] = mesh.vertices[v].z;
    }
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      indices[3 * t + 0] = mesh.triangles[t].x;
      indices[3 * t + 1] = mesh.triangles[t].y;
      indices[3 * t + 2] = mesh.triangles[t].z;
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(impl.scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(impl.scene);
  throwOnEmbreeError(impl.device, "scene build");
}

CollisionWorld::~CollisionWorld() = default;

std::size_t CollisionWorld::triangleCount() const { return impl_->triangles.size(); }

bool CollisionWorld::segmentHits(const glm::vec3& a, const glm::vec3& b) const {
  const glm::vec3 direction = b - a;
  // A zero-length segment (under 1e-7 m) is the point a: it "hits" when a lies within
  // 1e-6 m of the surface, the same answer a tiny segment through that point would give.
  if (glm::dot(direction, direction) < 1e-14f) return pointDistance(a, 1e-6f) < 1e-6f;
  DenormalGuard denormals;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = a.x;
  ray.org_y = a.y;
  ray.org_z = a.z;
  ray.tnear = 0.0f;
  ray.dir_x = direction.x;
  ray.dir_y = direction.y;
  ray.dir_z = direction.z;
  ray.time = 0.0f;
  ray.tfar = 1.0f;  // direction is b-a, so t in [0,1] is the closed segment
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(impl_->scene, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

float CollisionWorld::pointDistance(const glm::vec3& p, float maxDistance) const {
  if (!(maxDistance > 0.0f)) return maxDistance;
  DenormalGuard denormals;
  PointSearch search{impl_->triangles.data(), impl_->bounds.data(), p, maxDistance,
                     maxDistance * maxDistance};
  RTCPointQuery query;
  query.x = p.x;
  query.y = p.y;
  query.z = p.z;
  query.time = 0.0f;
  query.radius = maxDistance;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, pointCallback, &search);
  return std::min(maxDistance, std::sqrt(search.bestSq));
}

float CollisionWorld::capsuleClearance(const Capsule& capsule, float maxClearance) const {
  const float reach = capsule.radius + maxClearance;
  if (!(reach > 0.0f)) return maxClearance;  // nothing can be closer than a negative distance
  DenormalGuard denormals;
  CapsuleSearch search;
  search.reach = reach;
  search.stopBelowSq = 0.0f;
  search.stopAtFirst = false;
  impl_->searchCapsule(search, capsule);
  return search.found ? search.reach - capsule.radius : maxClearance;
}

bool CollisionWorld::capsuleIntersects(const Capsule& capsule, float tolerance) const {
  // Intersecting means: axis distance < radius - tolerance (clearance < -tolerance).
  const float threshold = capsule.radius - tolerance;
  if (!(threshold > 0.0f)) return false;
  DenormalGuard denormals;
  CapsuleSearch search;
  search.reach = threshold;
  search.stopBelowSq = threshold * threshold;
  search.stopAtFirst = true;
  impl_->searchCapsule(search, capsule);
  return search.found;
}

bool CollisionWorld::anyCapsuleIntersects(const Capsule* capsules, std::size_t count,
                                          float tolerance) const {
  for (std::size_t i = 0; i < count; ++i)
    if (capsuleIntersects(capsules[i], tolerance)) return true;
  return false;
}

namespace {

// Surface crossings of the ray from p along `direction`, each counted once.
int rayCrossings(RTCScene scene, const glm::vec3& p, const glm::vec3& direction) {
  constexpr float kStep = 1e-5f;  // metres past each hit, so one crossing counts once
  constexpr int kMaxCrossings = 1 << 20;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  float tnear = 0.0f;
  int crossings = 0;
  while (crossings < kMaxCrossings) {
    RTCRayHit hit;
    hit.ray.org_x = p.x;
    hit.ray.org_y = p.y;
    hit.ray.org_z = p.z;
    hit.ray.tnear = tnear;
    hit.ray.dir_x = direction.x;
    hit.ray.dir_y = direction.y;
    hit.ray.dir_z = direction.z;
    hit.ray.time = 0.0f;
    hit.ray.tfar = std::numeric_limits<float>::infinity();
    hit.ray.mask = 0xFFFFFFFFu;
    hit.ray.id = 0;
    hit.ray.flags = 0;
    hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &hit);
    if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
    ++crossings;
    tnear = std::max(hit.ray.tfar + kStep, std::nextafter(hit.ray.tfar, 1e30f) * (1.0f + 1e-6f));
  }
  return crossings;
}

}  // namespace

bool CollisionWorld::insideClosed(const glm::vec3& p) const {
  // Parity of crossings along three rays, by majority. Each runs slightly off an axis, so a
  // ray from a grid-aligned point does not run exactly along the faces or through the edges
  // of axis-aligned geometry. One ray is not enough: where two solids touch face to face
  // (a block on the ground, stacked courses of a stair) a ray that meets the shared face
  // crosses two coincident faces at one distance and counts them once, flipping its parity;
  // a second ray meeting such a face as well is far less likely.
  static const glm::vec3 kDirections[] = {glm::normalize(glm::vec3(1.0f, 1.3e-4f, 2.1e-4f)),
                                          glm::normalize(glm::vec3(-1.7e-4f, 1.0f, 1.1e-4f)),
                                          glm::normalize(glm::vec3(1.9e-4f, -1.2e-4f, 1.0f))};
  DenormalGuard denormals;
  int inside = 0;
  for (const glm::vec3& direction : kDirections) inside += rayCrossings(impl_->scene, p, direction) & 1;
  return inside >= 2;
}

}  // namespace clamber
