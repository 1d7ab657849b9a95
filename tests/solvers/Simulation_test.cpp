#include "solvers/Simulation.h"

#include "TestCase.h"
#include "common/TestDir.h"
#include "core/FieldIO.h"
#include "core/Parallel.h"
#include "core/TimeFolders.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace spindrift::solvers {
namespace {

namespace fs = std::filesystem;

// A dam break small enough to run in a fraction of a second: a 0.1 x 0.2 x 0.1 m block
// of water in the corner of a 0.3 x 0.3 x 0.1 m tank, 96 particles at 2.5 cm.
test::CaseSpec damBreak() {
    test::CaseSpec c;
    c.tankHi = Vec3d(0.3, 0.3, 0.1);
    c.fluidHi = Vec3d(0.1, 0.2, 0.1);
    c.control =
        "endTime 0.1; deltaT 1e-4; writeControl adjustableRunTime; writeInterval 0.02;"
        " writeFormat binary;";
    c.schemes =
        "kernel { type cubicSpline; } neighbourSearch { sortInterval 7; } boundary { type "
        "akinci2012; }";
    return c;
}

struct CaseRun {
    std::ostringstream out, err;
    Log log{"sphSolve", out, err};
};

int runCase(const fs::path& dir, CaseRun& r) {
    Simulation sim(dir, r.log);
    return sim.run();
}

std::string bytes(const fs::path& file) {
    return readFileBytes(file);
}

void copyInto(const fs::path& from, const fs::path& to) {
    fs::create_directories(to);
    fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

std::vector<std::string> timeNames(const fs::path& dir) {
    std::vector<std::string> names;
    for (const Instant& t : listTimeFolders(dir)) {
        names.push_back(t.name);
    }
    return names;
}

// Runs the full case in `a` and a restart from `from` in `b`; expects every field file
// of every later time to be identical.
void expectRestartEquality(const fs::path& a, const fs::path& b, const std::string& from) {
    copyInto(a / "system", b / "system");
    copyInto(a / "constant", b / "constant");
    copyInto(a / "0", b / "0");
    copyInto(a / from, b / from);
    CaseRun rb;
    ASSERT_EQ(runCase(b, rb), 0);
    int compared = 0;
    for (const std::string& t : timeNames(a)) {
        if (std::stod(t) <= std::stod(from)) {
            continue;
        }
        ASSERT_TRUE(fs::is_directory(b / t)) << t;
        for (const auto& e : fs::directory_iterator(a / t / "fluid")) {
            const fs::path rel = fs::path(t) / "fluid" / e.path().filename();
            ASSERT_EQ(bytes(a / rel), bytes(b / rel)) << rel;
            ++compared;
        }
    }
    EXPECT_GT(compared, 0);
}

// The restart cases: 0.06 s of the dam break, written every 0.02 s. One thread: CTest runs
// two tests at once on two cores, where spinning OpenMP workers of tiny loops would make
// two-thread runs many times slower (ThreadCountDoesNotChangeTheFields covers threads).
test::CaseSpec restartCase() {
    test::CaseSpec c = damBreak();
    c.control =
        "endTime 0.06; deltaT 1e-4; writeControl adjustableRunTime; writeInterval "
        "0.02; writeFormat binary;";
    return c;
}

TEST(Simulation, RestartedRunWritesTheSameFieldsBitForBit) {
    setThreadCount(1);
    spindrift::test::TestDir dir;
    const fs::path a = dir / "a", b = dir / "b";
    test::writeCase(a, restartCase());
    CaseRun ra;
    ASSERT_EQ(runCase(a, ra), 0);
    EXPECT_EQ(timeNames(a), (std::vector<std::string>{"0", "0.02", "0.04", "0.06"}));
    // From a write time: startFrom latestTime picks 0.02 in b.
    expectRestartEquality(a, b, "0.02");
}

TEST(Simulation, RestartFromAStopAtAnyTimeContinuesTheRun) {
    setThreadCount(1);
    spindrift::test::TestDir dir;
    const fs::path a = dir / "a", b = dir / "b";
    test::writeCase(a, restartCase());
    CaseRun ra;
    ASSERT_EQ(runCase(a, ra), 0);
    // b: the same case stopped by a signal after its first step, then restarted.
    copyInto(a / "system", b / "system");
    copyInto(a / "constant", b / "constant");
    copyInto(a / "0", b / "0");
    {
        CaseRun r;
        Simulation sim(b, r.log);
        Simulation::requestStop();
        ASSERT_EQ(sim.run(), 0);
    }
    const auto stopped = timeNames(b);
    ASSERT_EQ(stopped.size(), 2u);
    ASSERT_NE(stopped[1], "0.02");
    CaseRun rb;
    ASSERT_EQ(runCase(b, rb), 0);
    for (const char* t : {"0.02", "0.04", "0.06"}) {
        for (const char* f : {"positions", "U", "rho", "p", "id"}) {
            const fs::path rel = fs::path(t) / "fluid" / f;
            ASSERT_EQ(bytes(a / rel), bytes(b / rel)) << rel;
        }
    }
}

TEST(Simulation, ThreadCountDoesNotChangeTheFields) {
    // Every per-particle sum runs over its neighbour list in the list's fixed order, and no
    // reduction over particles feeds the state (the CFL speed is a maximum), so one and two
    // threads give the same bits.
    spindrift::test::TestDir dir;
    test::CaseSpec c = damBreak();
    c.control = "endTime 0.01; deltaT 1e-4; writeInterval 0.01; writeFormat binary;";
    for (int threads : {1, 2}) {
        const fs::path run = dir / std::to_string(threads);
        test::writeCase(run, c);
        setThreadCount(threads);
        CaseRun r;
        ASSERT_EQ(runCase(run, r), 0);
    }
    for (const char* f : {"positions", "U", "rho", "p", "id"}) {
        const fs::path rel = fs::path("0.01") / "fluid" / f;
        EXPECT_EQ(bytes(dir / "1" / rel), bytes(dir / "2" / rel)) << rel;
    }
}

TEST(Simulation, WritesSolverInfoAndTimeState) {
    setThreadCount(1);
    spindrift::test::TestDir dir;
    test::writeCase(dir.path(), damBreak());
    CaseRun r;
    ASSERT_EQ(runCase(dir.path(), r), 0);
    std::ifstream info(dir / "postProcessing" / "sphSolve" / "0" / "solverInfo.dat");
    std::string line;
    int rows = 0;
    double lastTime = 0;
    while (std::getline(info, line)) {
        if (line.empty() || line[0] == '#') {
            continue;
        }
        std::istringstream s(line);
        std::vector<double> v;
        double x;
        while (s >> x) {
            v.push_back(x);
        }
        ASSERT_EQ(v.size(), 14u) << line;
        EXPECT_GT(v[0], lastTime);
        EXPECT_EQ(v[2], 96);  // particles
        EXPECT_EQ(v[9], 0);   // leaked
        EXPECT_EQ(v[12], 0);  // created
        EXPECT_EQ(v[13], 0);  // removed
        lastTime = v[0];
        ++rows;
    }
    EXPECT_DOUBLE_EQ(lastTime, 0.1);
    const Dictionary time = Dictionary::read(dir / "0.1" / "uniform" / "time");
    EXPECT_DOUBLE_EQ(time.get<double>("value"), 0.1);
    EXPECT_EQ(time.get<long>("index"), rows);
    // One log line per step.
    const std::string log = r.out.str();
    int lines = 0;
    for (std::size_t p = log.find("Time = "); p != std::string::npos;
         p = log.find("Time = ", p + 1)) {
        ++lines;
    }
    EXPECT_EQ(lines, rows);
}

TEST(Simulation, DamBreakRunsToItsEndTime) {
    setThreadCount(1);
    spindrift::test::TestDir dir;
    test::CaseSpec c = damBreak();
    c.control = "endTime 0.6; deltaT 1e-4; writeInterval 0.3; writeFormat binary;";
    test::writeCase(dir.path(), c);
    CaseRun r;
    ASSERT_EQ(runCase(dir.path(), r), 0);
    ASSERT_TRUE(fs::is_directory(dir / "0.6" / "fluid"));
    const auto x = readVectorField<double>(dir / "0.6" / "fluid" / "positions");
    ASSERT_EQ(x.size(), 96u);
    double front = 0;
    for (const Vec3d& p : x) {
        // Inside the tank's walls (their surface layers lie on the box faces).
        ASSERT_TRUE(p.x() > 0 && p.x() < 0.3 && p.y() > 0 && p.y() < 0.3 && p.z() > 0 &&
                    p.z() < 0.1)
            << p.transpose();
        front = std::max(front, p.x());
    }
    // The water has run across the floor: a column of height 0.2 m collapses and its
    // front travels at about sqrt(2 g H) = 2 m/s (Martin and Moyce 1952), reaching the
    // far wall within 0.15 s; by 0.6 s water lies against it.
    EXPECT_GT(front, 0.25);
}

TEST(Simulation, BlowUpStopsWithTheParticleAndTheStepAndWritesNothing) {
    setThreadCount(1);
    spindrift::test::TestDir dir;
    test::CaseSpec c = damBreak();
    // A blow-up limit any falling particle exceeds within a few steps.
    c.solution += "\nmaxSpeed 0.01;";
    test::writeCase(dir.path(), c);
    CaseRun r;
    Simulation sim(dir.path(), r.log);
    try {
        sim.run();
        FAIL() << "no blow-up";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("step "), std::string::npos) << m;
        EXPECT_NE(m.find("fluid particle"), std::string::npos) << m;
        EXPECT_NE(m.find("(id "), std::string::npos) << m;
        EXPECT_NE(m.find("last written time is intact"), std::string::npos) << m;
    }
    EXPECT_EQ(timeNames(dir.path()), std::vector<std::string>{"0"});
}

TEST(Simulation, BadInputIsAnErrorBeforeAnythingIsWritten) {
    spindrift::test::TestDir dir;
    test::CaseSpec c = damBreak();
    c.solution =
        "pressureSolver { type SESPH; equationOfState { type tait; soundSpeed 20; } }\n"
        "timeStep { cfl 0.4; maxDeltaTT 2e-3; }";
    test::writeCase(dir.path(), c);
    CaseRun r;
    try {
        Simulation sim(dir.path(), r.log);
        FAIL() << "accepted a misspelt key";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("sphSolution:"), std::string::npos) << m;
        EXPECT_NE(m.find("maxDeltaTT"), std::string::npos) << m;
        EXPECT_NE(m.find("maxDeltaT'"), std::string::npos) << m;
    }
    c.solution = "pressureSolver { type SPH; }";
    test::writeCase(dir.path(), c);
    try {
        Simulation sim(dir.path(), r.log);
        FAIL() << "accepted an unknown solver";
    } catch (const Error& e) {
        // The message lists every registered solver after "valid:".
        const std::string what = e.what();
        const auto valid = what.find("valid: ");
        ASSERT_NE(valid, std::string::npos) << what;
        EXPECT_NE(what.find("SESPH", valid), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(dir / "postProcessing"));
    EXPECT_EQ(timeNames(dir.path()), std::vector<std::string>{"0"});
}

TEST(Simulation, PurgeWriteKeepsTheNewestTimes) {
    setThreadCount(1);
    spindrift::test::TestDir dir;
    test::CaseSpec c = damBreak();
    c.control += " purgeWrite 2;";
    test::writeCase(dir.path(), c);
    CaseRun r;
    ASSERT_EQ(runCase(dir.path(), r), 0);
    EXPECT_EQ(timeNames(dir.path()), (std::vector<std::string>{"0", "0.08", "0.1"}));
}

TEST(Simulation, AsciiFieldsAndAFixedStep) {
    setThreadCount(1);
    spindrift::test::TestDir dir;
    test::CaseSpec c = damBreak();
    c.control =
        "endTime 0.01; deltaT 5e-4; writeControl timeStep; writeInterval 10; "
        "writeFormat ascii; writePrecision 9;";
    c.solution += "\ntimeStep { type fixed; }";
    c.solution =
        "pressureSolver { type SESPH; equationOfState { type tait; soundSpeed 20; } }\n"
        "timeStep { type fixed; }";
    test::writeCase(dir.path(), c);
    CaseRun r;
    ASSERT_EQ(runCase(dir.path(), r), 0);
    EXPECT_EQ(timeNames(dir.path()), (std::vector<std::string>{"0", "0.005", "0.01"}));
    const std::string u = bytes(dir / "0.01" / "fluid" / "U");
    EXPECT_NE(u.find("ascii;"), std::string::npos);
    EXPECT_EQ(u.find("binary;"), std::string::npos);
}

}  // namespace
}  // namespace spindrift::solvers
