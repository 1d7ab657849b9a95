#include "solvers/ParticleSources.h"

#include "solvers/FluidSystem.h"
#include "sph/CubicSplineKernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

namespace spindrift::solvers {
namespace {

constexpr double kSpacing = 0.01;
constexpr double kRho0 = 1000;

// A 10^3 block of fluid at the lattice points (i, j, k) spacings, x, y, z in [0, 0.09].
std::unique_ptr<FluidSystem> block() {
    sph::ParticleSet fluid("fluid");
    fluid.addVector("U");
    fluid.resize(1000);
    int q = 0;
    for (int k = 0; k < 10; ++k) {
        for (int j = 0; j < 10; ++j) {
            for (int i = 0; i < 10; ++i, ++q) {
                fluid.positions().set(q, (kSpacing * Vec3d(i, j, k)).cast<Real>());
            }
        }
    }
    FluidSettings s;
    s.restDensity = kRho0;
    s.mass = kRho0 * kSpacing * kSpacing * kSpacing;
    s.spacing = kSpacing;
    return std::make_unique<FluidSystem>(std::move(fluid), sph::ParticleSet("walls"),
                                         sph::CubicSplineKernel(Real(2 * kSpacing)),
                                         sph::NeighbourSearchSettings{}, s);
}

FluidProperties water() {
    FluidProperties p;
    Phase w;
    w.name = "water";
    w.rho0 = kRho0;
    p.addPhase(w);
    return p;
}

ParticleSources sources(const std::string& text) {
    return ParticleSources(Dictionary::parse(text, "sphSolution"), kSpacing, water());
}

std::vector<Index> ids(const FluidSystem& s) {
    return s.fluid().label("id");
}

TEST(ParticleSources, EmitsIntoFreeSpaceWithFreshIds) {
    auto system = block();
    ParticleSources src = sources(
        "emitters { jet { type disc; centre (0.045 0.2 0.045); direction (0 1 0); radius 0.02; "
        "speed 1; } }");
    src.restore("/nonexistent", 0, ids(*system));
    // 13 columns at 1 m/s: 1300 a second, 13 by 0.01 s.
    const auto change = src.apply(0.01, *system);
    EXPECT_EQ(change.created, 13U);
    EXPECT_EQ(change.blocked, 0U);
    ASSERT_EQ(system->size(), 1013);
    const auto& id = system->fluid().label("id");
    std::set<Index> unique(id.begin(), id.end());
    EXPECT_EQ(unique.size(), 1013U);
    EXPECT_EQ(*unique.rbegin(), 1012);
    // The new particles move with the jet and start at the rest density.
    EXPECT_NEAR(system->fluid().vector("U")[1005].y(), 1, 1e-6);
    EXPECT_FLOAT_EQ(system->fluid().scalar("rho")[1005], float(kRho0));
}

TEST(ParticleSources, AJetIntoHeldSpaceIsBlocked) {
    auto system = block();
    // The opening inside the block, its columns on the block's lattice lines: every
    // place is within half a spacing of a fluid particle, so held.
    ParticleSources src = sources(
        "emitters { jet { type disc; centre (0.04 0.04 0.04); direction (0 1 0); "
        "radius 0.02; speed 1; } }");
    src.restore("/nonexistent", 0, ids(*system));
    const auto change = src.apply(0.02, *system);
    EXPECT_EQ(change.created, 0U);
    EXPECT_EQ(change.blocked, 26U);
    EXPECT_EQ(system->size(), 1000);
}

TEST(ParticleSources, SinksRemoveAndIdsAreNeverReused) {
    auto system = block();
    // The sink takes the top layer (y = 0.09), the largest ids among them.
    ParticleSources src = sources(
        "sinks { top { type box; min (-1 0.085 -1); max (1 1 1); } } "
        "emitters { jet { type disc; centre (0.045 0.3 0.045); direction (0 1 0); "
        "radius 0.004; speed 1; start 0.05; } }");
    src.restore("/nonexistent", 0, ids(*system));
    auto change = src.apply(0.01, *system);
    EXPECT_EQ(change.removed, 100U);
    EXPECT_EQ(system->size(), 900);

    // Saved and restored (a restart): the next id is still past the removed ones.
    const auto dir = std::filesystem::temp_directory_path() / "ParticleSources_test";
    std::filesystem::create_directories(dir / "uniform");
    src.write(dir / "uniform" / "particles");
    ParticleSources again = sources(
        "sinks { top { type box; min (-1 0.085 -1); max (1 1 1); } } "
        "emitters { jet { type disc; centre (0.045 0.3 0.045); direction (0 1 0); "
        "radius 0.004; speed 1; start 0.05; } }");
    again.restore(dir, 0.01, ids(*system));
    EXPECT_EQ(again.removedTotal(), 100);
    change = again.apply(0.06, *system);  // one column at 100 a second for 0.01 s: 1
    EXPECT_EQ(change.created, 1U);
    EXPECT_EQ(system->fluid().label("id").back(), 1000);
    std::filesystem::remove_all(dir);
}

TEST(ParticleSources, AnUnknownPhaseNamesTheKey) {
    try {
        sources(
            "emitters { jet { type disc; centre (0 0 0); direction (0 1 0); radius 0.01; "
            "speed 1; phase oil; } }");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("emitters/jet/phase: expected a phase of "
                                             "constant/fluidProperties (water), found 'oil'"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace spindrift::solvers
