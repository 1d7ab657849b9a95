#include "models/ParticleSink.h"

#include <gtest/gtest.h>

#include <vector>

namespace spindrift::models {
namespace {

sph::VectorField points(const std::vector<Vec3>& xs) {
    sph::VectorField f(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) {
        f.set(i, xs[i]);
    }
    return f;
}

TEST(ParticleSink, BoxTakesWhatIsInsideOrWithSideOutsideWhatIsNot) {
    const sph::VectorField x = points({{0.5f, 0.5f, 0.5f}, {2, 0, 0}, {0.9f, 0.1f, 0.99f}});
    auto inside = particleSinks().create(
        Dictionary::parse("type box; min (0 0 0); max (1 1 1);", "sphSolution"));
    std::vector<unsigned char> remove(3, 0);
    EXPECT_EQ(inside->mark(0, x, remove), 2U);
    EXPECT_EQ(remove, (std::vector<unsigned char>{1, 0, 1}));

    auto outside = particleSinks().create(
        Dictionary::parse("type box; min (0 0 0); max (1 1 1); side outside;", "sphSolution"));
    std::vector<unsigned char> none(3, 0);
    EXPECT_EQ(outside->mark(0, x, none), 1U);
    EXPECT_EQ(none, (std::vector<unsigned char>{0, 1, 0}));
    // A particle another sink marked is not counted twice.
    EXPECT_EQ(outside->mark(0, x, remove), 1U);
    EXPECT_EQ(inside->mark(0, x, remove), 0U);
}

TEST(ParticleSink, SphereAndItsTimeWindow) {
    const sph::VectorField x = points({{0, 0, 0}, {0.3f, 0, 0}});
    auto s = particleSinks().create(Dictionary::parse(
        "type sphere; centre (0 0 0); radius 0.2; start 1; end 2;", "sphSolution"));
    std::vector<unsigned char> remove(2, 0);
    EXPECT_EQ(s->mark(0.5, x, remove), 0U);
    EXPECT_EQ(s->mark(1.5, x, remove), 1U);
    EXPECT_EQ(remove, (std::vector<unsigned char>{1, 0}));
}

}  // namespace
}  // namespace spindrift::models
