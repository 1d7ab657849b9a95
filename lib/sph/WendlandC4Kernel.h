#pragma once

#include "sph/RadialKernel.h"

#include <numbers>

namespace spindrift::sph {

/// The Wendland C4 kernel (Wendland 1995) in 3D, in the form of Dehnen and Aly (2012,
/// table 1) written with the support radius H:
///
///     W(r) = 495 / (32 pi H^3) * (1 - q)^6 (1 + 6q + 35/3 q^2)    for q = r / H < 1.
struct WendlandC4Shape {
    /// gradScale from d/dq [(1-q)^6 (1 + 6q + 35/3 q^2)] = -56/3 q (1-q)^5 (1 + 5q).
    static constexpr KernelShapeConstants constants{"wendlandC4", 1, 495, 32, -56.0 / 3};

    static Real w(Real q, Real scale) {
        if (q >= 1) {
            return 0;
        }
        const Real t = 1 - q;
        const Real t2 = t * t;
        return scale * (t2 * t2 * t2 * (1 + 6 * q + Real(35) / 3 * q * q));
    }
    static Real gradOverQ(Real q, Real scale) {
        if (q >= 1) {
            return 0;
        }
        const Real t = 1 - q;
        const Real t2 = t * t;
        return scale * (t2 * t2 * t * (1 + 5 * q));
    }
};
using WendlandC4Kernel = RadialKernel<WendlandC4Shape>;

}  // namespace spindrift::sph
