#include "solvers/RunControl.h"

#include "common/TestDir.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

namespace spindrift::solvers {
namespace {

ControlSettings settings(const std::string& text) {
    const Dictionary d = Dictionary::parse(text, "controlDict");
    ControlSettings s = ControlSettings::read(d);
    d.reportUnused();
    return s;
}

// Runs the loop with a constant proposed step; returns the names of the written times.
std::vector<std::string> run(RunControl& rc, double proposed, int maxSteps = 100000) {
    std::vector<std::string> written;
    for (int n = 0; rc.running() && n < maxSteps; ++n) {
        rc.advance(rc.adjustDeltaT(proposed));
        if (rc.writeTime()) {
            written.push_back(rc.timeName());
        }
    }
    return written;
}

TEST(RunControl, AdjustableRunTimeHitsWriteTimesExactly) {
    RunControl rc(
        settings("endTime 0.05; deltaT 1e-3; writeControl adjustableRunTime; "
                 "writeInterval 0.01;"));
    rc.start(0, 0);
    const auto written = run(rc, 0.003);
    EXPECT_EQ(written, (std::vector<std::string>{"0.01", "0.02", "0.03", "0.04", "0.05"}));
    EXPECT_EQ(rc.value(), 0.05);
    // 0.01 / 0.003 = 3.33: four equal steps of 0.0025 per interval.
    EXPECT_EQ(rc.index(), 20);
}

TEST(RunControl, RunTimeWritesAfterCrossing) {
    RunControl rc(settings("endTime 0.02; deltaT 1e-3; writeControl runTime; writeInterval 0.01;"));
    rc.start(0, 0);
    const auto written = run(rc, 0.003);
    // Steps end at 0.003 0.006 0.009 0.012 (crosses 0.01) ... 0.018, then 0.02 (end).
    EXPECT_EQ(written, (std::vector<std::string>{"0.012", "0.02"}));
}

TEST(RunControl, TimeStepWritesEveryNSteps) {
    RunControl rc(settings("endTime 1; deltaT 0.1; writeControl timeStep; writeInterval 3;"));
    rc.start(0, 0);
    const auto written = run(rc, 0.1);
    EXPECT_EQ(written, (std::vector<std::string>{"0.3", "0.6", "0.9", "1"}));
}

TEST(RunControl, WriteTimesAreMultiplesFromZeroAfterARestart) {
    RunControl rc(settings("endTime 0.03; deltaT 1e-3; writeInterval 0.01;"));
    rc.start(0.013, 7);  // as after a writeNow at 0.013
    EXPECT_DOUBLE_EQ(rc.nextWriteTime(), 0.02);
    const auto written = run(rc, 0.004);
    EXPECT_EQ(written, (std::vector<std::string>{"0.02", "0.03"}));
}

TEST(RunControl, StopAtVariants) {
    RunControl next(settings("endTime 1; deltaT 1e-3; writeInterval 0.1; stopAt nextWrite;"));
    next.start(0.05, 0);
    EXPECT_EQ(run(next, 0.01), (std::vector<std::string>{"0.1"}));
    EXPECT_FALSE(next.running());

    RunControl now(settings("endTime 1; deltaT 1e-3; writeInterval 0.1; stopAt writeNow;"));
    now.start(0, 0);
    EXPECT_EQ(run(now, 0.01), (std::vector<std::string>{"0.01"}));

    RunControl noWrite(settings("endTime 1; deltaT 1e-3; writeInterval 0.1; stopAt noWriteNow;"));
    noWrite.start(0, 0);
    EXPECT_TRUE(run(noWrite, 0.01).empty());
    EXPECT_EQ(noWrite.index(), 1);
}

TEST(RunControl, SignalStopWritesTheCurrentTime) {
    RunControl rc(settings("endTime 1; deltaT 1e-3; writeInterval 0.1;"));
    rc.start(0, 0);
    rc.advance(rc.adjustDeltaT(0.004));
    rc.requestStop(true);
    ASSERT_TRUE(rc.running());
    rc.advance(rc.adjustDeltaT(0.004));
    EXPECT_TRUE(rc.writeTime());
    EXPECT_FALSE(rc.running());
    EXPECT_EQ(rc.timeName(), "0.008");
}

TEST(RunControl, PurgeWriteKeepsTheNewest) {
    RunControl rc(settings("endTime 1; deltaT 1e-3; writeInterval 0.1; purgeWrite 2;"));
    EXPECT_TRUE(rc.recordWrite("0.1").empty());
    EXPECT_TRUE(rc.recordWrite("0.2").empty());
    EXPECT_EQ(rc.recordWrite("0.3"), (std::vector<std::string>{"0.1"}));
    EXPECT_EQ(rc.recordWrite("0.4"), (std::vector<std::string>{"0.2"}));
}

TEST(RunControl, StartFrom) {
    const std::vector<std::string> names{"0", "0.1", "0.2"};
    const std::vector<double> values{0, 0.1, 0.2};
    EXPECT_EQ(RunControl(settings("endTime 1; deltaT 1; writeInterval 1; startFrom firstTime;"))
                  .selectStartTime(names, values),
              "0");
    EXPECT_EQ(RunControl(settings("endTime 1; deltaT 1; writeInterval 1;"))
                  .selectStartTime(names, values),
              "0.2");
    EXPECT_EQ(RunControl(settings("endTime 1; deltaT 1; writeInterval 1; startFrom startTime; "
                                  "startTime 0.1;"))
                  .selectStartTime(names, values),
              "0.1");
    EXPECT_THROW(RunControl(settings("endTime 1; deltaT 1; writeInterval 1; startFrom "
                                     "startTime; startTime 0.15;"))
                     .selectStartTime(names, values),
                 Error);
}

TEST(RunControl, BadEntriesAreErrorsWithFileLineAndKey) {
    try {
        settings("endTime 1;\ndeltaT 1e-3;\nwriteInterval 0.1;\nstopAt never;\n");
        FAIL();
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("controlDict:4"), std::string::npos) << m;
        EXPECT_NE(m.find("stopAt"), std::string::npos) << m;
        EXPECT_NE(m.find("never"), std::string::npos) << m;
        EXPECT_NE(m.find("valid: endTime, nextWrite, noWriteNow, writeNow"), std::string::npos)
            << m;
    }
    EXPECT_THROW(settings("endTime 1; deltaT -1; writeInterval 0.1;"), Error);
    EXPECT_THROW(settings("endTime 1; deltaT 1; writeControl timeStep; writeInterval 2.5;"), Error);
    EXPECT_THROW(settings("endTime 1; deltaT 1; writeInterval 1; writeFormat hdf5;"), Error);
    EXPECT_THROW(settings("endTime 1; deltaT 1; writeInterval 1; endTimes 2;"), Error);
}

TEST(RunControl, RereadsAModifiedControlDict) {
    test::TestDir dir;
    std::filesystem::create_directories(dir / "system");
    const auto file = dir / "system" / "controlDict";
    { std::ofstream(file) << "endTime 1; deltaT 1e-3; writeInterval 0.1;\n"; }
    const Case run(dir.path());
    RunControl rc(run);
    rc.start(0, 0);
    EXPECT_FALSE(rc.reReadIfModified());
    { std::ofstream(file) << "endTime 0.5; deltaT 1e-3; writeInterval 0.1; stopAt writeNow;\n"; }
    // Make the change visible even on a file system with coarse time stamps.
    std::filesystem::last_write_time(
        file, std::filesystem::last_write_time(file) + std::chrono::seconds(2));
    EXPECT_TRUE(rc.reReadIfModified());
    EXPECT_DOUBLE_EQ(rc.settings().endTime, 0.5);
    rc.advance(rc.adjustDeltaT(0.01));
    EXPECT_TRUE(rc.writeTime());
    EXPECT_FALSE(rc.running());
}

TEST(RunControl, ReReadIsOffWhenNotModifiable) {
    test::TestDir dir;
    std::filesystem::create_directories(dir / "system");
    const auto file = dir / "system" / "controlDict";
    {
        std::ofstream(file)
            << "endTime 1; deltaT 1e-3; writeInterval 0.1; runTimeModifiable false;\n";
    }
    const Case run(dir.path());
    RunControl rc(run);
    { std::ofstream(file) << "endTime 2; deltaT 1e-3; writeInterval 0.1;\n"; }
    std::filesystem::last_write_time(
        file, std::filesystem::last_write_time(file) + std::chrono::seconds(2));
    EXPECT_FALSE(rc.reReadIfModified());
    EXPECT_DOUBLE_EQ(rc.settings().endTime, 1);
}

}  // namespace
}  // namespace spindrift::solvers
