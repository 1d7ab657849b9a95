// What every pressure solver of the registry must do, whichever it is: the checks run for
// each keyword pressureSolvers() holds at run time, so a solver added to Register.cpp is
// tested here without touching this file.

#include "HydrostaticSlabs.h"
#include "TankBuilder.h"
#include "TestCase.h"
#include "common/TestDir.h"
#include "core/FieldIO.h"
#include "core/Log.h"
#include "core/Parallel.h"
#include "core/TimeFolders.h"
#include "solvers/FluidSystem.h"
#include "solvers/PressureSolver.h"
#include "solvers/Simulation.h"
#include "solvers/TimeStepControl.h"
#include "sph/ParticleSetIO.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace spindrift::solvers {
namespace {

namespace fs = std::filesystem;

constexpr double kG = 9.81;
constexpr double kRho0 = 1000;

// The settings each solver is run with: its defaults (the point of the test), and for
// SESPH, which has no default equation of state, Tait's with c = 20 m/s (8 times the
// free-fall speed of the column, as weakly compressible SPH needs).
std::string solverEntry(const std::string& name) {
    std::string s = "type " + name + ";";
    if (name == "SESPH") {
        s += " equationOfState { type tait; soundSpeed 20; }";
    }
    return s;
}

Dictionary solverDict(const std::string& name) {
    return Dictionary::parse("pressureSolver { " + solverEntry(name) + " }", "<conformance>")
        .subDict("pressureSolver");
}

// A column of water W x Hf x W at rest in a closed box, released on the lattice.
struct RestingColumn {
    static constexpr double d = 0.025;
    static constexpr double W = 0.2;
    // m: 16 layers, so that two slabs of the bulk lie two supports from floor and surface.
    static constexpr double Hf = 0.4;
    static constexpr double T = 1.0;  // s simulated
    // m^2/s: damps SESPH's acoustic ringing (its fundamental mode decays as exp(-nu (pi /
    // 2 Hf)^2 t), to 0.68 by the averaging window) and the incompressible solvers'
    // step-to-step pressure noise (with 0.01 their layer means scatter by 5-10%).
    static constexpr double nu = 0.05;
    static constexpr double sesphC = 20;
    static constexpr double maxDeltaT = 5e-3;  // s

    std::unique_ptr<FluidSystem> system;
    std::vector<double> meanPressure, meanHeight;  // by id
    std::vector<double> meanX, meanZ;              // by id
    double maxSpeedLate = 0;                       // m/s, over the last 0.1 s
    double maxCompression = 0;   // largest max(rho / rho0 - 1, 0) over the last 0.5 s
    double largestPressure = 0;  // Pa, over the run
    int steps = 0;

    explicit RestingColumn(const std::string& solverName) {
        setThreadCount(1);
        test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(W, Hf + 0.1, W), d);
        const Real H = static_cast<Real>(2 * d);
        FluidSettings s;
        s.restDensity = kRho0;
        s.mass = kRho0 * d * d * d;
        s.spacing = d;
        s.gravity = Vec3d(0, -kG, 0);
        s.nu = nu;
        // Walls as sphSample makes them (geometry::boundaryVolumes): s^3 on the faces and
        // the tank's inner edges, so the lattice column starts at rest density.
        sph::ParticleSet walls = tank.walls(H);
        system = std::make_unique<FluidSystem>(tank.fluid(Vec3d(0, 0, 0), Vec3d(W, Hf, W)),
                                               std::move(walls), sph::CubicSplineKernel(H),
                                               sph::NeighbourSearchSettings{}, s);
        const Dictionary dict = solverDict(solverName);
        const auto solver = pressureSolvers().create(dict, *system);
        const std::size_t n = system->fluid().size();
        meanPressure.assign(n, 0);
        meanHeight.assign(n, 0);
        meanX.assign(n, 0);
        meanZ.assign(n, 0);
        TimeStepControl control;
        control.setMaxDeltaT(maxDeltaT);
        int samples = 0;
        double t = 0, dt = 1e-4;
        while (t < T) {
            dt = control.next(dt, system->maxSpeed(), d, nu, solver->maxDeltaT(*system)).deltaT;
            const PressureStats st = solver->step(*system, static_cast<Real>(dt));
            control.recordIterations(st.iterations);
            t += dt;
            ++steps;
            const auto& f = system->fluid();
            const auto& p = f.scalar("p");
            largestPressure =
                std::max(largestPressure, double(*std::max_element(p.begin(), p.end())));
            if (t > T / 2) {
                const auto& id = f.label("id");
                for (std::size_t i = 0; i < id.size(); ++i) {
                    meanPressure[id[i]] += p[i];
                    meanHeight[id[i]] += f.positions()[i].y();
                    meanX[id[i]] += f.positions()[i].x();
                    meanZ[id[i]] += f.positions()[i].z();
                }
                ++samples;
                maxCompression = std::max(maxCompression, st.maxDensityError / 100);
            }
            if (t > T - 0.1) {
                maxSpeedLate = std::max(maxSpeedLate, double(system->maxSpeed()));
            }
        }
        for (std::size_t i = 0; i < n; ++i) {
            meanPressure[i] /= samples;
            meanHeight[i] /= samples;
            meanX[i] /= samples;
            meanZ[i] /= samples;
        }
    }

    // The bulk and its hydrostatic pressure by the force balance (HydrostaticSlabs.h).
    template <class F>
    int forBulkSlabs(F&& f) const {
        return test::forHydrostaticSlabs(meanX, meanHeight, meanZ, W, d, kRho0, kG, f);
    }
};

class PressureSolverConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(PressureSolverConformance, ColumnAtRestStaysAtRestUnderHydrostaticPressure) {
    using C = RestingColumn;
    const RestingColumn column(GetParam());
    SCOPED_TRACE(GetParam() + ": " + std::to_string(column.steps) + " steps");

    // A particle can fall no farther than the column has shrunk, Hf times its largest
    // compression, so no particle of a column at rest may move faster than free fall
    // over that height; a faster one carries energy the solver made up. (SESPH: the
    // compression g Hf / c^2 gives sqrt(2) g Hf / c, the amplitude of its acoustic mode.)
    // The compression is taken at least at 0.1%, the default maxDensityError of the
    // iterative solvers: a direct solve (ISPH) reports none at all, and the same motion
    // should pass or fail whichever solver made it (the iterative ones report 0.2-1%).
    const double bound = std::sqrt(2 * kG * C::Hf * std::max(column.maxCompression, 1e-3));
    EXPECT_LT(column.maxSpeedLate, bound) << "largest compression " << column.maxCompression;

    // Every solver writes its pressure (PBF the one its corrections amount to). Time-averaged
    // over the last 0.5 s (10 periods of SESPH's acoustic mode) and over each slab: the
    // hydrostatic pressure within 5% in the bulk.
    ASSERT_GT(column.largestPressure, 0);
    const int slabs = column.forBulkSlabs(
        [&](std::size_t l, const std::vector<std::pair<std::size_t, double>>& ids) {
            double sum = 0, ref = 0;
            for (const auto& [k, hydrostatic] : ids) {
                sum += column.meanPressure[k];
                ref += hydrostatic;
            }
            EXPECT_NEAR(sum / ref, 1.0, 0.05) << "slab " << l << " from the top";
        });
    EXPECT_GE(slabs, 2);
}

// The small dam break of the Simulation tests, written every step.
test::CaseSpec damBreak(const std::string& solver) {
    test::CaseSpec c;
    c.tankHi = Vec3d(0.3, 0.3, 0.1);
    c.fluidHi = Vec3d(0.1, 0.2, 0.1);
    c.control =
        "endTime 0.03; deltaT 1e-3; writeControl timeStep; writeInterval 1; writeFormat "
        "binary;";
    c.solution = "pressureSolver { " + solverEntry(solver) +
                 " }\ntimeStep { type cfl; cfl 0.4; maxDeltaT 2e-3; }";
    return c;
}

struct ReportedStep {
    double time = 0;
    double avgDensityError = 0;  // %
};

std::vector<ReportedStep> readSolverInfo(const fs::path& file) {
    std::ifstream in(file);
    std::vector<ReportedStep> steps;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') {
            continue;
        }
        std::istringstream s(line);
        ReportedStep r;
        double dt = 0, particles = 0;
        s >> r.time >> dt >> particles >> r.avgDensityError;
        steps.push_back(r);
    }
    return steps;
}

// The density error of the particles in a time folder, by brute force over every pair
// (independent of the solvers' loops and neighbour lists): clamped as the suite defines
// it, and signed (free-surface deficits included), both as % of rho0.
struct Recomputed {
    double clamped = 0;
    double signedMean = 0;
};

Recomputed recompute(const std::vector<Vec3>& x,
                     const sph::ParticleSet& walls,
                     double mass,
                     const sph::CubicSplineKernel& k) {
    const auto& xb = walls.positions();
    const auto& volume = walls.scalar("volume");
    double clamped = 0, signedSum = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        double rho = 0;
        for (std::size_t j = 0; j < x.size(); ++j) {
            rho += mass * k.W((x[i] - x[j]).norm());
        }
        for (std::size_t b = 0; b < walls.size(); ++b) {
            rho += kRho0 * volume[b] * k.W((x[i] - xb[b]).norm());
        }
        clamped += std::max(rho - kRho0, 0.0) / kRho0;
        signedSum += (rho - kRho0) / kRho0;
    }
    return {100 * clamped / double(x.size()), 100 * signedSum / double(x.size())};
}

TEST_P(PressureSolverConformance, WrittenFieldsHaveTheDensityErrorTheSolverReported) {
    const std::string name = GetParam();
    setThreadCount(1);
    spindrift::test::TestDir dir;
    const test::CaseSpec spec = damBreak(name);
    test::writeCase(dir.path(), spec);
    {
        std::ostringstream out, err;
        Log log("sphSolve", out, err);
        Simulation sim(dir.path(), log);
        ASSERT_EQ(sim.run(), 0) << err.str();
    }
    const std::vector<ReportedStep> reported =
        readSolverInfo(dir / "postProcessing/sphSolve/0/solverInfo.dat");
    std::vector<Instant> times = listTimeFolders(dir.path());
    std::sort(times.begin(), times.end());
    ASSERT_GE(times.size(), 4u) << "a few steps";
    ASSERT_EQ(times.size(), reported.size() + 1) << "one folder per step, and 0";

    const sph::ParticleSet walls = sph::readParticleSet(dir / "constant/boundary/tank", "tank",
                                                        sph::ParticleSet::Kind::boundary);
    const sph::CubicSplineKernel kernel(static_cast<Real>(2 * spec.spacing));
    const double mass = kRho0 * spec.spacing * spec.spacing * spec.spacing;
    // Folder n holds the positions after step n. A solver that ends its step in the state
    // it checked (the incompressible ones) reports their error in line n; one that reports
    // the density it started from (SESPH) reports it in line n + 1. The last folder has no
    // next line, so the check stops before it.
    for (std::size_t n = 1; n + 1 < times.size(); ++n) {
        const std::vector<Vec3> x = readVectorField<Real>(dir / times[n].name / "fluid/positions");
        const Recomputed e = recompute(x, walls, mass, kernel);
        const double claimed =
            std::max(reported[n - 1].avgDensityError, reported[n].avgDensityError);
        // 2% of the value and 1e-4 % of rho0: float sums in another order, and pairs at
        // the edge of the support that a solver's lists of the step miss (W is ~0 there).
        const double slack = 0.02 * claimed + 1e-4;
        // A solver may average the signed error (the free surface's deficit counted
        // against the compression): either definition within the claim passes.
        EXPECT_TRUE(e.clamped <= claimed + slack || e.signedMean <= claimed + slack)
            << name << " at " << times[n].name << ": recomputed " << e.clamped << "% (signed "
            << e.signedMean << "%), reported " << reported[n - 1].avgDensityError << "% / next "
            << reported[n].avgDensityError << "%";
    }
}

TEST_P(PressureSolverConformance, RestartedRunWritesTheSameFieldsBitForBit) {
    // A solver's state between steps must live in the written fields (PressureSolver.h):
    // a run restarted from a written time writes the same bytes as the run that went on.
    const std::string name = GetParam();
    setThreadCount(1);
    spindrift::test::TestDir dir;
    const fs::path a = dir / "a", b = dir / "b";
    const test::CaseSpec spec = damBreak(name);
    test::writeCase(a, spec);
    const auto run = [](const fs::path& c) {
        std::ostringstream out, err;
        Log log("sphSolve", out, err);
        Simulation sim(c, log);
        return sim.run();
    };
    ASSERT_EQ(run(a), 0);
    std::vector<Instant> times = listTimeFolders(a);
    std::sort(times.begin(), times.end());
    ASSERT_GE(times.size(), 6u);
    const std::string from = times[times.size() / 2].name;
    for (const char* part : {"system", "constant", "0"}) {
        fs::create_directories(b / part);
        fs::copy(a / part, b / part, fs::copy_options::recursive);
    }
    fs::create_directories(b / from);
    fs::copy(a / from, b / from, fs::copy_options::recursive);
    ASSERT_EQ(run(b), 0);
    int compared = 0;
    for (const Instant& t : times) {
        if (t.value <= times[times.size() / 2].value) {
            continue;
        }
        for (const auto& e : fs::directory_iterator(a / t.name / "fluid")) {
            const fs::path rel = fs::path(t.name) / "fluid" / e.path().filename();
            ASSERT_EQ(readFileBytes(a / rel), readFileBytes(b / rel)) << name << ": " << rel;
            ++compared;
        }
    }
    EXPECT_GT(compared, 0);
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
    return info.param;
}

INSTANTIATE_TEST_SUITE_P(EverySolver,
                         PressureSolverConformance,
                         ::testing::ValuesIn(pressureSolvers().names()),
                         testName);

}  // namespace
}  // namespace spindrift::solvers
