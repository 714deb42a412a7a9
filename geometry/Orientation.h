#pragma once
// Orienting faces by free space: game and scan data often wind whole surfaces the wrong way
// (an open terrain with every normal facing down). Grasp extraction needs outward normals,
// so a face whose normal points down while the space straight above it is open (a vertical
// segment from just above its centre to above the mesh's top meets no surface) is taken to
// be the top of something, wound the wrong way, and flipped. A down-facing face with
// something above it (a ceiling under its roof, a box's bottom under its top) is kept.
// Ambiguous by design: a single-sided roof seen from below also gets flipped up.

#include <cstddef>

#include <vector>

#include "geometry/Mesh.h"
#include "geometry/Slice.h"

namespace clamber {

// Faces whose normal is more than ~10 degrees below horizontal (normal.y < -0.17) and that
// have open space above them. Internal frame (+Y up). One Embree BVH plus one segment per
// down-facing face.
std::size_t countDownFacingUnderOpenSky(const TriangleMesh& mesh);

// Flips those faces in place (swaps two indices); returns how many.
std::size_t orientByFreeSpace(TriangleMesh& mesh);

// 2D sections: the outward side of every segment. A section keeps no face normals, and the
// slicer chains segments in no particular direction, so for an open polyline (a terrain, a
// game level's faces left after CSG: floor, wall and ceiling in one piece) the side is judged
// by where the free space is, segment by segment:
//   - evidence: a segment that is not vertical gets verdicts from vertical lines through
//     points 0.25 m apart along it. Below all of a level or terrain is no free space, and each open segment
//     crossed going up is a boundary between free space and solid (or the void outside a
//     level), so an even number of open segments below it means free space above it (the
//     first surface above the ground is a floor; with a roof over it the 3D rule "open sky
//     above" would not tell). Weight: the segment's horizontal extent. Except where one
//     side is thinner than 0.3 m to the next surface and the other is not: the thin side is
//     solid (a block on a floor that runs on under it, a slab), whatever the parity.
//   - a segment takes the weighted majority of the verdicts of its own polyline within
//     1 m of arc of its ends (so walls, which get no verdict,
//     follow the floor and ceiling they join, and a stray crossing does not flip one tread);
//     with no verdict there, the polyline's majority; with none at all, the old rule (the
//     side whose normals point up on the whole).
// Closed polylines keep their winding's outside (right of the direction when counter-clockwise)
// and take no part in the parity. Deterministic; O(segments x verdict points) (sections are small).
struct SectionSides {
  // side[polyline][segment]: +1 the outward normal is right of the direction (d.y, -d.x),
  // -1 left of it.
  std::vector<std::vector<signed char>> side;
  // Open-polyline segments whose side differs from the whole-polyline rule's (for reports).
  std::size_t reorientedSegments = 0;
  std::size_t openSegments = 0;
};
SectionSides orientSectionByFreeSpace(const Section& section);

}  // namespace clamber
