#include "solvers/EquationOfState.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace spindrift::solvers {
namespace {

// Float arithmetic: a few ulps of relative error on p ~ k.
constexpr double kRel = 1e-5;

TEST(EquationOfState, TaitMatchesFormula) {
    const TaitEquationOfState eos(1000, 1e5, 7, false);
    for (double rho : {950.0, 1000.0, 1003.0, 1010.0, 1100.0}) {
        const double expected = 1e5 * (std::pow(rho / 1000.0, 7.0) - 1.0);
        EXPECT_NEAR(eos.pressure(static_cast<Real>(rho)), expected,
                    kRel * 1e5 + kRel * std::abs(expected))
            << rho;
    }
    EXPECT_EQ(eos.pressure(1000), 0);
}

TEST(EquationOfState, TaitNonIntegerExponentUsesPow) {
    const TaitEquationOfState eos(1000, 2e4, 7.5, false);
    const double expected = 2e4 * (std::pow(1.01, 7.5) - 1.0);
    EXPECT_NEAR(eos.pressure(1010), expected, kRel * 2e4);
}

TEST(EquationOfState, LinearLaws) {
    const LinearEquationOfState lin(1000, 50, false);
    EXPECT_NEAR(lin.pressure(1010), 50 * 10, kRel * 500);
    const LinearEquationOfState ratio(1000, 2e5, false, LinearEquationOfState::Form::ratio);
    EXPECT_NEAR(ratio.pressure(1010), 2e5 * 0.01, kRel * 2e5);
    // k(rho/rho0 - 1) is Tait with gamma 1.
    const TaitEquationOfState tait1(1000, 2e5, 1, false);
    EXPECT_NEAR(ratio.pressure(1023), tait1.pressure(1023), kRel * 2e5);
}

TEST(EquationOfState, ClampingRemovesTension) {
    const TaitEquationOfState clamped(1000, 1e5, 7, true);
    const TaitEquationOfState free(1000, 1e5, 7, false);
    EXPECT_EQ(clamped.pressure(990), 0);
    EXPECT_LT(free.pressure(990), 0);
    EXPECT_EQ(clamped.pressure(1010), free.pressure(1010));
    const LinearEquationOfState lin(1000, 50, true);
    EXPECT_EQ(lin.pressure(999), 0);
}

TEST(EquationOfState, SoundSpeedIsSqrtOfDpDrhoAtRest) {
    const TaitEquationOfState tait(1000, 1e5, 7, false);
    const LinearEquationOfState lin(1000, 400, false);
    const LinearEquationOfState ratio(1000, 4e5, false, LinearEquationOfState::Form::ratio);
    for (const EquationOfState* eos :
         std::initializer_list<const EquationOfState*>{&tait, &lin, &ratio}) {
        // Central difference of p at rho0 with a 0.1 kg/m^3 step: truncation O(step^2)
        // and float rounding of p (~1e-7 k) over the step give about 1e-3 relative.
        const double dpdrho = (eos->pressure(1000.1f) - eos->pressure(999.9f)) / 0.2;
        EXPECT_NEAR(eos->soundSpeed(), std::sqrt(dpdrho), 2e-3 * eos->soundSpeed()) << eos->type();
    }
}

TEST(EquationOfState, ArrayFormEqualsScalarForm) {
    const TaitEquationOfState eos(1000, 1e5, 7, true);
    std::vector<Real> rho(1000);
    for (std::size_t i = 0; i < rho.size(); ++i) {
        rho[i] = 980 + 0.04f * static_cast<Real>(i);
    }
    std::vector<Real> p(rho.size());
    eos.pressures(rho, p);
    for (std::size_t i = 0; i < rho.size(); ++i) {
        ASSERT_EQ(p[i], eos.pressure(rho[i])) << i;
    }
}

}  // namespace
}  // namespace spindrift::solvers
