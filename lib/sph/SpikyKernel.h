#pragma once

#include "sph/RadialKernel.h"

#include <numbers>

namespace spindrift::sph {

/// The spiky kernel of Mueller, Charypar and Gross (2003, eq. 21, after Desbrun and Gascuel
/// 1996) in 3D:
///
///     W(r) = 15 / (pi H^6) (H - r)^3 = 15 / (pi H^3) (1 - q)^3,   q = r / H < 1
///
/// Its gradient does not vanish at the centre, so close particles still repel.
/// Convention: Mueller's "h" is the support radius, our `support()`. The gradient has a cusp
/// at r = 0; it is defined there as 0 (the value that keeps it odd).
struct SpikyShape {
    /// gradScale from dw/dq = -3 (1 - q)^2.
    static constexpr KernelShapeConstants constants{"spiky", 1, 15, 1, -3};

    static Real w(Real q, Real scale) {
        if (q >= 1) {
            return 0;
        }
        const Real t = 1 - q;
        return scale * (t * t * t);
    }
    /// (1 - q)^2 / q, diverging as q -> 0: 0 there by the convention above.
    static Real gradOverQ(Real q, Real scale) {
        if (q >= 1) {
            return 0;
        }
        const Real t = 1 - q;
        return scale * (q > 0 ? t * t / q : Real(0));
    }
};
using SpikyKernel = RadialKernel<SpikyShape>;

}  // namespace spindrift::sph
