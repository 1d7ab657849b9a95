// The two-way bubbles (lib/models/DispersedBubbles): its phase, its drag's momentum and its
// surface test, on a lattice block.
#include "models/DispersedBubbles.h"

#include "LatticeBlock.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace spindrift::models {
namespace {

using Block = test::LatticeBlock;

DispersedBubbles bubbles(const std::string& keys = "") {
    DispersedBubbles b(Dictionary::parse("type bubbles; phase air; " + keys, "sphSchemes"));
    b.setPhases({"water", "air"});
    return b;
}

// The block with phase labels: air (1) at the given lattice points, water (0) elsewhere.
struct BubblyBlock : Block {
    explicit BubblyBlock(const std::vector<std::size_t>& air) {
        auto& phase = fluid.addLabel("phase");
        for (const std::size_t i : air) {
            phase[i] = 1;
        }
    }
    FluidView view() const {
        FluidView v = Block::view();
        v.gravity = Vec3(0, -9.81f, 0);
        return v;
    }
};

TEST(DispersedBubbles, NamesAPhaseAfterTheCarrier) {
    EXPECT_EQ(bubbles().dispersedPhase(), "air");
    DispersedBubbles unknown(Dictionary::parse("type bubbles; phase steam;", "sphSchemes"));
    EXPECT_THROW(unknown.setPhases({"water", "air"}), Error);
    DispersedBubbles carrier(Dictionary::parse("type bubbles; phase water;", "sphSchemes"));
    EXPECT_THROW(carrier.setPhases({"water", "air"}), Error);
    EXPECT_THROW(DispersedBubbles(Dictionary::parse("type bubbles; phase air; riseSpeed 0;")),
                 Error);
}

TEST(DispersedBubbles, DragPullsABubbleTowardsItsWaterAndKeepsTheMomentum) {
    BubblyBlock b({Block::at(3, 3, 3), Block::at(2, 3, 3)});
    auto& u = b.fluid.vector("U");
    u.set(Block::at(3, 3, 3), Vec3(0, 0.25f, 0));  // rising through still water
    u.set(Block::at(2, 3, 3), Vec3(0, 0.25f, 0));
    sph::VectorField a;
    a.resize(b.fluid.size());
    bubbles().addAccelerations(b.view(), b.rho, a);
    // Fully immersed, at riseSpeed through still water: the drag is |g| downward, which
    // balances the buoyancy, less the share of the one air neighbour (the drag counts the
    // water around a bubble against a full neighbourhood: a few percent).
    EXPECT_LT(a[Block::at(3, 3, 3)].y(), -0.8f * 9.81f);
    EXPECT_GT(a[Block::at(3, 3, 3)].y(), -1.0f * 9.81f);
    // Equal masses: the water's pulls sum to minus the bubbles' (float rounding only).
    EXPECT_LT(test::sumOf(a).sum.norm(), 1e-4f * a[Block::at(3, 3, 3)].norm());
    EXPECT_GT(a[Block::at(3, 4, 3)].y(), 0);  // the water above is dragged up
}

TEST(DispersedBubbles, BurstsAtTheTopSurfaceOnly) {
    // The block's top face (j = 6) is a free surface under gravity along -y; the bottom
    // face (j = 0) lies on nothing either, but has the whole block above it.
    const BubblyBlock b({Block::at(3, 6, 3), Block::at(3, 3, 3), Block::at(3, 0, 3)});
    std::vector<unsigned char> remove(b.fluid.size(), 0);
    EXPECT_EQ(bubbles().markRemovals(b.view(), b.rho, remove), 1u);
    EXPECT_EQ(remove[Block::at(3, 6, 3)], 1);
    EXPECT_EQ(remove[Block::at(3, 3, 3)], 0);
    EXPECT_EQ(remove[Block::at(3, 0, 3)], 0);
    std::vector<unsigned char> none(b.fluid.size(), 0);
    EXPECT_EQ(bubbles("burst no;").markRemovals(b.view(), b.rho, none), 0u);
    // Without gravity there is no up: a bubble bursts only with little fluid all round (a
    // face particle has well over half a full neighbourhood).
    FluidView weightless = b.view();
    weightless.gravity = Vec3::Zero();
    EXPECT_EQ(bubbles().markRemovals(weightless, b.rho, none), 0u);
}

}  // namespace
}  // namespace spindrift::models
