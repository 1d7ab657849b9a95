#pragma once

#include "models/FluidModel.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace spindrift::models {

/// Akinci's cohesion spline C(r) (1/m^3) and adhesion spline A(r) for support H, with their
/// constants formed once per sweep rather than once per pair (A's H^3.25 is a pow).
struct AkinciSplines {
    explicit AkinciSplines(Real support)
        : H(support)
        , H3(support * support * support)
        , cohesionScale(Real(32) / (std::numbers::pi_v<Real> * H3 * H3 * H3))
        , adhesionScale(Real(0.007) / std::pow(support, Real(3.25))) {}

    Real cohesion(Real r) const {
        if (!(r > 0) || r > H) {
            return 0;
        }
        const Real t = (H - r) * (H - r) * (H - r) * r * r * r;
        return cohesionScale * (2 * r > H ? t : 2 * t - H3 * H3 / 64);
    }
    Real adhesion(Real r) const {
        if (2 * r <= H || r > H) {
            return 0;
        }
        const Real inner = -4 * r * r / H + 6 * r - 2 * H;
        return adhesionScale * std::pow(std::max(inner, Real(0)), Real(0.25));
    }

    Real H, H3, cohesionScale, adhesionScale;
};

/// Surface tension and adhesion of Akinci, Akinci and Teschner 2013 ("Versatile surface
/// tension and adhesion for SPH fluids"; the survey's section 6.3). Between fluid particles
/// a cohesion force pulls neighbours together with the spline C, and a curvature force
/// reduces the surface by pulling along the difference of the surface normals; both are
/// scaled by K_ij = 2 rho0 / (rho_i + rho_j), which is 1 inside and larger at the surface,
/// where a particle has fewer neighbours:
///
///     F_coh_ij  = -gamma m_i m_j C(|x_ij|) x_ij / |x_ij|
///     F_curv_ij = -gamma m_i (n_i - n_j),   n_i = H sum_j m_j / rho_j grad W_ij
///     C(r) = 32 / (pi H^9) * { (H - r)^3 r^3              H/2 < r <= H
///                            { 2 (H - r)^3 r^3 - H^6/64   0 < r <= H/2
///
/// and wall particles k pull the fluid towards them (adhesion, their psi = rho0 V_k):
///
///     F_adh_ik = -beta m_i psi_k A(|x_ik|) x_ik / |x_ik|
///     A(r) = 0.007 / H^3.25 * (-4 r^2 / H + 6 r - 2 H)^(1/4)   H/2 < r <= H
///
/// with H the kernel support. Each fluid pair force is antisymmetric, so away from walls the
/// fluid's momentum is kept; the curvature term vanishes inside, where the normals are
/// zero. gamma is the paper's coefficient, not the physical surface tension sigma (N/m).
/// Keyword `akinci2013`.
///
/// | key   | meaning                                                  | required | default |
/// |-------|----------------------------------------------------------|----------|---------|
/// | gamma | surface tension coefficient, >= 0 (the paper's gamma; SPlisHSPlasH's surfaceTension) | yes | |
/// | beta  | adhesion to the walls, >= 0 (the paper's beta)           | no       | 0       |
///
/// ```
/// models { tension { type akinci2013; gamma 0.5; beta 1; } }
/// ```
class AkinciSurfaceTension final : public FluidModel {
public:
    AkinciSurfaceTension(Real gamma, Real beta) : gamma_(gamma), beta_(beta) {}
    /// Reads the table above.
    explicit AkinciSurfaceTension(const Dictionary& dict);

    std::string type() const override { return "akinci2013"; }
    void addAccelerations(const FluidView& view,
                          std::span<const Real> rho,
                          sph::VectorField& a) const override;
    std::string describe() const override;

private:
    template <class K>
    void apply(const K& kernel,
               const FluidView& view,
               std::span<const Real> rho,
               sph::VectorField& a) const;

    Real gamma_;
    Real beta_;
    /// The surface normals n_i of the current call, kept between calls so that no step
    /// allocates (addAccelerations is const for the solver; the buffer is scratch).
    mutable sph::VectorField normals_;
};

}  // namespace spindrift::models
