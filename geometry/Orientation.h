#pragma once
// Orienting faces by free space: game and scan data often wind whole surfaces the wrong way
// (an open terrain with every normal facing down; a Quake III level, whose faces are wound
// clockwise, with every normal into the solid). Grasp extraction needs outward normals.
// Evidence: a face whose normal points down while the space straight above it is open (a
// vertical segment from just above its centre to above the mesh's top meets no surface) is
// the top of something wound the wrong way; one pointing up there is wound right. A
// down-facing face with something above it (a ceiling under its roof, a box's bottom under
// its top) gives no evidence. Ambiguous by design: a single-sided roof seen from below counts
// as a top.

#include <cstddef>

#include <vector>

#include "geometry/Mesh.h"
#include "geometry/Slice.h"

namespace clamber {

// Faces whose normal is more than ~10 degrees below horizontal (normal.y < -0.17) and that
// have open space above them. Internal frame (+Y up). One Embree BVH plus one segment per
// down-facing face.
std::size_t countDownFacingUnderOpenSky(const TriangleMesh& mesh);

// Orients the mesh in place (swaps two indices of a face); returns how many faces it turned.
// Faces joined by edges two faces share (vertices welded by exact position) are first wound
// consistently, each component as a whole; a component is then turned over when more of its
// area under open sky faces down than up. So a wall or a ceiling wound into the solid turns
// with the floor it joins (a level's ledge: its top under open sky, its face below the rim,
// which the grasp edge pass needs wound as the top is). A component with no evidence keeps
// the input's winding, face by face.
std::size_t orientByFreeSpace(TriangleMesh& mesh);

// 2D sections: the outward side of every segment. A section keeps no face normals, and the
// slicer chains segments in no particular direction, so for an open polyline (a terrain, a
// game level's faces left after CSG: floor, wall and ceiling in one piece) the side is judged
// by where the free space is, segment by segment:
//   - evidence: a segment that is not vertical gets verdicts from vertical lines through
//     points 0.25 m apart along it. A polyline is a boundary between free space and solid
//     (or the void outside a level), and below it all there is no free space, so a point
//     with an even number of its own polyline's segments below it has free space above it
//     (a room cut as one chain: the floor has none below, the ceiling has the floor; with a
//     roof over a floor the 3D rule "open sky above" would not tell). Only the own polyline
//     counts: levels are built of overlapping brushes, and a floor cut as a polyline of its
//     own runs on under a ledge or block standing on it. Except where one side is thinner
//     than 0.3 m to the next surface and the other is not: that side is solid (a slab).
//     Weight: each point's share of the segment's horizontal extent.
//   - a segment takes the weighted majority of the verdicts of its own polyline within
//     1 m of arc of its ends (so walls, which get no verdict,
//     follow the floor and ceiling they join, and a stray crossing does not flip one tread);
//     with no verdict there, the polyline's majority; with none at all, the old rule (the
//     side whose normals point up on the whole).
//   - `freePoints` (plane points known free: a scene's start and goal roots) overrule that
//     where they tell: the section is rasterised on a 0.05 m grid and flooded from them
//     (4-connected, no segment crossed). At points 0.25 m apart along a segment, each side's
//     first open cell within 0.3 m counts as reached when the flood got there the short way
//     (a path at most 1.25 x its L1 distance from the nearest free point + 2 m: over steps and
//     round a corner, not out of the level and back in through the void beyond its faces).
//     The free side is the one reached when the other is not, or the one reached 1 m sooner;
//     where both are reached and neither 1 m sooner, the top (a slab seen edge on, free above
//     and below, is stood on), unless the segment is steeper than ~80 degrees (normal.y at
//     most 0.17: a thin wall, no verdict); the segment takes the length-weighted majority.
//     Parity fails where a chain's own surface below a floor is not solid underneath (a slab
//     over a room, cut as one chain with its underside; an outdoor platform whose lower surface
//     faces a void); the free points are right there by definition. Segments they do not tell keep the 2D rule.
// Closed polylines keep their winding's outside (right of the direction when counter-clockwise)
// and take no part in the parity (nor the flood, which is skipped when there is no open one).
// Deterministic; O(segments x verdict points) plus the grid (at most 4e6 cells, coarser beyond).
struct SectionSides {
  // side[polyline][segment]: +1 the outward normal is right of the direction (d.y, -d.x),
  // -1 left of it.
  std::vector<std::vector<signed char>> side;
  // Open-polyline segments whose side differs from the whole-polyline rule's (for reports).
  std::size_t reorientedSegments = 0;
  std::size_t openSegments = 0;
  std::size_t byReach = 0;         // open segments whose side the free points' reach gave
  std::size_t reachOverruled = 0;  // of those, where the 2D rule alone gives the other side
};
SectionSides orientSectionByFreeSpace(const Section& section, const std::vector<glm::dvec2>& freePoints = {});

}  // namespace clamber
