#include "solvers/PredictiveCorrectiveSolver.h"

#include "TankBuilder.h"
#include "core/Error.h"
#include "core/Parallel.h"
#include "solvers/FluidSystem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace spindrift::solvers {
namespace {

constexpr double kRho0 = 1000;
constexpr double kPi = std::numbers::pi;

FluidSettings settingsFor(double d, Vec3d g = Vec3d(0, -9.81, 0)) {
    FluidSettings s;
    s.restDensity = kRho0;
    s.mass = kRho0 * d * d * d;
    s.spacing = d;
    s.gravity = g;
    s.nu = 1e-3;
    return s;
}

// A free block of n^3 lattice particles (no walls).
sph::ParticleSet block(int n, double d) {
    sph::ParticleSet f("fluid");
    f.addVector("U");
    f.resize(static_cast<std::size_t>(n * n * n));
    std::size_t q = 0;
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                f.positions().set(q++, (d * Vec3d(i, j, k)).cast<Real>());
            }
        }
    }
    return f;
}

TEST(PredictiveCorrectiveSolver, PrototypeStiffnessIsEq11OnTheLattice) {
    // Cubic spline, H = 2d, h = d: the 26 lattice neighbours at r = d, sqrt2 d, sqrt3 d have
    // |dW/dr| = (sigma / h) {1/2, (2 - sqrt2)^2 / 2, (2 - sqrt3)^2 / 2}, sigma = 3 / (2 pi h^3);
    // sum gradW = 0 by symmetry, so k dt^2 = rho0^2 / (2 m^2 sum |gradW|^2).
    for (double d : {1e-3, 0.025, 1.0}) {
        const double sigma = 3 / (2 * kPi * d * d * d);
        const double g1 = 0.5, g2 = 0.5 * std::pow(2 - std::sqrt(2.0), 2),
                     g3 = 0.5 * std::pow(2 - std::sqrt(3.0), 2);
        const double sum2 = (sigma / d) * (sigma / d) * (6 * g1 * g1 + 12 * g2 * g2 + 8 * g3 * g3);
        const double m = kRho0 * d * d * d;
        const double expected = kRho0 * kRho0 / (2 * m * m * sum2);
        const double k = PredictiveCorrectiveSolver::prototypeStiffness(
            sph::CubicSplineKernel(static_cast<Real>(2 * d)), d, m, kRho0);
        // float kernel gradients: 1e-5 relative.
        EXPECT_NEAR(k / expected, 1.0, 1e-5) << "spacing " << d;
        // k dt^2 / d^2 is scale-free.
        EXPECT_NEAR(k / (d * d), 1.17691, 1e-4) << "spacing " << d;
    }
}

TEST(PredictiveCorrectiveSolver, LocalPoissonStiffnessIsTheGreenIntegralOverTheSupport) {
    setThreadCount(1);
    const double d = 0.1;
    const Real H = static_cast<Real>(2 * d);
    FluidSystem sys(block(7, d), sph::ParticleSet("walls", sph::ParticleSet::Kind::boundary),
                    sph::CubicSplineKernel(H), {}, settingsFor(d, Vec3d::Zero()));
    PredictiveCorrectiveSolver::Settings s;
    s.stiffness = PredictiveCorrectiveSolver::Stiffness::localPoisson;
    s.minIterations = 1;
    PredictiveCorrectiveSolver solver(s, sys);
    const Real dt = 1e-3f;
    solver.step(sys, dt);
    // The centre particle (3,3,3) of the lattice at rest density: V = d^3 per neighbour,
    // G = (1/r - 1/H) / (4 pi) at r = d (6), sqrt2 d (12), sqrt3 d (8), and its own sphere
    // of radius a = (3 / (4 pi))^(1/3) d: a^2/2 - a^3 / (3H).
    const double Hd = 2 * d;
    const double a = std::cbrt(3 / (4 * kPi)) * d;
    const double sum = 6 * (1 / d - 1 / Hd) + 12 * (1 / (std::sqrt(2.0) * d) - 1 / Hd) +
                       8 * (1 / (std::sqrt(3.0) * d) - 1 / Hd);
    const double expected = d * d * d * sum / (4 * kPi) + a * a / 2 - a * a * a / (3 * Hd);
    const auto& x = sys.fluid().positions();
    double centre = -1, corner = -1;
    for (std::size_t i = 0; i < sys.fluid().size(); ++i) {
        // Positions after the step moved by less than a thousandth of a spacing.
        const Vec3d p = x[i].cast<double>() / d;
        if ((p - Vec3d(3, 3, 3)).norm() < 0.01) {
            centre = solver.stiffness()[i] * dt * dt;
        }
        if (p.norm() < 0.01) {
            corner = solver.stiffness()[i] * dt * dt;
        }
    }
    // float sums of 1/r: 1e-4 relative.
    EXPECT_NEAR(centre / expected, 1.0, 1e-4);
    // A corner of the block has 7 of the 26 neighbours (3, 3 and 1 at the three
    // distances): a smaller, local stiffness, its own sphere's part unchanged.
    const double cornerSum = 3 * (1 / d - 1 / Hd) + 3 * (1 / (std::sqrt(2.0) * d) - 1 / Hd) +
                             (1 / (std::sqrt(3.0) * d) - 1 / Hd);
    const double cornerExpected =
        d * d * d * cornerSum / (4 * kPi) + a * a / 2 - a * a * a / (3 * Hd);
    EXPECT_NEAR(corner / cornerExpected, 1.0, 1e-4);  // as above
    EXPECT_LT(corner, 0.6 * centre);
    // Against PCISPH's prototype: 0.54 (documented in the header), to two digits.
    EXPECT_NEAR(centre / solver.stiffnessTimesDt2(), 0.54, 0.005);
}

// A small dam break in a closed tank with Akinci walls.
struct DamBreak {
    static constexpr double d = 0.025;
    test::TankBuilder tank{Vec3d(0, 0, 0), Vec3d(0.3, 0.3, 0.15), d};
    FluidSystem system{tank.fluid(Vec3d(0, 0, 0), Vec3d(0.1, 0.2, 0.15)),
                       tank.walls(static_cast<Real>(2 * d)),
                       sph::CubicSplineKernel(static_cast<Real>(2 * d)),
                       {},
                       settingsFor(d)};
};

TEST(PredictiveCorrectiveSolver, StepsEndInTheStateWhoseErrorTheyReport) {
    for (auto stiffness : {PredictiveCorrectiveSolver::Stiffness::prototype,
                           PredictiveCorrectiveSolver::Stiffness::localPoisson}) {
        setThreadCount(1);
        DamBreak run;
        PredictiveCorrectiveSolver::Settings s;
        s.stiffness = stiffness;
        PredictiveCorrectiveSolver solver(s, run.system);
        SCOPED_TRACE(solver.type());
        for (int step = 0; step < 30; ++step) {
            const PressureStats st = solver.step(run.system, 2e-3f);
            ASSERT_GE(st.iterations, s.minIterations);
            if (st.iterations < s.maxIterations) {
                EXPECT_LE(st.avgDensityError, s.maxDensityError) << "step " << step;
            }
            const auto& p = run.system.fluid().scalar("p");
            EXPECT_GE(*std::min_element(p.begin(), p.end()), 0);
            // The density of the new positions with fresh lists is the one reported: the
            // step's lists miss only the pairs that entered the support during the step,
            // each adding m W(r ~ H) ~ 1e-5 rho0 (1e-3 % on average, 1e-2 % at most).
            run.system.updateNeighbours();
            std::vector<Real> rho;
            run.system.computeDensities(rho);
            const DensityError e = run.system.densityError(rho);
            EXPECT_NEAR(e.average, st.avgDensityError, 1e-3) << "step " << step;
            EXPECT_NEAR(e.maximum, st.maxDensityError, 1e-2) << "step " << step;
        }
        EXPECT_EQ(run.system.countLeaks(), 0);
    }
}

TEST(PredictiveCorrectiveSolver, AStepOutOfIterationsEndsInItsSmallestError) {
    // The prototype of a lattice 1.5 times wider than the particles' holds only its six
    // axis neighbours in the support, so its k is several times the stiffness the fluid can
    // take: the iteration overshoots and its error grows. A step cut off by maxIterations
    // must then end in the best pressure it saw, at worst the error of its first prediction
    // (the one without pressure), not in the wound-up last one.
    setThreadCount(1);
    const auto run = [](int maxIterations) {
        DamBreak damBreak;
        FluidSettings wide = settingsFor(DamBreak::d);
        wide.spacing = 1.5 * DamBreak::d;
        FluidSystem system(damBreak.system.fluid(), damBreak.system.boundary(),
                           sph::CubicSplineKernel(static_cast<Real>(2 * DamBreak::d)), {}, wide);
        PredictiveCorrectiveSolver::Settings s;
        s.minIterations = 1;
        s.maxIterations = maxIterations;
        s.maxDensityError = 1e-6;  // never reached: every step runs to maxIterations
        PredictiveCorrectiveSolver solver(s, system);
        PressureStats st;
        for (int step = 0; step < 3; ++step) {
            st = solver.step(system, 2e-3f);
        }
        return st.avgDensityError;
    };
    const double withoutPressure = run(1);
    const double cutOff = run(12);
    ASSERT_GT(withoutPressure, 0);
    EXPECT_LE(cutOff, withoutPressure);
}

TEST(PredictiveCorrectiveSolver, SameFieldsForOneAndTwoThreads) {
    std::vector<Real> fields[2];
    for (int threads : {1, 2}) {
        setThreadCount(threads);
        DamBreak run;
        PredictiveCorrectiveSolver solver(PredictiveCorrectiveSolver::Settings{}, run.system);
        for (int step = 0; step < 8; ++step) {
            solver.step(run.system, 2e-3f);
        }
        const auto& f = run.system.fluid();
        for (std::size_t i = 0; i < f.size(); ++i) {
            fields[threads - 1].push_back(f.positions()[i].y());
            fields[threads - 1].push_back(f.scalar("p")[i]);
        }
    }
    setThreadCount(1);
    EXPECT_EQ(fields[0], fields[1]);
}

TEST(PredictiveCorrectiveSolver, DeterministicErrorMatchesTheSystemsDefinition) {
    std::vector<Real> rho(10000);
    for (std::size_t i = 0; i < rho.size(); ++i) {
        rho[i] = static_cast<Real>(kRho0 * (1 + 0.01 * std::sin(0.37 * double(i))));
    }
    // max(rho - rho0, 0) of a sine is its positive half: mean 1/pi of the amplitude.
    const DensityError e = PredictiveCorrectiveSolver::densityError(rho, kRho0);
    EXPECT_NEAR(e.average, 1.0 / kPi, 0.01);  // a finite sample of the sine: 1% of it
    EXPECT_NEAR(e.maximum, 1.0, 1e-3);        // float rounding of rho
}

TEST(PredictiveCorrectiveSolver, ReadsItsDictionaryAndNamesBadEntries) {
    DamBreak run;
    const auto read = [&](const std::string& text) {
        return PredictiveCorrectiveSolver(
            Dictionary::parse("p { type PCISPH; " + text + " }", "sphSolution").subDict("p"),
            run.system, PredictiveCorrectiveSolver::Stiffness::prototype);
    };
    const auto s = read(
        "maxDensityError 0.05; errorNorm maximum; minIterations 2; "
        "maxIterations 7;");
    EXPECT_EQ(s.settings().maxDensityError, 0.05);
    EXPECT_TRUE(s.settings().maximumNorm);
    EXPECT_EQ(s.settings().minIterations, 2);
    EXPECT_EQ(s.settings().maxIterations, 7);
    EXPECT_EQ(s.type(), "PCISPH");
    try {
        read("errorNorm mean;");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("errorNorm"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("average, maximum"), std::string::npos) << e.what();
    }
    EXPECT_THROW(read("minIterations 5; maxIterations 4;"), Error);
    EXPECT_THROW(read("maxDensityError -1;"), Error);
}

}  // namespace
}  // namespace spindrift::solvers
