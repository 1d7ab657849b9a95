#pragma once

namespace spindrift {

/// The largest coordinate a particle position or mesh vertex may have, m. Every reader of
/// positions and meshes refuses a non-finite component or one beyond this (an Error naming
/// the file and the point), before it reaches a library that asserts or allocates by extent
/// (Embree, OpenVDB, the grids): a billion metres is far beyond any case, far inside float.
inline constexpr double maxPositionMagnitude = 1e9;

/// Whether |c| <= maxPositionMagnitude (false for NaN and inf).
inline bool admissibleCoordinate(double c) {
    return c <= maxPositionMagnitude && c >= -maxPositionMagnitude;
}

}  // namespace spindrift
