#include "core/Progress.h"

#include "core/Parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

namespace spindrift {
namespace {

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        out.push_back(line);
    }
    return out;
}

TEST(Progress, LogModeWritesALineEveryTenPercent) {
    std::ostringstream out;
    double now = 0.0;
    {
        Progress p("sphSurface", 100, out, false, [&] { return now; });
        for (int i = 0; i < 100; ++i) {
            now += 0.1;
            p.advance();
        }
    }
    const auto l = lines(out.str());
    ASSERT_EQ(l.size(), 10u) << out.str();
    EXPECT_EQ(l[0], "sphSurface: 10% (10/100), 1.0 s elapsed, ETA 9.0 s");
    EXPECT_EQ(l[4], "sphSurface: 50% (50/100), 5.0 s elapsed, ETA 5.0 s");
    EXPECT_EQ(l[9], "sphSurface: 100% (100/100), 10.0 s elapsed");
}

TEST(Progress, AnErrorThatEndsTheLoopClaimsNo100Percent) {
    // sphSurface printed "100% (1/1)" just before the error that stopped its first time.
    std::ostringstream log, bar;
    double now = 0.0;
    try {
        Progress quiet("sphSurface", 4, log, false, [&] { return now; });
        Progress drawn("sphSurface", 4, bar, true, [&] { return now; });
        now += 1.0;
        quiet.advance();
        drawn.advance();
        throw std::runtime_error("cubeSize: too small");
    } catch (const std::runtime_error&) {
    }
    EXPECT_EQ(log.str(), "sphSurface: 20% (1/4), 1.0 s elapsed, ETA 3.0 s\n");
    EXPECT_EQ(bar.str().find("100%"), std::string::npos) << bar.str();
    EXPECT_EQ(bar.str().back(), '\n');  // the error line starts a line of its own
}

TEST(Progress, EtaExtrapolatesTheRateSoFar) {
    std::ostringstream out;
    double now = 0.0;
    Progress p("job", 8, out, false, [&] { return now; });
    now = 10.0;
    p.advance(2);  // a quarter done in 10 s: 30 s to go
    EXPECT_EQ(lines(out.str()).back(), "job: 20% (2/8), 10.0 s elapsed, ETA 30.0 s");
}

TEST(Progress, TerminalModeRedrawsInPlaceAtMostTenTimesASecond) {
    std::ostringstream out;
    double now = 0.0;
    {
        Progress p("sphSolve", 1000, out, true, [&] { return now; });
        for (int i = 0; i < 500; ++i) {
            p.advance();  // the clock stands still: one draw only
        }
        now = 1.0;
        p.advance();
    }
    const std::string text = out.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 3) << text;  // two draws and finish
    EXPECT_EQ(text.back(), '\n');
    EXPECT_NE(text.find("sphSolve [##########          ]  50%  501/1000  1.0 s  ETA 1.0 s"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("[####################] 100%  1000/1000"), std::string::npos) << text;
}

TEST(Progress, CountsFromWorkerThreads) {
    std::ostringstream out;
    Progress p("parallel", 10000, out, false);
    parallelFor(0, 10000, [&](std::int64_t) { p.advance(); });
    EXPECT_EQ(p.done(), 10000);
    p.finish();
    // Reports race for the lock, so a decile may be passed over, never repeated.
    const auto l = lines(out.str());
    EXPECT_GE(l.size(), 1u);
    EXPECT_LE(l.size(), 10u) << out.str();
    int last = 0;
    for (const std::string& line : l) {
        const int percent = std::stoi(line.substr(line.find(' ') + 1));
        EXPECT_GT(percent, last) << out.str();
        last = percent;
    }
    EXPECT_EQ(l.back().rfind("parallel: 100% (10000/10000)", 0), 0u);
}

TEST(Progress, FormatSeconds) {
    EXPECT_EQ(Progress::formatSeconds(3.14), "3.1 s");
    EXPECT_EQ(Progress::formatSeconds(125), "2 min 05 s");
    EXPECT_EQ(Progress::formatSeconds(3720), "1 h 02 min");
    EXPECT_EQ(Progress::formatSeconds(-1), "?");
}

}  // namespace
}  // namespace spindrift
