#pragma once

#include "sph/RadialKernel.h"

#include <numbers>

namespace spindrift::sph {

/// The poly6 kernel of Mueller, Charypar and Gross (2003, eq. 20) in 3D:
///
///     W(r) = 315 / (64 pi H^9) (H^2 - r^2)^3 = 315 / (64 pi H^3) (1 - q^2)^3,  q = r / H < 1
///
/// Convention: Mueller's "h" is the support radius, our `support()`. Its gradient vanishes
/// at the centre, which is why Mueller et al. take the spiky kernel's gradient for pressure
/// (`poly6Spiky`). Evaluated in q so that H = 1e-3 or 1e3 does not under- or overflow in
/// float.
struct Poly6Shape {
    /// gradScale from d/dq (1 - q^2)^3 = -6 q (1 - q^2)^2.
    static constexpr KernelShapeConstants constants{"poly6", 1, 315, 64, -6};

    static Real w(Real q, Real scale) {
        if (q >= 1) {
            return 0;
        }
        const Real t = 1 - q * q;
        return scale * (t * t * t);
    }
    static Real gradOverQ(Real q, Real scale) {
        if (q >= 1) {
            return 0;
        }
        const Real t = 1 - q * q;
        return scale * (t * t);
    }
};
using Poly6Kernel = RadialKernel<Poly6Shape>;

}  // namespace spindrift::sph
