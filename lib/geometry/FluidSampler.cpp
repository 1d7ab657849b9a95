#include "geometry/FluidSampler.h"

#include "core/FormatNumber.h"
#include "core/Parallel.h"
#include "geometry/PointGrid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>

namespace spindrift::geometry {

namespace {

std::uint64_t splitmix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

/// A point of the unit ball from the hash of (seed, i, j, k).
Vec3d jitterDirection(std::uint64_t seed, long i, long j, long k) {
    std::uint64_t h = splitmix(seed ^ splitmix(static_cast<std::uint64_t>(i) ^
                                               splitmix(static_cast<std::uint64_t>(j) ^
                                                        splitmix(static_cast<std::uint64_t>(k)))));
    // Rejection sampling of the cube [-1, 1]^3: 52% acceptance, a handful of hashes at most.
    for (;;) {
        Vec3d v;
        for (int c = 0; c < 3; ++c) {
            h = splitmix(h);
            v[c] = 2.0 * static_cast<double>(h >> 11) * 0x1.0p-53 - 1.0;
        }
        if (v.squaredNorm() <= 1.0) {
            return v;
        }
    }
}

// Whether the region's fraction takes the point: a hash of its coordinates' bits, uniform
// in [0, 1).
bool picked(const FluidRegion& r, const Vec3d& p) {
    if (r.fraction >= 1) {
        return true;
    }
    std::uint64_t h = r.pickSeed;
    for (int c = 0; c < 3; ++c) {
        h = splitmix(h ^ std::bit_cast<std::uint64_t>(p[c]));
    }
    return static_cast<double>(h >> 11) * 0x1.0p-53 < r.fraction;
}

bool contains(const FluidRegion& r, const Vec3d& p) {
    return r.shape->inside(p) && (!r.ocean || r.ocean->underwater(p)) && picked(r, p);
}

}  // namespace

void FluidParticles::filter(const std::vector<char>& keep) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        if (keep[i]) {
            positions[n] = positions[i];
            velocities[n] = velocities[i];
            phase[n] = phase[i];
            region[n] = region[i];
            ++n;
        }
    }
    positions.resize(n);
    velocities.resize(n);
    phase.resize(n);
    region.resize(n);
}

namespace {

/// The lattice points of `regions[r]` inside the domain that no earlier region of the same
/// phase holds, in layer order. Throws when a point lies in an earlier region of another
/// phase.
std::vector<Vec3d> regionPoints(const std::vector<FluidRegion>& regions,
                                std::size_t r,
                                const Lattice& lattice,
                                const BoundingBox& box,
                                const FluidSamplingOptions& options) {
    const FluidRegion& region = regions[r];
    const double jitter = options.jitter * options.lattice.spacing();
    // Jitter can carry a point in from just outside the box.
    const BoundingBox scan = box.padded(jitter);
    long k0 = 0, k1 = -1;
    if (!box.empty()) {
        lattice.layerRange(scan, k0, k1);
    }
    const long layers = std::max(0L, k1 - k0 + 1);
    std::vector<std::vector<Vec3d>> found(static_cast<std::size_t>(layers));
    std::vector<std::string> conflict(static_cast<std::size_t>(layers));
    parallelForDynamic(
        0, layers,
        [&](std::int64_t layer) {
            auto& mine = found[static_cast<std::size_t>(layer)];
            lattice.forEachInLayer(scan, k0 + layer, [&](long i, long j, long k, const Vec3d& lp) {
                const Vec3d p =
                    jitter > 0 ? Vec3d(lp + jitter * jitterDirection(options.seed, i, j, k)) : lp;
                if (!options.domain.contains(p) || !contains(region, p)) {
                    return;
                }
                for (std::size_t q = 0; q < r; ++q) {
                    if (!contains(regions[q], p)) {
                        continue;
                    }
                    // A region with a fraction shares its space: the points it picked are
                    // its own, whatever the phase of the regions after it.
                    if (regions[q].phase != region.phase && regions[q].fraction >= 1 &&
                        conflict[static_cast<std::size_t>(layer)].empty()) {
                        conflict[static_cast<std::size_t>(layer)] =
                            "overlaps " + regions[q].key + " (phase '" + regions[q].phaseName +
                            "') with phase '" + region.phaseName + "', e.g. at " +
                            formatVector("%g", p) +
                            "; regions of different phases must not overlap";
                    }
                    return;  // same phase: the earlier region has the point
                }
                mine.push_back(p);
            });
        },
        1);
    for (const std::string& c : conflict) {
        if (!c.empty()) {
            throw Error::at(region.where, region.key, c);
        }
    }
    std::vector<Vec3d> points;
    for (const auto& layer : found) {
        points.insert(points.end(), layer.begin(), layer.end());
    }
    return points;
}

/// How well a phase fits the walls: the points clear of them first, then those resting on
/// them (a wall particle within 1.3 spacings: a lattice layer one spacing from a flat wall,
/// aligned with the wall particles or offset by half a spacing in both tangents).
struct WallFitScore {
    std::size_t clear = 0;
    std::size_t resting = 0;
    bool operator>(const WallFitScore& o) const {
        return clear != o.clear ? clear > o.clear : resting > o.resting;
    }
};

WallFitScore scoreWallFit(const std::vector<Vec3d>& points,
                          const std::function<WallFit(const Vec3d&)>& wallFit) {
    std::vector<WallFit> fit(points.size(), WallFit::crowded);
    parallelFor(0, static_cast<std::int64_t>(points.size()), [&](std::int64_t i) {
        fit[static_cast<std::size_t>(i)] = wallFit(points[static_cast<std::size_t>(i)]);
    });
    WallFitScore score;
    score.resting = static_cast<std::size_t>(std::count(fit.begin(), fit.end(), WallFit::resting));
    score.clear = score.resting +
                  static_cast<std::size_t>(std::count(fit.begin(), fit.end(), WallFit::clear));
    return score;
}

/// The points of a region anchored at its box: cell centres, unless walls take some of
/// them; then each axis in turn moves its lattice half a spacing (points on the box's faces
/// and a spacing from them) where that keeps more points clear of the walls, or as many
/// with more resting on them. A box filled to flat walls then starts one spacing from the
/// wall particles, at the rest density, instead of losing its first layer to the gap and
/// falling half a spacing onto the walls.
std::vector<Vec3d> anchoredRegionPoints(const std::vector<FluidRegion>& regions,
                                        std::size_t r,
                                        const BoundingBox& box,
                                        const FluidSamplingOptions& options) {
    const double s = options.lattice.spacing();
    Vec3d phase = Vec3d::Constant(0.5);
    auto sample = [&](const Vec3d& ph) {
        const Lattice lattice(options.lattice.type(), s, box.lo + s * ph);
        return regionPoints(regions, r, lattice, box, options);
    };
    std::vector<Vec3d> best = sample(phase);
    if (!options.wallFit || best.empty()) {
        return best;
    }
    WallFitScore bestScore = scoreWallFit(best, options.wallFit);
    if (bestScore.clear == best.size()) {
        return best;  // no wall takes a cell centre: the region keeps exactly its cells
    }
    for (int axis = 0; axis < 3; ++axis) {
        Vec3d trial = phase;
        trial[axis] = 0.0;
        std::vector<Vec3d> candidate = sample(trial);
        const WallFitScore score = scoreWallFit(candidate, options.wallFit);
        if (score > bestScore) {
            phase = trial;
            best = std::move(candidate);
            bestScore = score;
        }
    }
    return best;
}

}  // namespace

FluidParticles sampleFluid(const std::vector<FluidRegion>& regions,
                           const FluidSamplingOptions& options) {
    FluidParticles out;
    for (std::size_t r = 0; r < regions.size(); ++r) {
        const FluidRegion& region = regions[r];
        BoundingBox box = region.shape->bounds();
        box.lo = box.lo.cwiseMax(options.domain.lo);
        box.hi = box.hi.cwiseMin(options.domain.hi);
        const bool anchored = options.anchorPerRegion && !box.empty();
        std::vector<Vec3d> points = anchored
                                        ? anchoredRegionPoints(regions, r, box, options)
                                        : regionPoints(regions, r, options.lattice, box, options);
        const std::size_t first = out.size();
        out.positions.insert(out.positions.end(), points.begin(), points.end());
        if (points.empty()) {
            std::ostringstream msg;
            msg << "no particle lies inside this region at particleSpacing "
                << options.lattice.spacing()
                << " (is it thinner than the spacing, or outside the domain?)";
            throw Error::at(region.where, region.key, msg.str());
        }
        out.phase.resize(out.size(), region.phase);
        out.region.resize(out.size(), static_cast<int>(r));
        out.velocities.resize(out.size(), region.velocity);
        if (region.velocityField) {
            for (std::size_t i = first; i < out.size(); ++i) {
                out.velocities[i] += region.velocityField(out.positions[i]);
            }
        }
        if (region.ocean) {
            std::vector<Vec3d> orbital;
            region.ocean->velocities(points, orbital);
            for (std::size_t i = 0; i < orbital.size(); ++i) {
                out.velocities[first + i] += orbital[i];
            }
        }
    }
    return out;
}

WallClearanceTest::WallClearanceTest(const std::vector<Vec3d>& boundaryPoints,
                                     std::vector<const Shape*> solids,
                                     double gap,
                                     double restingDistance)
    : solids_(std::move(solids)), gap_(gap), restingDistance_(restingDistance) {
    const double reach = std::max(gap, restingDistance);
    if (reach > 0 && !boundaryPoints.empty()) {
        grid_ = std::make_unique<PointGrid>(boundaryPoints, reach);
    }
}

WallClearanceTest::~WallClearanceTest() = default;

bool WallClearanceTest::clear(const Vec3d& p) const {
    if (grid_ && gap_ > 0 && grid_->anyCloserThan(p, gap_)) {
        return false;
    }
    return std::none_of(solids_.begin(), solids_.end(),
                        [&](const Shape* solid) { return solid->inside(p); });
}

WallFit WallClearanceTest::fit(const Vec3d& p) const {
    if (!clear(p)) {
        return WallFit::crowded;
    }
    const bool resting = grid_ && restingDistance_ > 0 && grid_->anyCloserThan(p, restingDistance_);
    return resting ? WallFit::resting : WallFit::clear;
}

std::size_t removeNearBoundaries(FluidParticles& fluid, const WallClearanceTest& walls) {
    std::vector<char> keep(fluid.size(), 1);
    parallelFor(0, static_cast<std::int64_t>(fluid.size()), [&](std::int64_t i) {
        keep[static_cast<std::size_t>(i)] =
            walls.clear(fluid.positions[static_cast<std::size_t>(i)]);
    });
    const std::size_t before = fluid.size();
    fluid.filter(keep);
    return before - fluid.size();
}

std::size_t removeNearBoundaries(FluidParticles& fluid,
                                 const std::vector<Vec3d>& boundaryPoints,
                                 const std::vector<const Shape*>& solids,
                                 double gap) {
    return removeNearBoundaries(fluid, WallClearanceTest(boundaryPoints, solids, gap, 0));
}

std::size_t countCloserThan(const FluidParticles& fluid,
                            const std::vector<Vec3d>& boundaryPoints,
                            double distance) {
    if (boundaryPoints.empty() || !(distance > 0)) {
        return 0;
    }
    const PointGrid grid(boundaryPoints, distance);
    std::vector<char> close(fluid.size(), 0);
    parallelFor(0, static_cast<std::int64_t>(fluid.size()), [&](std::int64_t i) {
        const auto k = static_cast<std::size_t>(i);
        close[k] = grid.anyCloserThan(fluid.positions[k], distance) ? 1 : 0;
    });
    return static_cast<std::size_t>(std::count(close.begin(), close.end(), 1));
}

}  // namespace spindrift::geometry
