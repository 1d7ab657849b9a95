#include "models/ParticleEmitter.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace spindrift::models {
namespace {

constexpr double kSpacing = 0.01;

ParticleEmitter emitter(const std::string& keys) {
    return ParticleEmitter("nozzle", Dictionary::parse(keys, "sphSolution"), kSpacing);
}

TEST(ParticleEmitter, DiscColumnsAreTheLatticePointsWithinItsRadius) {
    // Radius 2 spacings: the centre, 4 at one spacing, 4 at sqrt(2), 4 at two: 13.
    EXPECT_EQ(
        emitter("type disc; centre (0 0 0); direction (0 1 0); radius 0.02; speed 1;").columns(),
        13U);
    // Below one spacing: the centre alone.
    EXPECT_EQ(
        emitter("type disc; centre (0 0 0); direction (0 1 0); radius 0.004; speed 1;").columns(),
        1U);
    // A box of 5 x 3 spacings.
    EXPECT_EQ(emitter("type box; centre (0 0 0); direction (1 0 0); width 0.05; height 0.03; "
                      "speed 1;")
                  .columns(),
              15U);
}

TEST(ParticleEmitter, EmitsRateTimesTimeWithinHalfAParticle) {
    ParticleEmitter e =
        emitter("type disc; centre (0 0 0); direction (0 0 1); radius 0.02; speed 1.5; start 0.1;");
    EXPECT_DOUBLE_EQ(e.rate(), 13 * 1.5 / kSpacing);
    std::vector<ParticleEmitter::Particle> out;
    double t = 0;
    for (int step = 0; step < 400; ++step) {
        t += 0.00137 * (1 + 0.5 * std::sin(step));  // uneven steps
        e.takeDue(t, out);
        const double expected = t < 0.1 ? 0 : e.rate() * (t - 0.1);
        ASSERT_LE(std::abs(double(out.size()) - expected), 0.5) << "t = " << t;
        ASSERT_EQ(e.taken(), static_cast<std::int64_t>(out.size()));
    }
}

TEST(ParticleEmitter, LeavesTheColumnsASpacingApartAtTheJetsSpeed) {
    ParticleEmitter e =
        emitter("type disc; centre (0.1 0.2 0.3); direction (0 2 0); radius 0.02; speed 2;");
    std::vector<ParticleEmitter::Particle> out;
    const double t = 0.05;  // 10 spacings of jet, all taken at once
    e.takeDue(t, out);
    ASSERT_EQ(out.size(), 13U * 10U);
    // By column (x, z): the y of its particles are a spacing apart, the first within a
    // spacing of the opening, all moving at (0 2 0).
    std::map<std::pair<long, long>, std::vector<double>> columns;
    for (const auto& p : out) {
        EXPECT_NEAR((p.u - Vec3d(0, 2, 0)).norm(), 0, 1e-12);
        columns[{std::lround((p.x.x() - 0.1) / kSpacing), std::lround((p.x.z() - 0.3) / kSpacing)}]
            .push_back(p.x.y());
    }
    ASSERT_EQ(columns.size(), 13U);
    for (auto& [column, ys] : columns) {
        std::sort(ys.begin(), ys.end());
        ASSERT_EQ(ys.size(), 10U);
        EXPECT_GE(ys.front(), 0.2);
        EXPECT_LT(ys.front(), 0.2 + kSpacing);
        for (std::size_t k = 1; k < ys.size(); ++k) {
            EXPECT_NEAR(ys[k] - ys[k - 1], kSpacing, 1e-9);
        }
    }
}

TEST(ParticleEmitter, RateGivesTheSpeedThroughItsLatticeArea) {
    // 15 columns of 1e-4 m^2: 1.5e-3 m^2; 3e-3 m^3/s is 2 m/s.
    const ParticleEmitter e =
        emitter("type box; centre (0 0 0); direction (1 0 0); width 0.05; height 0.03; rate 3e-3;");
    EXPECT_NEAR(e.speed(), 2, 1e-12);
    EXPECT_NEAR(e.rate() * kSpacing * kSpacing * kSpacing, 3e-3, 1e-15);
}

TEST(ParticleEmitter, StopsAtItsEndAndAfterARestartContinues) {
    ParticleEmitter e =
        emitter("type disc; centre (0 0 0); direction (0 1 0); radius 0.004; speed 1; end 0.1;");
    std::vector<ParticleEmitter::Particle> out;
    e.takeDue(1.0, out);
    EXPECT_EQ(out.size(), 10U);  // 100 particles a second for 0.1 s
    EXPECT_FALSE(e.activeAfter(0.1));
    EXPECT_TRUE(e.activeAfter(0.05));

    // A restart restores what was taken; one new to the run starts at its time.
    ParticleEmitter again = emitter(
        "type disc; centre (0 0 0); direction (0 1 0); radius 0.004; "
        "speed 1;");
    again.restore(5, 4, 1);
    out.clear();
    again.takeDue(0.08, out);
    EXPECT_EQ(out.size(), 3U);
    ParticleEmitter late = emitter(
        "type disc; centre (0 0 0); direction (0 1 0); radius 0.004; "
        "speed 1;");
    late.skipUntil(0.5);
    out.clear();
    late.takeDue(0.52, out);
    EXPECT_EQ(out.size(), 2U);
}

TEST(ParticleEmitter, BadInputNamesTheKey) {
    const auto message = [](const std::string& keys) {
        try {
            emitter(keys);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("type disc; centre (0 0 0); direction (0 1 0); radius 0.02;")
                  .find("expected one of speed (m/s) or rate (m^3/s), found neither"),
              std::string::npos);
    EXPECT_NE(message("type disc; centre (0 0 0); direction (0 0 0); radius 0.02; speed 1;")
                  .find("direction"),
              std::string::npos);
    EXPECT_NE(message("type disc; centre (0 0 0); direction (0 1 0); radius 0.02; speed -1;")
                  .find("speed"),
              std::string::npos);
    EXPECT_NE(message("type cone; centre (0 0 0); direction (0 1 0); speed 1;")
                  .find("unknown 'cone'; valid: box, disc"),
              std::string::npos);
}

}  // namespace
}  // namespace spindrift::models
