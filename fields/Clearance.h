#pragma once
// Clearance for the planner's control point: occupancy grown by a radius, so that the
// wavefront distance (and with it the potential) leads the centre of mass along paths that
// keep a body's width off the surfaces (RPP's control points move in the free space of the
// body around them, not of a point).

#include <cstdint>

#include "fields/Grid.h"

namespace clamber {

// Marks every cell whose centre lies within `radiusCells` (cell units, >= 0) of an occupied
// cell's centre. A single-layer (planar) grid grows in its plane only.
DenseGrid<std::uint8_t> dilateOccupancy(const DenseGrid<std::uint8_t>& occupancy, double radiusCells);

}  // namespace clamber
