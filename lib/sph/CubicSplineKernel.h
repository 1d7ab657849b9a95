#pragma once

#include "core/CubicSpline.h"
#include "sph/RadialKernel.h"

namespace spindrift::sph {

/// The cubic spline kernel (Monaghan 1992) in 3D, as in the survey (Ihmsen et al. 2014,
/// eq. 5): core/CubicSpline.h's f, W(r) = 3 / (2 pi h^3) f(r / h), the formula the surface
/// fields evaluate too. Convention: support H = 2h (the survey's, and SPlisHSPlasH's
/// `radius` = 4 x particle radius = 2 x spacing), so q runs to 2 here where the other
/// shapes' q runs to 1.
struct CubicSplineShape {
    static constexpr KernelShapeConstants constants{"cubicSpline", 2,
                                                    cubicSpline::normalisationNumerator,
                                                    cubicSpline::normalisationPiMultiple, 1};

    static Real w(Real q, Real scale) { return cubicSpline::f(q, scale); }
    static Real gradOverQ(Real q, Real scale) { return cubicSpline::gradOverQ(q, scale); }
};
using CubicSplineKernel = RadialKernel<CubicSplineShape>;

}  // namespace spindrift::sph
