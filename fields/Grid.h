#pragma once
// Index space shared by every field of a scene: cells of size voxelSize whose centres are
// origin + i*voxelSize*axisU + j*voxelSize*axisV + k*voxelSize*axisW.
//
// 3D fields use the world axes and origin (cell (0,0,0) centred at the world origin, as
// FIELD.vdb promises). A 2D field lives in a plane: axisU, axisV span the plane, axisW is
// its normal, and the grid has the single layer k = 0.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace clamber {

struct GridFrame {
  double voxelSize = 0.05;  // metres, > 0
  glm::dvec3 origin{0.0};
  glm::dvec3 axisU{1.0, 0.0, 0.0}, axisV{0.0, 1.0, 0.0}, axisW{0.0, 0.0, 1.0};

  glm::dvec3 cellCentre(const glm::ivec3& cell) const;
  glm::dvec3 toIndex(const glm::dvec3& world) const;  // continuous index coordinates
  glm::ivec3 cellOf(const glm::dvec3& world) const;   // nearest cell centre
};

// Inclusive cell bounds.
struct CellBox {
  glm::ivec3 min{0}, max{-1};
  glm::ivec3 dims() const { return max - min + glm::ivec3(1); }
  std::size_t cellCount() const;
  bool contains(const glm::ivec3& c) const;
};

// A dense block of values over a CellBox, x fastest (i, then j, then k).
template <class T>
struct DenseGrid {
  CellBox box;
  std::vector<T> values;

  DenseGrid() = default;
  DenseGrid(const CellBox& b, T fill) : box(b), values(b.cellCount(), fill) {}
  std::size_t index(const glm::ivec3& c) const {
    const glm::ivec3 d = box.dims(), o = c - box.min;
    return (static_cast<std::size_t>(o.z) * d.y + o.y) * d.x + o.x;
  }
  T& at(const glm::ivec3& c) { return values[index(c)]; }
  const T& at(const glm::ivec3& c) const { return values[index(c)]; }
};

}  // namespace clamber
