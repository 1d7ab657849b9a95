#include "core/FluidProperties.h"

#include <gtest/gtest.h>

namespace spindrift {
namespace {

TEST(FluidProperties, PhasesInOrder) {
    const Dictionary d = Dictionary::parse(
        "phases (water oil); water { rho0 1000; nu 1e-6; } oil { rho0 1000; nu "
        "[0 2 -1 0 0 0 0] 5e-5; }");
    FluidProperties p(d);
    d.reportUnused();
    ASSERT_EQ(p.phases().size(), 2u);
    EXPECT_EQ(p.phase(1).name, "oil");
    EXPECT_DOUBLE_EQ(p.phase(1).nu, 5e-5);
    EXPECT_DOUBLE_EQ(p.restDensity(), 1000);
    EXPECT_THROW(p.phase(2), Error);
}

// sphFoam's one density: phases of different rho0 name the key of the second.
TEST(FluidProperties, OneRestDensityOfPhasesThatDifferNamesFileLineAndKey) {
    const Dictionary d = Dictionary::parse(
        "phases (water oil);\nwater { rho0 1000; nu 1e-6; }\noil { rho0 800; nu 1e-5; }",
        "constant/fluidProperties");
    const FluidProperties p(d);
    try {
        p.restDensity();
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(),
                     "constant/fluidProperties:3: oil/rho0: phases 'water' and 'oil' differ in "
                     "rho0 (1000 and 800), and this needs the one rest density of the fluid: "
                     "expected 1000, found 800");
    }
}

TEST(FluidProperties, SinglePhaseAtTheTopLevel) {
    const Dictionary d = Dictionary::parse("rho0 998; nu 1e-3;");
    FluidProperties p(d);
    ASSERT_EQ(p.phases().size(), 1u);
    EXPECT_EQ(p.phase(0).name, "fluid");
    EXPECT_DOUBLE_EQ(p.restDensity(), 998);
}

TEST(FluidProperties, Errors) {
    EXPECT_THROW(FluidProperties(Dictionary::parse("phases (water);")), Error);
    EXPECT_THROW(FluidProperties(Dictionary::parse("rho0 -1;")), Error);
    const FluidProperties two(Dictionary::parse("phases (a b); a { rho0 1000; } b { rho0 800; }"));
    EXPECT_THROW(two.restDensity(), Error);
}

}  // namespace
}  // namespace spindrift
