#pragma once

#include "sph/RadialKernel.h"

#include <numbers>

namespace spindrift::sph {

/// The Wendland C2 kernel (Wendland 1995) in 3D, in the form of Dehnen and Aly (2012,
/// table 1) written with the support radius H:
///
///     W(r) = 21 / (2 pi H^3) * (1 - q)^4 (1 + 4q)    for q = r / H < 1, else 0.
///
/// Wendland kernels have no pairing instability (Dehnen and Aly 2012), which is why one may
/// prefer them at large neighbour counts.
struct WendlandC2Shape {
    /// gradScale from d/dq [(1-q)^4 (1+4q)] = -20 q (1-q)^3.
    static constexpr KernelShapeConstants constants{"wendlandC2", 1, 21, 2, -20};

    static Real w(Real q, Real scale) {
        if (q >= 1) {
            return 0;
        }
        const Real t = 1 - q;
        const Real t2 = t * t;
        return scale * (t2 * t2 * (1 + 4 * q));
    }
    static Real gradOverQ(Real q, Real scale) {
        if (q >= 1) {
            return 0;
        }
        const Real t = 1 - q;
        return scale * (t * t * t);
    }
};
using WendlandC2Kernel = RadialKernel<WendlandC2Shape>;

}  // namespace spindrift::sph
