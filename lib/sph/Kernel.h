#pragma once

#include "core/Dictionary.h"
#include "core/Registry.h"
#include "core/Types.h"
#include "sph/CubicSplineKernel.h"
#include "sph/Poly6Kernel.h"
#include "sph/Poly6SpikyKernel.h"
#include "sph/SpikyKernel.h"
#include "sph/WendlandC2Kernel.h"
#include "sph/WendlandC4Kernel.h"

#include <string>
#include <variant>

namespace spindrift::sph {

/// The SPH kernel chosen at run time: one of the concrete kernel classes, each small,
/// inlinable and owning its support radius H (= 2h for all of them).
///
/// Dispatch once per loop, never per particle: visit the variant outside the particle
/// loop, so that the loop body is compiled for the concrete kernel:
/// ```cpp
/// std::visit([&](const auto& k) {
///     parallelFor(0, n, [&](std::int64_t i) { ... k.W(r) ... k.gradW(xij) ... });
/// }, kernel);
/// ```
/// Every kernel class has: `support()`, `h()`, `W(Real r)`, `W(const Vec3&)`, `W0()`,
/// `gradFactor(Real r)` ((dW/dr)/r, so gradW = gradFactor * r_vec), `gradW(const Vec3&
/// r_ij)` (the gradient with respect to x_i of W(x_i - x_j)), and a `typeName`.
using Kernel = std::variant<CubicSplineKernel,
                            WendlandC2Kernel,
                            WendlandC4Kernel,
                            Poly6Kernel,
                            SpikyKernel,
                            Poly6SpikyKernel>;

/// The kernels by keyword (`cubicSpline`, `wendlandC2`, `wendlandC4`, `poly6`, `spiky`,
/// `poly6Spiky`); created with their support radius H in m.
Registry<Kernel, Real>& kernels();

/// Adds the kernels of lib/sph to `registry` (done once by kernels()).
void registerKernels(Registry<Kernel, Real>& registry);

/// Reads the kernel from system/sphSchemes:
///
/// | key         | meaning                                                        | required          | default     |
/// |-------------|----------------------------------------------------------------|-------------------|-------------|
/// | kernel/type | cubicSpline, wendlandC2, wendlandC4, poly6, spiky, poly6Spiky  | no                | cubicSpline |
/// | h           | smoothing length (m); support H = 2h                           | one of h, support | 1 spacing   |
/// | support     | support radius H (m), = cell size of the neighbour search      |                   | 2 spacings  |
///
/// ```
/// kernel { type cubicSpline; }
/// support 0.0526316;        // or: h 0.0263158;
/// ```
/// When neither h nor support is given, H = 2 `particleSpacing` (SPlisHSPlasH's 4 particle
/// radii), if `particleSpacing` > 0; else an Error. Giving both, or a value <= 0, is an
/// Error naming the entry.
Kernel makeKernel(const Dictionary& sphSchemes, Real particleSpacing = 0);

/// The support radius H (m) of whichever kernel `k` holds.
inline Real support(const Kernel& k) {
    return std::visit([](const auto& c) { return c.support(); }, k);
}

/// The keyword of whichever kernel `k` holds (`cubicSpline`, ...).
inline std::string kernelName(const Kernel& k) {
    return std::visit([](const auto& c) { return std::string(c.typeName); }, k);
}

}  // namespace spindrift::sph
