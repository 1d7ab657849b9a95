#pragma once

#include "core/Error.h"
#include "core/Types.h"
#include "geometry/Lattice.h"
#include "geometry/OceanWaves.h"
#include "geometry/Shape.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace spindrift::geometry {

/// One fluid region of sampleDict: a shape filled with one phase, optionally below an ocean
/// surface, with an initial velocity.
struct FluidRegion {
    std::string key;       ///< scoped dictionary key, e.g. "fluid/column" (messages)
    SourceLocation where;  ///< where the entry is (messages)
    std::shared_ptr<const Shape> shape;
    int phase = 0;  ///< index into the phases of constant/fluidProperties
    std::string phaseName;
    Vec3d velocity = Vec3d::Zero();                    ///< uniform U, m/s
    std::function<Vec3d(const Vec3d&)> velocityField;  ///< added to U when set
    std::shared_ptr<const OceanWaves> ocean;  ///< fill only below its surface; adds orbital U
    /// The share of the region's lattice points it takes, picked by a hash of the point and
    /// `pickSeed` (so every thread count picks the same); the others are left to the regions
    /// after it (bubbles scattered through water: the air region first, the water after).
    double fraction = 1;
    std::uint64_t pickSeed = 0;
};

/// Fluid particles in structure-of-arrays form, #particles each.
struct FluidParticles {
    std::vector<Vec3d> positions;   ///< m
    std::vector<Vec3d> velocities;  ///< m/s
    std::vector<int> phase;         ///< phase index
    std::vector<int> region;        ///< index of the region that made the particle

    std::size_t size() const { return positions.size(); }
    /// Keeps the particles with keep[i] true, in order.
    void filter(const std::vector<char>& keep);
};

/// How a lattice point sits beside the walls: too close (removed), clear of them, or clear
/// and resting on them (a wall particle within the resting distance).
enum class WallFit : std::uint8_t { crowded, clear, resting };

struct FluidSamplingOptions {
    Lattice lattice{Lattice::Type::cubic, 1.0, Vec3d::Zero()};
    double jitter = 0;       ///< maximum displacement / spacing, in [0, 0.5)
    std::uint64_t seed = 1;  ///< jitter seed
    BoundingBox domain;      ///< no particle outside it
    /// Give each region its own lattice, with a point half a spacing in from the low corner
    /// of its box (clipped to the domain), so that a box of n spacings holds exactly n^3
    /// cells' centres; `lattice`'s origin is then ignored. Same-phase regions still share
    /// no point: a point inside an earlier region of its phase is left to that region.
    bool anchorPerRegion = false;
    /// With anchorPerRegion: how a point fits the walls (WallClearanceTest::fit). Where walls
    /// take some of a region's cell centres, each axis may anchor its lattice on the box's
    /// faces instead, so that a box filled to its tank's walls starts a spacing from them.
    std::function<WallFit(const Vec3d&)> wallFit;
};

/// Fills the regions with lattice points (in parallel over lattice layers; the result does
/// not depend on the thread count). A point belongs to the first region containing it;
/// a point inside two regions of different phases is an error naming both, and so is a
/// region that receives no particle. Jitter moves each point by a seeded random vector of
/// length up to jitter * spacing before the inside tests (a hash of the seed and the point's
/// lattice indices, so it does not depend on the order of work either).
FluidParticles sampleFluid(const std::vector<FluidRegion>& regions,
                           const FluidSamplingOptions& options);

/// The least distance (m) from a fluid particle to a wall particle at which the boundary model
/// (Akinci et al. 2012, wall particles on the surface) gives the rest density: the wall layer
/// stands in for the next lattice layer, one spacing away. A lattice filled to the wall puts
/// its first layer at nearest-particle distance sqrt(3)/2 s (cell centres), 40% over-dense,
/// and every pressure solver blows up on the first steps; 0.9 s removes that layer and keeps
/// a layer exactly one spacing away whatever the rounding.
inline double wallClearance(double spacing) {
    return 0.9 * spacing;
}

class PointGrid;

/// Whether a point is clear of the walls: no closer than `gap` (m) to any boundary particle
/// and inside no solid (a particle must not start in a wall); and whether it rests on them,
/// a boundary particle within `restingDistance` (m). `boundaryPoints` must outlive the test.
/// Thread-safe.
class WallClearanceTest {
public:
    WallClearanceTest(const std::vector<Vec3d>& boundaryPoints,
                      std::vector<const Shape*> solids,
                      double gap,
                      double restingDistance);
    ~WallClearanceTest();
    bool clear(const Vec3d& p) const;
    WallFit fit(const Vec3d& p) const;

private:
    std::unique_ptr<PointGrid> grid_;
    std::vector<const Shape*> solids_;
    double gap_;
    double restingDistance_;
};

/// Removes the fluid particles that are not clear of `walls`. Returns how many it removed.
std::size_t removeNearBoundaries(FluidParticles& fluid, const WallClearanceTest& walls);

/// Removes the fluid particles closer than `gap` (m) to any of `boundaryPoints` or inside
/// any of `solids` (a particle must not start in a wall). Returns how many it removed.
std::size_t removeNearBoundaries(FluidParticles& fluid,
                                 const std::vector<Vec3d>& boundaryPoints,
                                 const std::vector<const Shape*>& solids,
                                 double gap);

/// How many fluid particles lie closer than `distance` (m) to any of `boundaryPoints`.
std::size_t countCloserThan(const FluidParticles& fluid,
                            const std::vector<Vec3d>& boundaryPoints,
                            double distance);

}  // namespace spindrift::geometry
