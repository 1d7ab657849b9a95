#pragma once

#include "core/SolidProperties.h"
#include "geometry/Shape.h"

namespace spindrift::geometry {

/// A shape's solid (unit density: volume, centre, inertia) integrated over the cells of a
/// grid that tiles its bounding box exactly, each cell counted whole where the shape holds
/// its centre: exact for a box along the axes, within a cell's share of the surface for
/// other shapes. `cell`: the largest cell edge, m (a finer grid is used where the box would
/// otherwise hold fewer than 32 cells across); at most about 16M cells.
SolidProperties solidOfShape(const Shape& shape, double cell);

}  // namespace spindrift::geometry
