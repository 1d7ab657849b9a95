#include "geometry/FluidSampler.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "geometry/BoundarySampler.h"
#include "geometry/Box.h"
#include "geometry/InvertedShape.h"
#include "geometry/PointGrid.h"
#include "geometry/Sphere.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace spindrift::geometry;
using spindrift::Error;
using spindrift::Vec3d;

namespace {

FluidRegion region(std::string key,
                   std::shared_ptr<const Shape> shape,
                   int phase = 0,
                   std::string phaseName = "water") {
    FluidRegion r;
    r.key = std::move(key);
    r.where = {"system/sampleDict", 12};
    r.shape = std::move(shape);
    r.phase = phase;
    r.phaseName = std::move(phaseName);
    return r;
}

FluidSamplingOptions options(Lattice::Type type, double s, Vec3d origin = Vec3d::Zero()) {
    FluidSamplingOptions o;
    o.lattice = Lattice(type, s, origin);
    o.domain = BoundingBox(Vec3d::Constant(-10), Vec3d::Constant(10));
    return o;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(FluidSampler, CubicBoxCountIsTheLatticeCount) {
    const Vec3d lo(0.013, -0.21, 0.503), hi(1.027, 0.33, 0.91);
    const double s = 0.02;
    const auto fluid = sampleFluid({region("fluid/box", std::make_shared<Box>(lo, hi))},
                                   options(Lattice::Type::cubic, s));
    // Lattice points i s in (lo, hi) per axis: floor(hi/s) - ceil(lo/s) + 1 (no point on a face
    // here).
    std::size_t expected = 1;
    double bound = 0;
    for (int a = 0; a < 3; ++a) {
        expected *= static_cast<std::size_t>(std::floor(hi[a] / s) - std::ceil(lo[a] / s) + 1);
        bound += s / (hi[a] - lo[a]);  // at most one layer more or less per axis
    }
    EXPECT_EQ(fluid.size(), expected);
    const double volume = (hi - lo).prod();
    EXPECT_NEAR(fluid.size() * s * s * s, volume, bound * volume);
}

TEST(FluidSampler, HcpBoxVolume) {
    const Vec3d lo(0, 0, 0), hi(1, 0.8, 0.6);
    const double s = 0.02;
    Lattice lattice(Lattice::Type::hcp, s, Vec3d(0.3 * s, 0.1 * s, 0.2 * s));
    FluidSamplingOptions o = options(Lattice::Type::hcp, s, lattice.origin());
    const auto fluid = sampleFluid({region("fluid/box", std::make_shared<Box>(lo, hi))}, o);
    // One layer of spacing s, s sqrt(3)/2, s sqrt(2/3) per axis at most.
    const double bound = s / 1.0 + s * Lattice::rowStep / 0.8 + s * Lattice::layerStep / 0.6;
    EXPECT_NEAR(fluid.size() * lattice.particleVolume(), 0.48, bound * 0.48);
    // Nearest neighbours are exactly s apart.
    const PointGrid grid(fluid.positions, s);
    for (std::size_t i = 0; i < fluid.size(); i += 97) {
        double nearestDistance = 1e9;
        grid.forEachNeighbour(fluid.positions[i], s * 1.01, [&](std::size_t j) {
            if (j != i) {
                nearestDistance =
                    std::min(nearestDistance, (fluid.positions[j] - fluid.positions[i]).norm());
            }
        });
        EXPECT_NEAR(nearestDistance, s, 1e-9);
    }
}

TEST(FluidSampler, SphereVolumeToTheLatticeError) {
    // R = 20 s: the lattice-point count in a ball deviates from its volume by O(R^1.5) points
    // (the sphere problem; ~0.3% here), 1% bounds it for any offset.
    const double R = 0.4, s = 0.02;
    for (auto type : {Lattice::Type::cubic, Lattice::Type::hcp}) {
        const auto fluid = sampleFluid(
            {region("fluid/ball", std::make_shared<Sphere>(Vec3d(0.013, 0.007, -0.002), R))},
            options(type, s, Vec3d(0.001, 0.002, 0.003)));
        const double volume = 4.0 / 3.0 * std::numbers::pi * R * R * R;
        EXPECT_NEAR(fluid.size() * Lattice(type, s, Vec3d::Zero()).particleVolume(), volume,
                    0.01 * volume)
            << Lattice::typeName(type);
    }
}

TEST(FluidSampler, JitterIsBoundedAndIndependentOfThreads) {
    const double s = 0.05;
    FluidSamplingOptions o = options(Lattice::Type::cubic, s);
    o.jitter = 0.2;
    o.seed = 42;
    const std::vector<FluidRegion> regions = {
        region("fluid/box", std::make_shared<Box>(Vec3d(0, 0, 0), Vec3d(1, 1, 1)))};
    const int threads = spindrift::threadCount();
    spindrift::setThreadCount(1);
    const auto one = sampleFluid(regions, o);
    spindrift::setThreadCount(2);
    const auto two = sampleFluid(regions, o);
    spindrift::setThreadCount(threads);
    ASSERT_EQ(one.size(), two.size());
    EXPECT_EQ(one.positions, two.positions);
    int moved = 0;
    for (const Vec3d& p : one.positions) {
        const Vec3d lattice = (p / s).array().round().matrix() * s;
        EXPECT_LE((p - lattice).norm(), 0.2 * s + 1e-12);
        moved += (p - lattice).norm() > 1e-6;
    }
    EXPECT_GT(moved, static_cast<int>(one.size()) / 2);
}

TEST(FluidSampler, SamePhaseOverlapHasNoDuplicates) {
    const double s = 0.05;
    const auto fluid =
        sampleFluid({region("fluid/a", std::make_shared<Box>(Vec3d(0, 0, 0), Vec3d(1, 1, 1))),
                     region("fluid/b", std::make_shared<Box>(Vec3d(0.5, 0, 0), Vec3d(1.5, 1, 1)))},
                    options(Lattice::Type::cubic, s, Vec3d::Constant(0.025)));
    EXPECT_EQ(fluid.size(), 30u * 20u * 20u);  // the union [0, 1.5] x [0, 1]^2
}

TEST(FluidSampler, AFractionTakesItsShareAndLeavesTheRestToTheRegionsAfterIt) {
    // Air scattered through water: 15% of a box's 8000 lattice points are air, picked by a
    // hash of each point, the rest water; together they fill the box once.
    const double s = 0.05;
    const auto box = std::make_shared<Box>(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
    FluidRegion air = region("fluid/bubbles", box, 1, "air");
    air.fraction = 0.15;
    air.pickSeed = 7;
    const auto sample = [&](int threads) {
        spindrift::setThreadCount(threads);
        return sampleFluid({air, region("fluid/water", box)},
                           options(Lattice::Type::cubic, s, Vec3d::Constant(0.025)));
    };
    const FluidParticles one = sample(1), two = sample(2);
    EXPECT_EQ(one.size(), 8000u);
    const auto bubbles = std::count(one.phase.begin(), one.phase.end(), 1);
    // Binomial: 1200 +- 32 (one standard deviation); four deviations either side.
    EXPECT_NEAR(double(bubbles), 1200.0, 130.0);
    EXPECT_EQ(one.positions, two.positions);
    EXPECT_EQ(one.phase, two.phase);
}

TEST(FluidSampler, ErrorsNameTheRegion) {
    const double s = 0.05;
    EXPECT_EQ(errorOf([&] {
                  sampleFluid(
                      {region("fluid/water", std::make_shared<Box>(Vec3d(0, 0, 0), Vec3d(1, 1, 1))),
                       region("fluid/oil", std::make_shared<Box>(Vec3d(0.9, 0, 0), Vec3d(2, 1, 1)),
                              1, "oil")},
                      options(Lattice::Type::cubic, s, Vec3d::Constant(0.025)));
              }),
              "system/sampleDict:12: fluid/oil: overlaps fluid/water (phase 'water') with phase "
              "'oil', e.g. at "
              "(0.925 0.025 0.025); regions of different phases must not overlap");
    EXPECT_EQ(errorOf([&] {
                  sampleFluid({region("fluid/thin",
                                      std::make_shared<Box>(Vec3d(0.01, 0, 0), Vec3d(0.02, 1, 1)))},
                              options(Lattice::Type::cubic, s, Vec3d::Zero()));
              }),
              "system/sampleDict:12: fluid/thin: no particle lies inside this region at "
              "particleSpacing 0.05 "
              "(is it thinner than the spacing, or outside the domain?)");
}

TEST(FluidSampler, GapToBoundaryParticles) {
    // A tank filled to its walls: the boundary particles sit on the walls, the fluid lattice
    // half a spacing inside; with a gap of one spacing the first layer must go.
    const double s = 0.05, gap = s;
    const auto tank =
        std::make_shared<InvertedShape>(std::make_unique<Box>(Vec3d(0, 0, 0), Vec3d(1, 0.6, 0.5)));
    BoundarySamplingOptions bo;
    bo.spacing = s;
    bo.layers = 2;
    bo.support = 2 * s;
    bo.clip = BoundingBox(Vec3d::Constant(-0.2), Vec3d::Constant(1.2));
    const BoundaryParticles wall = sampleBoundary(*tank, bo);
    FluidSamplingOptions fo = options(Lattice::Type::cubic, s, Vec3d::Constant(0.5 * s));
    fo.jitter = 0.3;
    auto fluid = sampleFluid(
        {region("fluid/all", std::make_shared<Box>(Vec3d(0, 0, 0), Vec3d(1, 0.6, 0.5)))}, fo);
    std::size_t close = 0;
    for (const Vec3d& p : fluid.positions) {
        bool near = false;
        for (const Vec3d& b : wall.positions) {
            near = near || (p - b).norm() < gap;
        }
        close += near;
    }
    ASSERT_GT(close, 0u);
    const std::size_t before = fluid.size();
    const std::size_t removed = removeNearBoundaries(fluid, wall.positions, {tank.get()}, gap);
    EXPECT_EQ(removed, close);
    EXPECT_EQ(fluid.size(), before - close);
    double nearestDistance = 1e9;
    for (const Vec3d& p : fluid.positions) {
        for (const Vec3d& b : wall.positions) {
            nearestDistance = std::min(nearestDistance, (p - b).norm());
        }
    }
    EXPECT_GE(nearestDistance, gap);
}
