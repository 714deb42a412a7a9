#pragma once
// Orienting faces by free space: game and scan data often wind whole surfaces the wrong way
// (an open terrain with every normal facing down). Grasp extraction needs outward normals,
// so a face whose normal points down while the space straight above it is open (a vertical
// segment from just above its centre to above the mesh's top meets no surface) is taken to
// be the top of something, wound the wrong way, and flipped. A down-facing face with
// something above it (a ceiling under its roof, a box's bottom under its top) is kept.
// Ambiguous by design: a single-sided roof seen from below also gets flipped up.

#include <cstddef>

#include "geometry/Mesh.h"

namespace clamber {

// Faces whose normal is more than ~10 degrees below horizontal (normal.y < -0.17) and that
// have open space above them. Internal frame (+Y up). One Embree BVH plus one segment per
// down-facing face.
std::size_t countDownFacingUnderOpenSky(const TriangleMesh& mesh);

// Flips those faces in place (swaps two indices); returns how many.
std::size_t orientByFreeSpace(TriangleMesh& mesh);

}  // namespace clamber
