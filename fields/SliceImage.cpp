#include "fields/SliceImage.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>

#include "geometry/Error.h"

namespace clamber {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

// A five-stop colour ramp for t in [0, 1].
Rgb ramp(double t) {
  static constexpr double kStops[5][3] = {{20, 30, 140}, {0, 190, 220}, {40, 200, 60}, {250, 220, 30}, {220, 30, 20}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, int(t));
  const double f = t - i;
  Rgb out{};
  for (int c = 0; c < 3; ++c) out[std::size_t(c)] = std::uint8_t(std::lround(kStops[i][c] + f * (kStops[i + 1][c] - kStops[i][c])));
  return out;
}

constexpr Rgb kOccupied{28, 28, 32}, kUnreachedFree{128, 128, 128}, kGoal{255, 255, 255};

}  // namespace

RgbImage distanceSliceImage(const VoxelField& voxels, const DistanceMap& distance, const SliceRequest& request) {
  static constexpr const char* kAxisNames[3] = {"x", "y", "z"};
  const CellBox& box = voxels.occupancy.box;
  const double voxel = voxels.frame.voxelSize;
  const int normal = request.axis;
  // Cell centres along the normal lie at index * voxel (world-aligned 3D grid).
  const int layer = int(std::lround(request.at / voxel - voxels.frame.origin[normal] / voxel));
  if (normal < 0 || normal > 2 || layer < box.min[normal] || layer > box.max[normal]) {
    char text[160];
    std::snprintf(text, sizeof text, "--at %s=%g: outside the field's %s range [%g, %g] m", kAxisNames[std::clamp(normal, 0, 2)],
                  request.at, kAxisNames[std::clamp(normal, 0, 2)], box.min[std::clamp(normal, 0, 2)] * voxel,
                  box.max[std::clamp(normal, 0, 2)] * voxel);
    throw InputError(text);
  }
  // Image axes: across x -> (z, y); across y -> (x, z, with +z at the bottom so that the
  // picture is a view from above); across z -> (x, y).
  const int across = normal == 0 ? 2 : 0;
  const int down = normal == 1 ? 2 : 1;
  const bool flipDown = normal != 1;  // rows run from high to low
  const glm::ivec3 dims = box.dims();
  const int cellPixels = std::max(1, request.maxPixels / std::max(dims[across], dims[down]));
  float farthest = 0.0f;
  for (float d : distance.distance.values) farthest = std::max(farthest, d);

  RgbImage image;
  image.width = dims[across] * cellPixels;
  image.height = dims[down] * cellPixels;
  image.pixels.resize(std::size_t(image.width) * std::size_t(image.height) * 3);
  for (int row = 0; row < dims[down]; ++row)
    for (int column = 0; column < dims[across]; ++column) {
      glm::ivec3 cell;
      cell[normal] = layer;
      cell[across] = box.min[across] + column;
      cell[down] = flipDown ? box.max[down] - row : box.min[down] + row;
      Rgb colour = kUnreachedFree;
      if (voxels.occupancy.at(cell)) {
        colour = kOccupied;
      } else if (distance.distance.box.contains(cell) && distance.distance.at(cell) >= 0.0f) {
        colour = cell == distance.goalCell ? kGoal : ramp(farthest > 0 ? distance.distance.at(cell) / farthest : 0.0);
      }
      for (int py = 0; py < cellPixels; ++py)
        for (int px = 0; px < cellPixels; ++px) {
          std::uint8_t* pixel = &image.pixels[((std::size_t(row) * cellPixels + py) * image.width + std::size_t(column) * cellPixels + px) * 3];
          std::copy(colour.begin(), colour.end(), pixel);
        }
    }
  return image;
}

}  // namespace clamber
