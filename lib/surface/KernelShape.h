#pragma once

#include "surface/SimdFloat.h"

#include <numbers>

namespace spindrift::surface {

/// The kernel shapes the scalar fields evaluate inline, each as a function of the distance
/// q = r / h normalised by its support radius h (zero at and beyond q = 1), in scalar and in
/// SIMD form. Both write the same formula, but the compiler may fuse multiply-adds in one and
/// not the other, so they agree to a few ulps, not bit for bit: lattice values that must
/// agree bit for bit all go through the same SIMD code.
///
/// Why not sph::CubicSplineKernel: that one is scalar, per pair, in the survey's h = H / 2;
/// this one is evaluated on SIMD lanes per lattice vertex, in support units, as splashsurf
/// writes it. The two agree (W = 8/(pi H^3) w(r/H) is the survey's W with h = H/2).
///
/// cubicSpline: the M4 B-spline of Monaghan & Lattanzio (1985) with compact support h, as
/// splashsurf and SPlisHSPlasH write it: W(r) = 8 / (pi h^3) w(q) with
/// w(q) = 6 (q^3 - q^2) + 1 for q <= 1/2 and 2 (1 - q)^3 for 1/2 < q <= 1. Unit integral.
struct CubicSplineShape {
    /// 8 / pi: W(r) = normalisation / h^3 * w(r / h).
    static constexpr double normalisation = 8.0 / std::numbers::pi;

    static float w(float q) {
        const float t = q < 1.0f ? 1.0f - q : 0.0f;
        const float outer = 2.0f * (t * t * t);
        const float inner = 1.0f + 6.0f * (q * q) * (q - 1.0f);
        return q <= 0.5f ? inner : outer;
    }
    static SimdF w(SimdF q) {
        const SimdF t = simdMax(1.0f - q, SimdF{});
        const SimdF outer = 2.0f * (t * t * t);
        const SimdF inner = 1.0f + 6.0f * (q * q) * (q - 1.0f);
        return simdSelect(q <= 0.5f, inner, outer);
    }
    /// dw/dq (for gradients).
    static float dw(float q) {
        if (q >= 1.0f) {
            return 0.0f;
        }
        if (q <= 0.5f) {
            return 6.0f * q * (3.0f * q - 2.0f);
        }
        const float t = 1.0f - q;
        return -6.0f * t * t;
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
