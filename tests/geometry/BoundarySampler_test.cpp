#include "geometry/BoundarySampler.h"

#include "geometry/Box.h"
#include "geometry/HalfSpace.h"
#include "geometry/InvertedShape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace spindrift::geometry;
using spindrift::Vec3d;

namespace {

/// The plane integral of the cubic spline of support H, 2 pi int_0^H W(r) r dr = 1.4 / H
/// (piecewise polynomial integrals of the survey's eq. 5, worked by hand).
double planeIntegral(double support) {
    return 1.4 / support;
}

double w0(double support) {
    return 8.0 / (std::numbers::pi * support * support * support);
}

std::size_t nearest(const BoundaryParticles& b, const Vec3d& p) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < b.size(); ++i) {
        if ((b.positions[i] - p).norm() < (b.positions[best] - p).norm()) {
            best = i;
        }
    }
    return best;
}

}  // namespace

TEST(BoundarySampler, KernelIsNormalised) {
    // Radial quadrature of W over the ball: 4 pi int_0^H W r^2 dr = 1.
    const double H = 0.3;
    double sum = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double r = (i + 0.5) * H / n;
        sum += 4 * std::numbers::pi * cubicSpline(r, H) * r * r * H / n;
    }
    EXPECT_NEAR(sum, 1.0, 1e-6);  // midpoint rule error at 20000 steps
    EXPECT_EQ(cubicSpline(H, H), 0.0);
    EXPECT_NEAR(
        2 * std::numbers::pi *
            [&] {
                double s = 0;
                for (int i = 0; i < n; ++i) {
                    const double r = (i + 0.5) * H / n;
                    s += cubicSpline(r, H) * r * H / n;
                }
                return s;
            }(),
        planeIntegral(H), 1e-6);
}

// The floor z = 0 sampled on the lattice of spacing s, `layers` deep, with support H, over
// the square |x|, |y| <= half.
BoundaryParticles sampledFloor(double s, int layers, double H, double half) {
    const HalfSpace floor(Vec3d(0, 0, 0), Vec3d(0, 0, 1));
    BoundarySamplingOptions o;
    o.spacing = s;
    o.layers = layers;
    o.support = H;
    o.clip = BoundingBox(Vec3d(-half, -half, -layers * s), Vec3d(half, half, 0.01));
    return sampleBoundary(floor, o);
}

TEST(BoundarySampler, FlatWallKernelSumsAreThePlaneAndHalfLatticeSums) {
    // The scale of the volumes, checked against what the sums must be: one layer sums to the
    // plane integral over s^2 (the cubic spline is C2, so the lattice sum at H = 2s..4s is
    // within 0.4% of the integral, Euler-Maclaurin); the middle of a wall deeper than two
    // supports to the full lattice's 1/s^3 (partition of unity; within 0.2% at H = 2s..4s,
    // summed by hand); its surface layer to half of that plus half the plane (the lattice
    // half-space with the plane counted once). 1% bounds each.
    const double s = 0.05;
    for (double factor : {2.0, 3.0, 4.0}) {
        const double H = factor * s, plane = planeIntegral(H) / (s * s), full = 1 / (s * s * s);
        EXPECT_NEAR(flatWallKernelSum(0, 1, s, H), plane, 0.01 * plane);
        EXPECT_NEAR(flatWallKernelSum(5, 11, s, H), full, 0.01 * full);
        EXPECT_NEAR(flatWallKernelSum(0, 11, s, H), 0.5 * (full + plane), 0.01 * full);
    }
}

TEST(BoundarySampler, FlatWallParticlesHaveTheLatticeCellVolume) {
    // Every layer of a flat wall on the lattice stands for s^3 of solid, whatever the support
    // and the depth: its particles' sums are the flat-wall sums (the same terms in another
    // order, so 1e-9).
    const double s = 0.05;
    for (int layers : {1, 2, 3}) {
        for (double factor : {2.0, 3.0, 4.0}) {
            const double H = factor * s;
            const BoundaryParticles b = sampledFloor(s, layers, H, 1);
            ASSERT_EQ(b.size(), static_cast<std::size_t>(layers) * 41u * 41u);
            int interior = 0;
            for (std::size_t i = 0; i < b.size(); ++i) {
                if (b.positions[i].head<2>().cwiseAbs().maxCoeff() < 1 - H) {
                    EXPECT_NEAR(b.volumes[i], s * s * s, 1e-9 * s * s * s);
                    EXPECT_NEAR((b.normals[i] - Vec3d::UnitZ()).norm(), 0, 1e-12);
                    ++interior;
                }
            }
            EXPECT_GT(interior, 900 * layers);  // 31^2 a layer at H = 4s
        }
    }
}

TEST(BoundarySampler, FluidOnTheLatticeStartsAtRestDensityNextToTheWall) {
    // What the volumes are for: a fluid lattice of spacing s whose first layer lies one
    // spacing above a layered floor has sum_f s^3 W + sum_b V_b W = 1 at every height, as in
    // the bulk. The full lattice sum is 1 within 0.2% at H = 2s..4s (partition of unity,
    // summed by hand), so 0.5%. Akinci's plain 1/sum gave the first layer 1.027 at H = 2s.
    const double s = 0.05;
    for (double factor : {2.0, 3.0, 4.0}) {
        const double H = factor * s;
        const int layers = static_cast<int>(std::ceil(factor));
        const BoundaryParticles b = sampledFloor(s, layers, H, 0.5);
        for (int height = 1; height <= layers + 1; ++height) {
            const Vec3d x(0, 0, height * s);
            double sum = 0;
            for (std::size_t i = 0; i < b.size(); ++i) {
                sum += b.volumes[i] * cubicSpline((b.positions[i] - x).norm(), H);
            }
            const int reach = static_cast<int>(std::ceil(factor));
            for (int k = 1; k <= height + reach; ++k) {
                for (int i = -reach; i <= reach; ++i) {
                    for (int j = -reach; j <= reach; ++j) {
                        sum += s * s * s * cubicSpline((Vec3d(i * s, j * s, k * s) - x).norm(), H);
                    }
                }
            }
            EXPECT_NEAR(sum, 1.0, 0.005) << "H = " << factor << " s, fluid layer " << height;
        }
    }
}

TEST(BoundarySampler, EdgeAndCornerVolumesFollowTheKernel) {
    // Box surface, one layer: at an edge two closed half-planes meet, and their trapezoid sums
    // add to the full plane's, so an edge has a face's volume s^3; at a corner three closed
    // quarter-planes meet: sum = (3/4) I_plane / s^2 + W(0) / 4 (Euler-Maclaurin on each
    // quarter-plane, the shared edges and the corner counted once), and the volume is s^3
    // times the flat sum over that. Lattice error as on the flat wall: 1%.
    const double s = 0.05;
    for (double factor : {2.0, 3.0}) {
        const double H = factor * s;
        const Box box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
        BoundarySamplingOptions o;
        o.spacing = s;
        o.layers = 1;
        o.support = H;
        o.clip = BoundingBox(Vec3d(-1, -1, -1), Vec3d(2, 2, 2));
        const BoundaryParticles b = sampleBoundary(box, o);
        const double face = s * s * s;
        const double plane = planeIntegral(H) / (s * s);
        const double corner = face * plane / (0.75 * plane + 0.25 * w0(H));
        EXPECT_NEAR(b.volumes[nearest(b, Vec3d(0.5, 0.5, 0))], face, 0.01 * face);
        EXPECT_NEAR(b.volumes[nearest(b, Vec3d(0.5, 0, 0))], face, 0.01 * face);
        for (int c = 0; c < 8; ++c) {
            const Vec3d p(c & 1, (c >> 1) & 1, (c >> 2) & 1);
            const std::size_t i = nearest(b, p);
            EXPECT_NEAR((b.positions[i] - p).norm(), 0, 1e-12);
            EXPECT_NEAR(b.volumes[i], corner, 0.01 * corner);
            EXPECT_NEAR(b.normals[i].dot((p - Vec3d::Constant(0.5)).normalized()), 1, 1e-12);
        }
        // A tank (the inverted box) has the same particles with the normals turned inward.
        const InvertedShape tank(std::make_unique<Box>(Vec3d(0, 0, 0), Vec3d(1, 1, 1)));
        const BoundaryParticles t = sampleBoundary(tank, o);
        ASSERT_EQ(t.size(), b.size());
        const std::size_t i = nearest(t, Vec3d(0, 0, 0));
        EXPECT_NEAR(t.volumes[i], corner, 0.01 * corner);
        EXPECT_NEAR(t.normals[i].dot(Vec3d::Ones().normalized()), 1, 1e-12);
    }
}

TEST(BoundarySampler, TankEdgesAndCornersKeepTheLatticeCell) {
    // Inside a tank of two layers the solid wraps round the inner edges and corners, so their
    // kernel sums exceed the flat wall's; the particles there are lattice cells all the
    // same, and the volume stays s^3 (a capped ratio, so exactly up to rounding). Outside a
    // box of two layers the convex corner's sum falls short of the flat wall's, and the
    // volume grows by that ratio.
    const double s = 0.05, H = 2 * s;
    BoundarySamplingOptions o;
    o.spacing = s;
    o.layers = 2;
    o.support = H;
    o.clip = BoundingBox(Vec3d(-1, -1, -1), Vec3d(2, 2, 2));
    const InvertedShape tank(std::make_unique<Box>(Vec3d(0, 0, 0), Vec3d(1, 1, 1)));
    const BoundaryParticles t = sampleBoundary(tank, o);
    for (const Vec3d& p : {Vec3d(0, 0, 0), Vec3d(0.5, 0, 0), Vec3d(0, 0.5, 1), Vec3d(1, 1, 1)}) {
        const std::size_t i = nearest(t, p);
        EXPECT_NEAR((t.positions[i] - p).norm(), 0, 1e-12);
        EXPECT_NEAR(t.volumes[i], s * s * s, 1e-9 * s * s * s) << p.transpose();
    }
    const Box box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
    const BoundaryParticles b = sampleBoundary(box, o);
    const std::size_t corner = nearest(b, Vec3d(0, 0, 0));
    EXPECT_GT(b.volumes[corner], 1.2 * s * s * s);
    EXPECT_NEAR(b.volumes[nearest(b, Vec3d(0.5, 0.5, 0))], s * s * s, 1e-9 * s * s * s);
}

TEST(BoundarySampler, LayersLieOnTheOffsetSurfaces) {
    const double s = 0.05, H = 2 * s;
    const HalfSpace floor(Vec3d(0, 0, 0), Vec3d(0, 0, 1));
    BoundarySamplingOptions o;
    o.spacing = s;
    o.layers = 3;
    o.support = H;
    o.clip = BoundingBox(Vec3d(-0.5, -0.5, -0.2), Vec3d(0.5, 0.5, 0.01));
    const BoundaryParticles b = sampleBoundary(floor, o);
    ASSERT_EQ(b.size(), 3u * 21u * 21u);
    const std::size_t top = nearest(b, Vec3d(0, 0, 0));
    EXPECT_EQ(b.layer[top], 0);
    EXPECT_NEAR(b.positions[top].z(), 0, 1e-12);
    const std::size_t deep = nearest(b, Vec3d(0, 0, -2 * s));
    EXPECT_EQ(b.layer[deep], 2);
    EXPECT_NEAR(b.positions[deep].z(), -2 * s, 1e-12);
}
