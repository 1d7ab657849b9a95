#pragma once

#include "models/FluidModel.h"

namespace spindrift::models {

/// XSPH velocity smoothing (Monaghan 1989; the survey's section 3.3, Ihmsen et al. 2014):
///
///     v_i <- v_i + epsilon sum_j (2 m / (rho_i + rho_j)) (v_j - v_i) W_ij
///
/// nudges each particle towards the mean velocity of its neighbours, which damps particle
/// noise and keeps the flow orderly at little cost. The pairwise weights are symmetric, so
/// the total momentum is unchanged. Pairs of a dispersed phase's particle (bubbles) and
/// another are left out: their own drag couples them. Keyword `xsph`.
///
/// | key     | meaning                     | required | default |
/// |---------|-----------------------------|----------|---------|
/// | epsilon | strength, 0 (off) to 1      | no       | 0.05    |
///
/// ```
/// models { smoothing { type xsph; epsilon 0.05; } }
/// ```
class XsphFilter final : public FluidModel {
public:
    explicit XsphFilter(Real epsilon) : epsilon_(epsilon) {}
    /// Reads the table above.
    explicit XsphFilter(const Dictionary& dict);

    std::string type() const override { return "xsph"; }
    void correctVelocities(const FluidView& view,
                           std::span<const Real> rho,
                           sph::VectorField& u) override;
    std::string describe() const override;

    Real epsilon() const { return epsilon_; }

private:
    template <class K>
    void apply(const K& kernel,
               const FluidView& view,
               std::span<const Real> rho,
               sph::VectorField& u);

    Real epsilon_;
    sph::VectorField corrected_;
};

}  // namespace spindrift::models
