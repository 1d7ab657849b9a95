#include "solvers/FluidSystem.h"

#include "TankBuilder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace spindrift::solvers {
namespace {

constexpr double kRho0 = 1000;

// A block of n^3 fluid particles on a cubic lattice of spacing d, no walls, no gravity:
// the operators of the FluidSystem on a particle at its centre, far from any free surface.
struct LatticeBlock {
    double d = 0.1;
    int n = 9;
    std::unique_ptr<FluidSystem> system;
    Index centre = -1;

    /// `supportPerSpacing`: H / d (2: the usual h = d).
    explicit LatticeBlock(double nu = 0, double supportPerSpacing = 2) {
        sph::ParticleSet fluid("fluid");
        fluid.addVector("U");
        fluid.resize(static_cast<std::size_t>(n * n * n));
        int q = 0;
        for (int k = 0; k < n; ++k) {
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i, ++q) {
                    fluid.positions().set(q, (d * Vec3d(i, j, k)).cast<Real>());
                }
            }
        }
        FluidSettings s;
        s.restDensity = kRho0;
        s.mass = kRho0 * d * d * d;
        s.spacing = d;
        s.gravity = Vec3d::Zero();
        s.nu = nu;
        system = std::make_unique<FluidSystem>(
            std::move(fluid), sph::ParticleSet("walls"),
            sph::CubicSplineKernel(static_cast<Real>(supportPerSpacing * d)),
            sph::NeighbourSearchSettings{}, s);
        system->updateNeighbours();
        const Vec3 mid = (d * Vec3d::Constant((n - 1) / 2.0)).cast<Real>();
        const auto& x = system->fluid().positions();
        for (std::size_t i = 0; i < system->fluid().size(); ++i) {
            if ((x[i] - mid).norm() < 1e-4) {
                centre = static_cast<Index>(i);
            }
        }
    }
};

TEST(FluidSystem, InteriorDensityIsTheRestDensity) {
    LatticeBlock block;
    ASSERT_GE(block.centre, 0);
    std::vector<Real> rho;
    block.system->computeDensities(rho);
    // The cubic spline's lattice sum at h = d reproduces its integral 1 to 5e-4 (the
    // terms 1/pi + 6 W(d) + 12 W(sqrt2 d) + 8 W(sqrt3 d) add to 0.99946).
    EXPECT_NEAR(rho[block.centre], kRho0, 1e-3 * kRho0);
}

TEST(FluidSystem, ViscosityIsTheLaplacianOfTheVelocity) {
    const double nu = 0.01;
    // h = 2d: the sum is a lattice quadrature of a fourth moment of the kernel, which at
    // h = d (two shells of neighbours) is 30% off; at h = 2d the quadrature converges.
    LatticeBlock block(nu, 4);
    auto& u = block.system->fluid().vector("U");
    const auto& x = block.system->fluid().positions();
    // u = (y^2, 0, 0): nu Laplacian u = (2 nu, 0, 0).
    for (std::size_t i = 0; i < u.size(); ++i) {
        u.set(i, Vec3(x[i].y() * x[i].y(), 0, 0));
    }
    std::vector<Real> rho(u.size(), static_cast<Real>(kRho0));
    sph::VectorField a;
    block.system->computeNonPressureAccelerations(rho, a);
    const Vec3 ac = a[static_cast<std::size_t>(block.centre)];
    // Eq. (8) with the 2(d+2) factor is exact for quadratic fields in the continuum
    // (10 nu times the moment integral 1/5); 5% for the lattice quadrature at h = 2d.
    EXPECT_NEAR(ac.x(), 2 * nu, 0.05 * 2 * nu);
    EXPECT_NEAR(ac.y(), 0, 1e-6);
    EXPECT_NEAR(ac.z(), 0, 1e-6);
}

TEST(FluidSystem, ViscosityVanishesForRigidMotion) {
    LatticeBlock block(0.01);
    auto& u = block.system->fluid().vector("U");
    const auto& x = block.system->fluid().positions();
    const Vec3 omega(0.3, -0.2, 0.5);
    const Vec3 v0(1, 2, 3);
    for (std::size_t i = 0; i < u.size(); ++i) {
        u.set(i, v0 + omega.cross(x[i]));
    }
    std::vector<Real> rho(u.size(), static_cast<Real>(kRho0));
    sph::VectorField a;
    block.system->computeNonPressureAccelerations(rho, a);
    for (std::size_t i = 0; i < u.size(); ++i) {
        // (v_ij . x_ij) = ((omega x x_ij) . x_ij) = 0 for every pair: only rounding of
        // float products (|v| ~ 3 m/s, |x| ~ 0.1 m) is left.
        ASSERT_LT(a[i].norm(), 1e-5) << i;
    }
}

TEST(FluidSystem, PressureForceBalancesAHydrostaticGradient) {
    const double g = 9.81;
    LatticeBlock block;
    const auto& x = block.system->fluid().positions();
    const std::size_t n = x.size();
    std::vector<Real> p(n), rho(n, static_cast<Real>(kRho0));
    for (std::size_t i = 0; i < n; ++i) {
        p[i] = static_cast<Real>(kRho0 * g * (1.0 - x[i].y()));
    }
    sph::VectorField a(n);
    block.system->addPressureAccelerations(p, rho, a);
    const Vec3 ac = a[static_cast<std::size_t>(block.centre)];
    // -grad p / rho = (0, g, 0). The symmetric form reproduces a linear field's gradient
    // up to the lattice sum -V sum y_ij^2 F(r_ij), which equals 1 to the quadrature error
    // of the kernel's second moment at h = d.
    EXPECT_NEAR(ac.y(), g, 0.05 * g);
    EXPECT_NEAR(ac.x(), 0, 1e-3 * g);
    EXPECT_NEAR(ac.z(), 0, 1e-3 * g);
}

TEST(FluidSystem, PressureForcesConserveMomentum) {
    LatticeBlock block;
    const std::size_t n = block.system->fluid().size();
    std::vector<Real> p(n), rho(n);
    for (std::size_t i = 0; i < n; ++i) {
        // Any pressures and densities: the pair terms are antisymmetric.
        p[i] = static_cast<Real>(1000 + 37 * (i % 11));
        rho[i] = static_cast<Real>(kRho0 + (i % 7));
    }
    sph::VectorField a(n);
    block.system->addPressureAccelerations(p, rho, a);
    Vec3d total = Vec3d::Zero();
    double scale = 0;
    for (std::size_t i = 0; i < n; ++i) {
        total += a[i].cast<double>();
        scale += a[i].cast<double>().norm();
    }
    // Equal masses: sum_i a_i = 0 up to float rounding of each term (~1e-7 relative).
    EXPECT_LT(total.norm(), 1e-5 * scale);
}

TEST(FluidSystem, WallsCompleteTheDensityNextToAWall) {
    const double d = 0.05;
    test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(0.5, 0.5, 0.5), d);
    FluidSettings s;
    s.restDensity = kRho0;
    s.mass = kRho0 * d * d * d;
    s.spacing = d;
    const Real H = static_cast<Real>(2 * d);
    FluidSystem sys(tank.fluid(Vec3d(0, 0, 0), Vec3d(1, 1, 1)), tank.walls(H),
                    sph::CubicSplineKernel(H), {}, s);
    sys.updateNeighbours();
    std::vector<Real> rho;
    sys.computeDensities(rho);
    const auto& x = sys.fluid().positions();
    int checked = 0;
    for (std::size_t i = 0; i < rho.size(); ++i) {
        const Vec3d p = x[i].cast<double>();
        // Next to the floor only (y = d), away from the side walls.
        if (std::abs(p.y() - d) < 1e-6 && p.x() > 2.5 * d && p.x() < 0.5 - 2.5 * d &&
            p.z() > 2.5 * d && p.z() < 0.5 - 2.5 * d) {
            // The wall's surface layer stands for a lattice cell each (sphSample's volumes,
            // geometry::boundaryVolumes), so the wall adds the 0.15 of the kernel sum the
            // fluid lacks: rest density, within the lattice sum's 0.2% (Akinci's plain
            // 1 / sum_k W_bk made this layer 2.6% too dense).
            EXPECT_NEAR(rho[i] / kRho0, 1.0, 0.002) << p.transpose();
            ++checked;
        }
    }
    EXPECT_GT(checked, 0);
}

TEST(FluidSystem, PenaltyWallsRepelWithTheLennardJonesForce) {
    const double d = 0.05;
    test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(0.5, 0.5, 0.5), d);
    FluidSettings s;
    s.mass = kRho0 * d * d * d;
    s.spacing = d;
    s.gravity = Vec3d::Zero();
    s.boundary = BoundaryHandling::penalty;
    s.penaltyD = 10;
    const Real H = static_cast<Real>(2 * d);
    sph::ParticleSet fluid("fluid");
    fluid.addVector("U");
    fluid.resize(1);
    // 0.6 r0 above the floor's surface layer, between four floor particles' columns.
    const Vec3 x(0.26f, 0.03f, 0.24f);
    fluid.positions().set(0, x);
    sph::ParticleSet walls = tank.walls(H);
    Vec3d expected = Vec3d::Zero();
    for (std::size_t b = 0; b < walls.size(); ++b) {
        const Vec3d r = (x - walls.positions()[b]).cast<double>();
        if (r.norm() < d) {
            expected +=
                10 * (std::pow(d / r.norm(), 12) - std::pow(d / r.norm(), 4)) / r.squaredNorm() * r;
        }
    }
    FluidSystem sys(std::move(fluid), std::move(walls), sph::CubicSplineKernel(H), {}, s);
    sys.updateNeighbours();
    std::vector<Real> rho;
    sys.computeDensities(rho);
    // The walls add nothing to the density of a penalty scheme: one lone particle has
    // its own m W(0) only.
    EXPECT_NEAR(rho[0], s.mass * std::visit([](const auto& k) { return k.W0(); }, sys.kernel()),
                1e-3);
    sph::VectorField a;
    sys.computeNonPressureAccelerations(rho, a);
    ASSERT_GT(expected.y(), 0);
    // Float evaluation of the same sum: relative 1e-5.
    EXPECT_NEAR(a[0].y(), expected.y(), 1e-5 * expected.norm());
    EXPECT_NEAR(a[0].x(), expected.x(), 1e-5 * expected.norm());
}

TEST(FluidSystem, LeaksAreParticlesBehindAWall) {
    const double d = 0.05;
    test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(0.5, 0.5, 0.5), d);
    FluidSettings s;
    s.mass = kRho0 * d * d * d;
    s.spacing = d;
    const Real H = static_cast<Real>(2 * d);
    sph::ParticleSet fluid = tank.fluid(Vec3d(0.2, 0.2, 0.2), Vec3d(0.3, 0.3, 0.3));
    // Three particles put into the walls: in the floor's second layer, behind the side
    // wall's surface layer, and just inside the tank (not a leak).
    const std::size_t n = fluid.size();
    fluid.resize(n + 3);
    fluid.positions().set(n, Vec3(0.25f, -0.04f, 0.25f));
    fluid.positions().set(n + 1, Vec3(-0.01f, 0.25f, 0.25f));
    fluid.positions().set(n + 2, Vec3(0.25f, 0.02f, 0.25f));
    FluidSystem sys(std::move(fluid), tank.walls(H), sph::CubicSplineKernel(H), {}, s);
    sys.updateNeighbours();
    EXPECT_EQ(sys.countLeaks(), 2);
    EXPECT_EQ(sys.countLeaks(), 2);
    EXPECT_EQ(sys.leakedEver(), 2);
}

TEST(FluidSystem, FindsTheFirstBlownUpParticle) {
    LatticeBlock block;
    auto& u = block.system->fluid().vector("U");
    auto& x = block.system->fluid().positions();
    u.set(40, Vec3(0, 500, 0));
    x.set(70, Vec3(0, std::nanf(""), 0));
    const BlowUp b = block.system->findBlowUp(100);
    EXPECT_EQ(b.index, 40);
    EXPECT_NE(b.what.find("speed"), std::string::npos) << b.what;
    u.set(40, Vec3::Zero());
    const BlowUp nan = block.system->findBlowUp(100);
    EXPECT_EQ(nan.index, 70);
    EXPECT_EQ(nan.id, block.system->fluid().label("id")[70]);
    EXPECT_NE(nan.what.find("not finite"), std::string::npos) << nan.what;
    x.set(70, Vec3::Zero());
    EXPECT_EQ(block.system->findBlowUp(100).index, -1);
}

TEST(FluidSystem, MovingWallsFollowTheirMotion) {
    const double d = 0.05;
    test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(0.3, 0.3, 0.3), d);
    FluidSettings s;
    s.mass = kRho0 * d * d * d;
    s.spacing = d;
    const Real H = static_cast<Real>(2 * d);
    sph::ParticleSet walls = tank.walls(H);
    walls.addLabel("body", 0, false);
    const std::vector<Vec3> before = [&] {
        std::vector<Vec3> v;
        for (std::size_t b = 0; b < walls.size(); ++b)
            v.push_back(walls.positions()[b]);
        return v;
    }();
    const Dictionary m = Dictionary::parse("type constantVelocity; velocity (0.5 0 0);");
    FluidSystem sys(tank.fluid(Vec3d(0.1, 0.1, 0.1), Vec3d(0.2, 0.2, 0.2)), std::move(walls),
                    sph::CubicSplineKernel(H), {}, s, {Motion::fromDict(m)});
    ASSERT_TRUE(sys.hasMovingBoundaries());
    sys.placeBoundaries(0.2);
    // Every particle moved by 0.1 m in x (the set was reordered: compare sorted sums).
    double sumBefore = 0, sumAfter = 0;
    for (const Vec3& p : before)
        sumBefore += p.x();
    const auto& x = sys.boundary().positions();
    const auto& u = sys.boundary().vector("U");
    for (std::size_t b = 0; b < x.size(); ++b) {
        sumAfter += x[b].x();
        ASSERT_FLOAT_EQ(u[b].x(), 0.5f);
    }
    EXPECT_NEAR((sumAfter - sumBefore) / static_cast<double>(before.size()), 0.1, 1e-5);
}

}  // namespace
}  // namespace spindrift::solvers
