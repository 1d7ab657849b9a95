#pragma once

#include "core/CubicSpline.h"
#include "surface/SimdFloat.h"

#include <numbers>

namespace spindrift::surface {

/// The kernel shapes the scalar fields evaluate inline, each as a function of the distance
/// q = r / h normalised by its support radius h (zero at and beyond q = 1), in scalar and in
/// SIMD form. Both write the same formula, but the compiler may fuse multiply-adds in one and
/// not the other, so they agree to a few ulps, not bit for bit: lattice values that must
/// agree bit for bit all go through the same SIMD code.
///
/// cubicSpline: core/CubicSpline.h's function in support units (the solver's kernel in its
/// own), W(r) = 8 / (pi h^3) w(r / h) with w(0) = 1, w(1/2) = 1/4, w(1) = 0; the SIMD form
/// evaluates both pieces and selects one per lane.
struct CubicSplineShape {
    /// 8 / pi: W(r) = normalisation / h^3 * w(r / h).
    static constexpr double normalisation = 8 / std::numbers::pi;

    static float w(float q) { return cubicSpline::supportW(q); }
    static SimdF w(SimdF q) {
        const SimdF t = simdMax(1.0f - q, SimdF{});
        return simdSelect(q <= 0.5f, cubicSpline::supportInner<SimdF, float>(q),
                          cubicSpline::supportOuter<SimdF, float>(t));
    }
};

/// Zhu & Bridson (2005) weight k(s) = max(0, 1 - s^2)^3, s = r / R, used for their averaged
/// centre and radius; needs no square root.
struct ZhuBridsonWeight {
    static float k2(float s2) {
        const float t = s2 < 1.0f ? 1.0f - s2 : 0.0f;
        return t * t * t;
    }
    static SimdF k2(SimdF s2) {
        const SimdF t = simdMax(1.0f - s2, SimdF{});
        return t * t * t;
    }
};

}  // namespace spindrift::surface
