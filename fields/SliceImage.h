#pragma once
// A quick look at a wavefront field without a VDB viewer: one axis-aligned slice of the
// distance-to-goal map as a colour image (`clamber field ... --png SLICE.png --at y=H`).
//
// Colours: reached free cells from dark blue (at the goal) through cyan, green and yellow to
// red (the farthest reached cell); occupied cells near-black; free cells the wavefront never
// reached mid grey; the goal cell white. The image's right is the first remaining axis
// (x, or z for a slice across x), its top the second's high end (y, or z for a slice across y).

#include "fields/Voxelize.h"
#include "fields/Wavefront.h"
#include "geometry/Png.h"

namespace clamber {

struct SliceRequest {
  int axis = 1;           // 0 x, 1 y, 2 z: the slice's normal, internal frame
  double at = 0.0;        // the slice's position along that axis [m], internal frame
  int maxPixels = 1024;   // the longer image side at most; each cell is a square of >= 1 pixel
};

// Throws InputError when the slice lies outside the field ("--at y=9: outside the field's
// y range [-0.1, 4.2] m").
RgbImage distanceSliceImage(const VoxelField& voxels, const DistanceMap& distance, const SliceRequest& request);

}  // namespace clamber
