#pragma once

#include "sph/RadialKernel.h"

#include <numbers>

namespace spindrift::sph {

/// The cubic spline kernel (Monaghan 1992) in 3D, as in the survey (Ihmsen et al. 2014,
/// eq. 5):
///
///     W(r) = 3 / (2 pi h^3) * { 2/3 - q^2 + q^3/2      0 <= q < 1
///                             { (2 - q)^3 / 6          1 <= q < 2      q = r / h
///                             { 0                      q >= 2
///
/// Convention: support H = 2h (the survey's, and SPlisHSPlasH's `radius` = 4 x particle
/// radius = 2 x spacing), so q runs to 2 here where the other shapes' q runs to 1.
struct CubicSplineShape {
    static constexpr KernelShapeConstants constants{"cubicSpline", 2, 3 / (2 * std::numbers::pi),
                                                    1};

    static Real w(Real q) {
        if (q < 1) {
            return Real(2) / 3 - q * q + Real(0.5) * q * q * q;
        }
        const Real t = 2 - q;
        return t * t * t * (Real(1) / 6);
    }
    /// Finite at q = 0: dw/dq vanishes there linearly.
    static Real gradOverQ(Real q) {
        if (q < 1) {
            return Real(-2) + Real(1.5) * q;
        }
        const Real t = 2 - q;
        return -Real(0.5) * t * t / q;
    }
};
using CubicSplineKernel = RadialKernel<CubicSplineShape>;

}  // namespace spindrift::sph
