#include "whitewater/FoamSettings.h"

#include "core/Dictionary.h"

#include <gtest/gtest.h>

#include <string>

namespace spindrift::whitewater {
namespace {

// The annotated example reads, every key known, with the values it documents.
TEST(FoamSettings, ReadsTheAnnotatedExample) {
    const Dictionary d = Dictionary::read(std::string(SPINDRIFT_SOURCE_DIR) + "/etc/foamDict");
    const FoamSettings s = FoamSettings::read(d);
    EXPECT_NO_THROW(d.reportUnused());
    EXPECT_EQ(s.trappedAir.min, 5);
    EXPECT_EQ(s.trappedAir.max, 20);
    EXPECT_EQ(s.trappedAir.k, 4000);
    EXPECT_EQ(s.waveCrest.k, 50000);
    EXPECT_FLOAT_EQ(s.minCosine, 0.6f);
    EXPECT_EQ(s.kineticEnergy.max, 50);
    EXPECT_EQ(s.lifetimeMin, 2);
    EXPECT_EQ(s.lifetimeMax, 5);
    EXPECT_EQ(s.sprayNeighbours, 6);
    EXPECT_EQ(s.bubbleNeighbours, 20);
    EXPECT_TRUE(s.bounded);
    EXPECT_EQ(s.domainMax, Vec3(2, 3, 0.75f));
    EXPECT_EQ(s.budgetPolicy, BudgetPolicy::shortestLifetime);
}

std::string errorOf(const std::string& text) {
    try {
        const Dictionary d = Dictionary::parse(text, "foamDict");
        FoamSettings::read(d);
        d.reportUnused();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(FoamSettings, BadValuesAreOneLineErrors) {
    EXPECT_EQ(errorOf("trappedAir { min 5; max 2; }"),
              "foamDict:1: trappedAir/max: expected a number > min (5), found 2");
    EXPECT_EQ(errorOf("bubble { drag 2; }"),
              "foamDict:1: bubble/drag: expected k_d in [0, 1] (the bubble velocity relaxes "
              "toward the fluid by k_d per step), found number 2");
    EXPECT_NE(errorOf("domain { min (0 0 0); max (1 1 1); outside bounce; }")
                  .find("domain/outside: unknown 'bounce'; valid: clamp, kill"),
              std::string::npos);
    EXPECT_NE(errorOf("subSteps 0;").find("subSteps: expected an integer in [1, 10000]"),
              std::string::npos);
    EXPECT_NE(errorOf("lifetime (5 2);").find("lifetime: expected (min max)"), std::string::npos);
    EXPECT_NE(errorOf("trappedAir { mx 3; }").find("'mx' is not a key of trappedAir"),
              std::string::npos);
}

}  // namespace
}  // namespace spindrift::whitewater
