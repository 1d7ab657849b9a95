#include "solvers/StateEquationSolver.h"

#include "HydrostaticSlabs.h"
#include "TankBuilder.h"
#include "core/Parallel.h"
#include "solvers/FluidSystem.h"
#include "solvers/TimeStepControl.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace spindrift::solvers {
namespace {

constexpr double kG = 9.81;
constexpr double kRho0 = 1000;

// A column of water at rest in a closed box, run for 1 s with SESPH: a square tank of side
// W, the fluid filling it to height Hf. Sound speed c = 20 m/s, about 8 times the free-fall
// speed sqrt(2 g Hf) of the column, as weakly compressible SPH needs; nu = 0.05 m^2/s in
// the fluid and against the walls damps the acoustic ringing of the released column.
struct RestingColumn {
    static constexpr double d = 0.025;
    static constexpr double W = 0.25;
    static constexpr double Hf = 0.3;
    static constexpr double c = 20;
    static constexpr double nu = 0.05;

    std::unique_ptr<FluidSystem> system;
    std::size_t initialCount = 0;
    double initialMass = 0;
    std::vector<double> meanPressure;  // by id, over the last 0.5 s
    std::vector<double> meanHeight;    // by id
    std::vector<double> meanX, meanZ;  // by id
    double maxSpeedLate = 0;           // over the last 0.1 s
    DensityError finalError;
    long leaks = 0;
    int steps = 0;

    explicit RestingColumn(bool splitting) {
        // One thread: ctest runs two test binaries at once on two cores, and spinning
        // OpenMP workers would then fight over them.
        setThreadCount(1);
        test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(W, Hf + 0.1, W), d);
        const Real H = static_cast<Real>(2 * d);
        FluidSettings s;
        s.restDensity = kRho0;
        s.mass = kRho0 * d * d * d;
        s.spacing = d;
        s.gravity = Vec3d(0, -kG, 0);
        s.nu = nu;
        system = std::make_unique<FluidSystem>(tank.fluid(Vec3d(0, 0, 0), Vec3d(W, Hf, W)),
                                               tank.walls(H), sph::CubicSplineKernel(H),
                                               sph::NeighbourSearchSettings{}, s);
        initialCount = system->fluid().size();
        initialMass = static_cast<double>(system->mass()) * static_cast<double>(initialCount);
        StateEquationSolver solver(
            std::make_unique<TaitEquationOfState>(kRho0, kRho0 * c * c / 7, 7, true), splitting,
            0.4);
        TimeStepControl control;
        control.setMaxDeltaT(2e-3);
        meanPressure.assign(initialCount, 0);
        meanHeight.assign(initialCount, 0);
        meanX.assign(initialCount, 0);
        meanZ.assign(initialCount, 0);
        int samples = 0;
        double t = 0, dt = 1e-4;
        while (t < 1.0) {
            dt = control.next(dt, system->maxSpeed(), d, nu, solver.maxDeltaT(*system)).deltaT;
            const PressureStats st = solver.step(*system, static_cast<Real>(dt));
            t += dt;
            ++steps;
            leaks += system->countLeaks();
            if (t > 0.5) {
                const auto& id = system->fluid().label("id");
                const auto& p = system->fluid().scalar("p");
                const auto& x = system->fluid().positions();
                for (std::size_t i = 0; i < id.size(); ++i) {
                    meanPressure[id[i]] += p[i];
                    meanHeight[id[i]] += x[i].y();
                    meanX[id[i]] += x[i].x();
                    meanZ[id[i]] += x[i].z();
                }
                ++samples;
            }
            if (t > 0.9) {
                maxSpeedLate = std::max(maxSpeedLate, double(system->maxSpeed()));
            }
            finalError = {st.avgDensityError, st.maxDensityError};
        }
        for (std::size_t i = 0; i < initialCount; ++i) {
            meanPressure[i] /= samples;
            meanHeight[i] /= samples;
            meanX[i] /= samples;
            meanZ[i] /= samples;
        }
    }
};

// The checks of a column at rest; each test below runs one column (CTest runs every test
// in a process of its own, so one simulation serves all the checks of a test).
void staysAtRest(const RestingColumn* column_) {
    // Released uncompressed, the column rings acoustically: linear acoustics gives a
    // standing wave of speed amplitude g Hf / c (the free top falls at g until the
    // compression wave from the floor reaches it after Hf / c). The viscosity damps the
    // fundamental mode (k = pi / 2Hf) at least as exp(-nu k^2 t) = 0.25 after 1 s; a
    // faster particle than that is energy the solver made up.
    using C = RestingColumn;
    const double k = 3.14159265 / (2 * C::Hf);
    const double bound = kG * C::Hf / C::c * std::exp(-C::nu * k * k * 1.0);
    EXPECT_LT(column_->maxSpeedLate, bound);
}

void densityErrorIsTheHydrostaticCompression(const RestingColumn* column_) {
    // Tait at rest: rho / rho0 - 1 = p / (rho0 c^2) = g D / c^2 at depth D, so the mean
    // over the column is g Hf / (2 c^2) and the largest, at the floor, g Hf / c^2. The
    // mean is allowed 25% for the lattice and the free-surface layer; the maximum 50%
    // more for the tank's edges and corners, where the first layer settles closer to the
    // walls.
    using C = RestingColumn;
    const double mean = 100 * kG * C::Hf / (2 * C::c * C::c);
    EXPECT_NEAR(column_->finalError.average, mean, 0.25 * mean);
    EXPECT_LT(column_->finalError.maximum, 1.5 * 2 * mean);
}

void hydrostaticPressureInTheBulk(const RestingColumn* column_) {
    // Time-averaged over the last 0.5 s (about 25 periods 4 Hf / c of the acoustic mode)
    // and over each slab of the bulk, the pressure is the weight of the fluid above within
    // 5% (HydrostaticSlabs.h).
    using C = RestingColumn;
    const int slabs = test::forHydrostaticSlabs(
        column_->meanX, column_->meanHeight, column_->meanZ, C::W, C::d, kRho0, kG,
        [&](std::size_t l, const std::vector<std::pair<std::size_t, double>>& ids) {
            double sum = 0, ref = 0;
            for (const auto& [k, hydrostatic] : ids) {
                sum += column_->meanPressure[k];
                ref += hydrostatic;
            }
            EXPECT_NEAR(sum / ref, 1.0, 0.05) << "slab " << l << " from the top";
        });
    EXPECT_GE(slabs, 2);
}

void noParticleLeavesTheTank(const RestingColumn* column_) {
    using C = RestingColumn;
    EXPECT_EQ(column_->leaks, 0);
    const auto& x = column_->system->fluid().positions();
    for (std::size_t i = 0; i < x.size(); ++i) {
        const Vec3 p = x[i];
        // The walls' surface layers lie on the faces of the box [0, W] x [0, Hf + 0.1] x
        // [0, W]: every fluid particle stays strictly inside.
        ASSERT_TRUE(p.x() > 0 && p.x() < C::W && p.y() > 0 && p.y() < C::Hf + 0.1 && p.z() > 0 &&
                    p.z() < C::W)
            << i << ": " << p.transpose();
    }
}

void massAndCountAreConserved(const RestingColumn* column_) {
    const auto& f = column_->system->fluid();
    ASSERT_EQ(f.size(), column_->initialCount);
    std::vector<Index> ids(f.label("id").begin(), f.label("id").end());
    std::sort(ids.begin(), ids.end());
    for (std::size_t i = 0; i < ids.size(); ++i) {
        ASSERT_EQ(ids[i], static_cast<Index>(i));
    }
    EXPECT_DOUBLE_EQ(static_cast<double>(column_->system->mass()) * static_cast<double>(f.size()),
                     column_->initialMass);
}

void checkColumn(const RestingColumn& column) {
    {
        SCOPED_TRACE("stays at rest");
        staysAtRest(&column);
    }
    {
        SCOPED_TRACE("density error is the hydrostatic compression");
        densityErrorIsTheHydrostaticCompression(&column);
    }
    {
        SCOPED_TRACE("hydrostatic pressure in the bulk");
        hydrostaticPressureInTheBulk(&column);
    }
    {
        SCOPED_TRACE("no particle leaves the tank");
        noParticleLeavesTheTank(&column);
    }
    {
        SCOPED_TRACE("mass and count are conserved");
        massAndCountAreConserved(&column);
    }
}

TEST(ColumnAtRest, Algorithm1) {
    const RestingColumn column(false);
    checkColumn(column);
}

TEST(ColumnAtRest, Algorithm2Splitting) {
    const RestingColumn column(true);
    checkColumn(column);
}

TEST(StateEquationSolver, PenaltyWallsHoldAFallingBlock) {
    // A block dropped from 5 cm onto walls of the Lennard-Jones scheme (the survey's
    // section 4 baseline): the repulsion, with D = 5 g Hf (Monaghan 1994), stops every
    // particle before it reaches the wall particles.
    setThreadCount(1);
    const double d = 0.025;
    test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(0.2, 0.3, 0.2), d);
    FluidSettings s;
    s.mass = kRho0 * d * d * d;
    s.spacing = d;
    s.nu = 0.01;
    s.boundary = BoundaryHandling::penalty;
    const Real H = static_cast<Real>(2 * d);
    FluidSystem sys(tank.fluid(Vec3d(0, 0.05, 0), Vec3d(0.2, 0.15, 0.2)), tank.walls(H),
                    sph::CubicSplineKernel(H), {}, s);
    StateEquationSolver solver(
        std::make_unique<TaitEquationOfState>(kRho0, kRho0 * 400 / 7.0, 7, true), false, 0.4);
    double t = 0;
    long leaks = 0;
    while (t < 0.3) {
        const double dt = std::min(2e-3, solver.maxDeltaT(sys));
        solver.step(sys, static_cast<Real>(dt));
        t += dt;
        leaks += sys.countLeaks();
    }
    EXPECT_EQ(leaks, 0);
    const auto& x = sys.fluid().positions();
    for (std::size_t i = 0; i < x.size(); ++i) {
        ASSERT_GT(x[i].y(), 0) << i;
    }
}

TEST(StateEquationSolver, ReadsEquationsOfState) {
    const Dictionary tait = Dictionary::parse("type tait; soundSpeed 20; gamma 7;");
    auto a = StateEquationSolver::readEquationOfState(tait, 1000);
    EXPECT_NEAR(a->soundSpeed(), 20, 1e-4);
    EXPECT_EQ(a->type(), "tait");
    const Dictionary lin = Dictionary::parse("type linear; k 400;");
    EXPECT_NEAR(StateEquationSolver::readEquationOfState(lin, 1000)->soundSpeed(), 20, 1e-4);
    const Dictionary ratio = Dictionary::parse("type linearRatio; soundSpeed 15;");
    EXPECT_NEAR(StateEquationSolver::readEquationOfState(ratio, 1000)->soundSpeed(), 15, 1e-4);
    const Dictionary both = Dictionary::parse("type tait; k 1e5; soundSpeed 10;");
    EXPECT_THROW(StateEquationSolver::readEquationOfState(both, 1000), Error);
    const Dictionary none = Dictionary::parse("type tait;");
    EXPECT_THROW(StateEquationSolver::readEquationOfState(none, 1000), Error);
    const Dictionary bad = Dictionary::parse("type taitt; k 1;", "sphSolution");
    try {
        StateEquationSolver::readEquationOfState(bad, 1000);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("taitt"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("tait"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace spindrift::solvers
