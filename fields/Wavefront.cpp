#include "fields/Wavefront.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "geometry/Error.h"

// Level-synchronous BFS (paper 3.2) tuned for one core. Measured choices (docs/fields.md):
//  - the occupancy is copied into a byte "state" array with a one-cell occupied border, so a
//    neighbour is a fixed offset (+-1, +-rowStride, +-layerStride) with no bounds checks;
//  - each frontier entry carries its padded index (for the state array) and its unpadded index
//    (for the output), both advanced by precomputed offsets, so no index is ever divided;
//  - a cell's distance is written when it is discovered, as (level + 1) * voxelSize: no
//    per-cell distance reads, and no second pass over the frontier;
//  - the plane-to-plane neighbours of cells a few entries ahead are prefetched (3D only);
//  - large arrays are advised to use transparent huge pages before first touch: on this
//    machine first-touch page faults cost more than the whole BFS otherwise.

namespace clamber {
namespace {

// State byte per padded cell. Anything non-zero blocks the wavefront.
constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kBlocked = 1;  // occupied or the padding border
constexpr std::uint8_t kVisited = 2;

// How far ahead in the frontier to prefetch the +-k neighbours (measured: 16 is ~5% faster
// than none on 256^3, 32 no better).
constexpr std::size_t kPrefetchDistance = 16;

void adviseHugePages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (bytes < 2 * kHuge) return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  // Only a hint: failure (no THP support) just leaves ordinary pages.
  if (end > begin) (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// A std::vector filled with `fill`, its pages advised before they are first touched.
template <class T>
void assignLarge(std::vector<T>& values, std::size_t count, T fill) {
  values.clear();
  values.reserve(count);
  adviseHugePages(values.data(), count * sizeof(T));
  values.assign(count, fill);
}

std::string cellText(const glm::ivec3& c) {
  std::ostringstream out;
  out << '(' << c.x << ',' << c.y << ',' << c.z << ')';
  return out.str();
}

std::string worldText(const glm::dvec3& p) {
  std::ostringstream out;
  out << '(' << p.x << ", " << p.y << ", " << p.z << ") m";
  return out.str();
}

// Frontier of one BFS level: padded and unpadded indices side by side. Raw buffers: growing
// a std::vector zero-fills it, which callgrind showed as 7% of the instructions.
struct Frontier {
  std::unique_ptr<std::uint32_t[]> padded, unpadded;
  std::size_t capacity = 0, size = 0;
  void reserve(std::size_t count) {
    if (capacity >= count) return;
    const std::size_t grown = std::max(count, capacity * 2);
    std::unique_ptr<std::uint32_t[]> newPadded(new std::uint32_t[grown]), newUnpadded(new std::uint32_t[grown]);
    adviseHugePages(newPadded.get(), grown * sizeof(std::uint32_t));
    adviseHugePages(newUnpadded.get(), grown * sizeof(std::uint32_t));
    // Only the empty "next" frontier ever grows, so nothing needs copying.
    padded = std::move(newPadded);
    unpadded = std::move(newUnpadded);
    capacity = grown;
  }
};

template <int NeighbourCount, bool PrefetchLayers>
std::size_t expand(std::uint8_t* state, float* distance, const std::uint32_t (&paddedOffset)[6],
                   const std::uint32_t (&unpaddedOffset)[6], double voxelSize, Frontier& current,
                   Frontier& next) {
  std::size_t reached = 0;
  for (std::uint64_t level = 0; current.size != 0; ++level) {
    reached += current.size;
    const float nextDistance = float(double(level + 1) * voxelSize);
    next.reserve(current.size * NeighbourCount);
    const std::uint32_t* fromPadded = current.padded.get();
    const std::uint32_t* fromUnpadded = current.unpadded.get();
    std::uint32_t* toPadded = next.padded.get();
    std::uint32_t* toUnpadded = next.unpadded.get();
    const std::size_t count = current.size;
    std::size_t added = 0;
    for (std::size_t f = 0; f < count; ++f) {
      if (PrefetchLayers && f + kPrefetchDistance < count) {
        const std::uint32_t ahead = fromPadded[f + kPrefetchDistance];
        __builtin_prefetch(state + std::uint32_t(ahead + paddedOffset[4]));
        __builtin_prefetch(state + std::uint32_t(ahead + paddedOffset[5]));
      }
      const std::uint32_t p = fromPadded[f], u = fromUnpadded[f];
      for (int n = 0; n < NeighbourCount; ++n) {
        const std::uint32_t q = p + paddedOffset[n];
        // A branch, not a branch-free select: measured faster here (the predictor wins).
        if (state[q] == kFree) {
          state[q] = kVisited;
          const std::uint32_t v = u + unpaddedOffset[n];
          distance[v] = nextDistance;
          toPadded[added] = q;
          toUnpadded[added] = v;
          ++added;
        }
      }
    }
    next.size = added;
    std::swap(current, next);
  }
  return reached;
}

}  // namespace

DistanceMap computeWavefront(const GridFrame& frame, const DenseGrid<std::uint8_t>& occupancy,
                             const glm::ivec3& goalCell) {
  const auto startTime = std::chrono::steady_clock::now();
  const CellBox& box = occupancy.box;
  if (!(frame.voxelSize > 0.0) || !std::isfinite(frame.voxelSize))
    throw InputError("wavefront: voxel size must be a positive finite number");
  const std::size_t cellCount = box.cellCount();
  if (occupancy.values.size() != cellCount)
    throw InputError("wavefront: occupancy holds " + std::to_string(occupancy.values.size()) +
                     " values for " + std::to_string(cellCount) + " cells");
  if (cellCount == 0 || !box.contains(goalCell))
    throw InputError("wavefront: goal cell " + cellText(goalCell) + " at " +
                     worldText(frame.cellCentre(goalCell)) + " is outside the grid (cells " +
                     cellText(box.min) + " to " + cellText(box.max) + ")");
  if (occupancy.at(goalCell) != 0)
    throw InputError("wavefront: goal cell " + cellText(goalCell) + " at " +
                     worldText(frame.cellCentre(goalCell)) + " is inside an obstacle");

  // Planar (one layer in k): 4-connected, no padding layers in k.
  const glm::ivec3 dims = box.dims();
  const bool planar = dims.z == 1;
  const std::uint64_t rowStride = std::uint64_t(dims.x) + 2;
  const std::uint64_t layerStride = rowStride * (std::uint64_t(dims.y) + 2);
  const std::uint64_t paddedLayers = planar ? 1 : std::uint64_t(dims.z) + 2;
  const std::uint64_t paddedCount = layerStride * paddedLayers;
  if (paddedCount > std::numeric_limits<std::uint32_t>::max())
    throw InputError("wavefront: grid of " + std::to_string(cellCount) +
                     " cells is too large (limit about 4.2e9 cells with padding)");

  DistanceMap map;
  map.frame = frame;
  map.goalCell = goalCell;
  map.distance.box = box;
  assignLarge(map.distance.values, cellCount, kUnreached);

  std::vector<std::uint8_t> state;
  assignLarge(state, std::size_t(paddedCount), kBlocked);
  const std::uint64_t firstLayer = planar ? 0 : 1;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j) {
      const std::uint8_t* row = &occupancy.values[(std::size_t(k) * dims.y + j) * dims.x];
      std::uint8_t* paddedRow = &state[(k + firstLayer) * layerStride + (j + 1) * rowStride + 1];
      for (int i = 0; i < dims.x; ++i) paddedRow[i] = row[i] != 0 ? kBlocked : kFree;
    }

  // Offsets as unsigned 32-bit: adding "-1" is adding 2^32 - 1, exact in modular arithmetic.
  const std::uint64_t unpaddedRow = std::uint64_t(dims.x), unpaddedLayer = unpaddedRow * std::uint64_t(dims.y);
  const std::uint32_t paddedOffset[6] = {1u, ~0u, std::uint32_t(rowStride), std::uint32_t(0 - rowStride),
                                         std::uint32_t(layerStride), std::uint32_t(0 - layerStride)};
  const std::uint32_t unpaddedOffset[6] = {1u, ~0u, std::uint32_t(unpaddedRow), std::uint32_t(0 - unpaddedRow),
                                           std::uint32_t(unpaddedLayer), std::uint32_t(0 - unpaddedLayer)};

  const glm::ivec3 g = goalCell - box.min;
  const auto goalPadded = std::uint32_t((g.z + firstLayer) * layerStride + (g.y + 1) * rowStride + g.x + 1);
  const auto goalUnpadded = std::uint32_t(occupancy.index(goalCell));
  state[goalPadded] = kVisited;
  map.distance.values[goalUnpadded] = 0.0f;

  Frontier current, next;
  current.reserve(1024);
  next.reserve(1024);
  current.padded[0] = goalPadded;
  current.unpadded[0] = goalUnpadded;
  current.size = 1;
  float* distance = map.distance.values.data();
  map.reachedCells =
      planar ? expand<4, false>(state.data(), distance, paddedOffset, unpaddedOffset, frame.voxelSize, current, next)
             : expand<6, true>(state.data(), distance, paddedOffset, unpaddedOffset, frame.voxelSize, current, next);

  map.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - startTime).count();
  return map;
}

}  // namespace clamber
