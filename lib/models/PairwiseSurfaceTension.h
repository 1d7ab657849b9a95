#pragma once

#include "models/FluidModel.h"

#include <numbers>

namespace spindrift::models {

/// The pair force shape of Tartakovsky and Panchenko 2016 over a range H (the kernel's
/// support): phi(r) = cos(3 pi r / (2 H)) for r < H, repulsive (phi > 0) below H/3, so that
/// neighbours do not clump, and attractive beyond, to zero at H.
struct PairwiseShape {
    explicit PairwiseShape(Real range)
        : H(range), k(Real(1.5) * std::numbers::pi_v<Real> / range) {}
    /// cos(k r) as cos(3 pi / 4 + t) = -(cos t + sin t) / sqrt 2, t = k r - 3 pi / 4 in
    /// [-3 pi / 4, 3 pi / 4], by their Taylor series to t^14 and t^13 (error below 2e-6):
    /// multiplications the compiler can vectorise, where std::cos per pair is a call.
    Real phi(Real r) const {
        if (!(r < H)) {
            return 0;
        }
        const Real t = k * r - Real(0.75) * std::numbers::pi_v<Real>;
        const Real t2 = t * t;
        Real c = Real(-1.0 / 87178291200.0);  // -1/14!
        c = c * t2 + Real(1.0 / 479001600.0);
        c = c * t2 - Real(1.0 / 3628800.0);
        c = c * t2 + Real(1.0 / 40320.0);
        c = c * t2 - Real(1.0 / 720.0);
        c = c * t2 + Real(1.0 / 24.0);
        c = c * t2 - Real(0.5);
        c = c * t2 + 1;
        Real s = Real(1.0 / 6227020800.0);  // 1/13!
        s = s * t2 - Real(1.0 / 39916800.0);
        s = s * t2 + Real(1.0 / 362880.0);
        s = s * t2 - Real(1.0 / 5040.0);
        s = s * t2 + Real(1.0 / 120.0);
        s = s * t2 - Real(1.0 / 6.0);
        s = s * t2 + 1;
        return -(c + s * t) * std::numbers::sqrt2_v<Real> / 2;
    }
    /// The potential u(r) = int_r^H phi: the work that moves a pair from r apart.
    double potential(double r) const {
        return r < H ? -(1 + std::sin(double(k) * r)) / double(k) : 0.0;
    }
    Real H, k;
};

/// Surface tension as a pair force between fluid particles (a microscopic model, the
/// survey's section 6.3; the shape and the calibration of Tartakovsky and Panchenko 2016,
/// "Pairwise force SPH model for real-fluid flows"):
///
///     F_ij = s phi(|x_ij|) x_ij / |x_ij|,   phi(r) = cos(3 pi r / (2 H)),  r < H
///
/// Each pair's forces are equal and opposite, so momentum is kept. Inside the fluid the
/// pulls cancel; at a surface, where one side is missing, they pull inward, and the work to
/// part the fluid along a plane is 2 sigma per area. The strength s follows from sigma by
/// summing that work over the particle lattice sphSample fills with (simple cubic,
/// spacing d):
///
///     sigma = -(s / (2 d^3)) sum_{lattice r, r_z > 0} u(|r|) r_z,   u(r) = int_r^H phi / s
///
/// (the continuum limit is Kirkwood and Buff's (pi n^2 / 8) int r^4 u' dr). The pull also
/// compresses the fluid as a whole, the cohesive pressure (2 pi n^2 / 3) s int r^3 |phi|:
/// the solver's pressure inside a drop is that plus Laplace's 2 sigma / R (on a drop of 10
/// spacings +5%, drifting to -14% over 0.6 s as the order inside changes). The walls do
/// not pull (no adhesion: akinci2013 has it). The cohesive pressure also gives the particles
/// a crystal's stiffness, some 20 times the Laplace pressure of a drop of 10 spacings'
/// radius, so a drop's shape oscillations ring at the lattice's elastic frequency rather
/// than Rayleigh's (docs/sphSolve.md, system/sphSchemes). Keyword `pairwise`.
///
/// | key   | meaning                    | required | default |
/// |-------|----------------------------|----------|---------|
/// | sigma | surface tension, N/m, >= 0 | yes      |         |
///
/// ```
/// models { tension { type pairwise; sigma 0.0728; } }
/// ```
class PairwiseSurfaceTension final : public FluidModel {
public:
    explicit PairwiseSurfaceTension(Real sigma) : sigma_(sigma) {}
    /// Reads the table above.
    explicit PairwiseSurfaceTension(const Dictionary& dict);

    std::string type() const override { return "pairwise"; }
    void addAccelerations(const FluidView& view,
                          std::span<const Real> rho,
                          sph::VectorField& a) const override;
    std::string describe() const override;

    /// sigma / s (1/m) for range H and lattice spacing d (m): the lattice sum above
    /// (latticeTensionPerStrength).
    static double tensionPerStrength(double range, double spacing);
    /// The strength s (N) that gives sigma for range H and spacing d.
    double strength(double range, double spacing) const;

private:
    template <class K>
    void apply(const K& kernel,
               const FluidView& view,
               std::span<const Real> rho,
               sph::VectorField& a) const;

    Real sigma_;
};

}  // namespace spindrift::models
