#include "sph/ParticleSet.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <numeric>
#include <string>
#include <vector>

namespace spindrift::sph {
namespace {

TEST(ParticleSet, AttributesByNameAndKind) {
    ParticleSet fluid("fluid");
    EXPECT_EQ(fluid.name(), "fluid");
    EXPECT_EQ(fluid.kind(), ParticleSet::Kind::fluid);
    fluid.resize(5);
    auto& rho = fluid.addScalar("rho", 1000);
    auto& U = fluid.addVector("U", Vec3(1, 2, 3));
    auto& id = fluid.addLabel("id", 7);
    fluid.addScalar("scratch", 0, false);
    EXPECT_EQ(fluid.attributeNames(),
              (std::vector<std::string>{"positions", "rho", "U", "id", "scratch"}));
    EXPECT_EQ(rho.size(), 5u);
    EXPECT_EQ(rho[4], 1000);
    EXPECT_EQ(U[2], Vec3(1, 2, 3));
    EXPECT_EQ(id[0], 7);
    EXPECT_TRUE(fluid.written("rho"));
    EXPECT_FALSE(fluid.written("scratch"));
    EXPECT_EQ(fluid.kindOf("U"), AttributeKind::vector);
    // registering again returns the same array, values kept
    rho[1] = 998;
    EXPECT_EQ(&fluid.addScalar("rho"), &rho);
    EXPECT_EQ(rho[1], 998);
    // references stay valid when more attributes are added
    for (int k = 0; k < 50; ++k) {
        fluid.addScalar("extra" + std::to_string(k));
    }
    EXPECT_EQ(&fluid.scalar("rho"), &rho);
    // growing fills each attribute with its initial value
    fluid.resize(8);
    EXPECT_EQ(fluid.scalar("rho")[7], 1000);
    EXPECT_EQ(fluid.vector("U")[7], Vec3(1, 2, 3));
    EXPECT_EQ(fluid.label("id")[7], 7);
    EXPECT_EQ(fluid.positions().size(), 8u);
    fluid.remove("scratch");
    EXPECT_FALSE(fluid.has("scratch"));
}

TEST(ParticleSet, WrongNameOrKindIsAnError) {
    ParticleSet wall("tank", ParticleSet::Kind::boundary);
    wall.addScalar("volume");
    try {
        wall.vector("volume");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "particle set 'tank': attribute 'volume': expected vector, found scalar");
    }
    try {
        wall.scalar("volumes");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "particle set 'tank': no attribute 'volumes'; it has: positions, volume");
    }
    EXPECT_THROW(wall.addLabel("volume"), Error);
    EXPECT_THROW(wall.remove("positions"), Error);
}

TEST(ParticleSet, ReorderKeepsAttributesPaired) {
    ParticleSet s;
    const int n = 1000;
    s.resize(n);
    auto& id = s.addLabel("id");
    auto& m = s.addScalar("m");
    auto& U = s.addVector("U");
    for (int i = 0; i < n; ++i) {
        s.positions().set(i, Vec3(Real(i), Real(2 * i), Real(-i)));
        id[i] = i;
        m[i] = Real(0.5) * i;
        U.set(i, Vec3(Real(i), 0, Real(1)));
    }
    std::vector<Index> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::reverse(perm.begin(), perm.begin() + 600);
    std::rotate(perm.begin() + 300, perm.begin() + 450, perm.end());
    s.reorder(perm);
    for (int i = 0; i < n; ++i) {
        const Index o = s.label("id")[i];
        EXPECT_EQ(o, perm[i]);
        EXPECT_EQ(s.positions()[i], Vec3(Real(o), Real(2 * o), Real(-o)));
        EXPECT_EQ(s.scalar("m")[i], Real(0.5) * o);
        EXPECT_EQ(s.vector("U")[i], Vec3(Real(o), 0, 1));
    }
    std::vector<Index> bad = perm;
    bad[5] = bad[6];
    EXPECT_THROW(s.reorder(bad), Error);
    bad.pop_back();
    EXPECT_THROW(s.reorder(bad), Error);
}

TEST(ParticleSet, KeepLeavesTheOthersOutAndTheAttributesPaired) {
    ParticleSet s;
    s.resize(10);
    auto& id = s.addLabel("id");
    auto& m = s.addScalar("m");
    auto& U = s.addVector("U");
    for (int i = 0; i < 10; ++i) {
        s.positions().set(i, Vec3(Real(i), 0, 0));
        id[i] = 100 + i;
        m[i] = Real(i);
        U.set(i, Vec3(0, Real(i), 0));
    }
    s.keep({0, 3, 4, 9});
    ASSERT_EQ(s.size(), 4u);
    const Index kept[] = {0, 3, 4, 9};
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(s.label("id")[k], 100 + kept[k]);
        EXPECT_EQ(s.scalar("m")[k], Real(kept[k]));
        EXPECT_EQ(s.vector("U")[k], Vec3(0, Real(kept[k]), 0));
        EXPECT_EQ(s.positions()[k], Vec3(Real(kept[k]), 0, 0));
    }
    EXPECT_THROW(s.keep({1, 1}), Error);  // not increasing
    EXPECT_THROW(s.keep({2, 7}), Error);  // past the end
    s.keep({});
    EXPECT_EQ(s.size(), 0u);
}

TEST(ParticleSet, AppendNeedsTheSameAttributes) {
    ParticleSet a("walls", ParticleSet::Kind::boundary), b("lid", ParticleSet::Kind::boundary);
    a.resize(3);
    b.resize(2);
    a.addScalar("volume", 1);
    b.addScalar("volume", 2);
    a.append(b);
    EXPECT_EQ(a.size(), 5u);
    EXPECT_EQ(a.scalar("volume"), (std::vector<Real>{1, 1, 1, 2, 2}));
    ParticleSet c("other", ParticleSet::Kind::boundary);
    c.addVector("volume");
    EXPECT_THROW(a.append(c), Error);
}

}  // namespace
}  // namespace spindrift::sph
