#include "core/CubicSpline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace spindrift {
namespace {

// The two forms of the one cubic spline: the survey's f(q), q = r / h, which the solver
// evaluates, and the support-unit w(q) = 3/2 f(2q), q = r / H, which the surface fields sum
// on SIMD lanes. They must be the same function: agreement to float rounding (a few 1e-7 of
// w(0) = 1) over the whole support, the same zero beyond it, and the same unit integral.
TEST(CubicSpline, SupportFormIsTheSurveysFunction) {
    for (int k = 0; k <= 2000; ++k) {
        const float q = 1.1f * static_cast<float>(k) / 2000.0f;
        const float fromSurvey = 1.5f * cubicSpline::f(2.0f * q);
        EXPECT_NEAR(cubicSpline::supportW(q), fromSurvey, 4e-7f) << "q = " << q;
    }
    EXPECT_EQ(cubicSpline::supportW(1.0f), 0.0f);
    EXPECT_EQ(cubicSpline::f(2.0f), 0.0f);
    EXPECT_EQ(cubicSpline::supportW(0.0f), 1.0f);
}

TEST(CubicSpline, BothNormalisationsIntegrateToOne) {
    // int 4 pi r^2 W dr over the support, midpoint rule: the survey's form in h = 1, the
    // support form in H = 1.
    const int steps = 20000;
    double survey = 0, support = 0;
    for (int k = 0; k < steps; ++k) {
        const double q = (k + 0.5) / steps;
        support += 4 * std::numbers::pi * q * q * (8 / std::numbers::pi) *
                   cubicSpline::supportW(q) / steps;
        const double qh = 2 * q;
        survey += 4 * std::numbers::pi * qh * qh * cubicSpline::normalisation * cubicSpline::f(qh) *
                  2 / steps;
    }
    // Midpoint rule on 20,000 steps: O(step^2) = 1e-9 where smooth, the kinks at the joins
    // (second derivative jumps) add as much; 1e-6 is far above both and far below a wrong
    // factor.
    EXPECT_NEAR(survey, 1.0, 1e-6);
    EXPECT_NEAR(support, 1.0, 1e-6);
}

// (df/dq) / q against a central difference of f, away from the joins.
TEST(CubicSpline, GradientIsTheDerivative) {
    for (double q : {0.1, 0.4, 0.9, 1.2, 1.5, 1.9}) {
        const double d = 1e-5;
        const double slope = (cubicSpline::f(q + d) - cubicSpline::f(q - d)) / (2 * d);
        // Central difference with d = 1e-5: truncation d^2 max|f'''| / 6 < 1e-10, double
        // rounding 1e-16 / d = 1e-11.
        EXPECT_NEAR(cubicSpline::gradOverQ(q) * q, slope, 1e-8) << "q = " << q;
    }
}

}  // namespace
}  // namespace spindrift
