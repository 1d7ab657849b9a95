#pragma once

#include "models/FluidModel.h"

namespace spindrift::models {

/// Two-way air bubbles in water (the survey's section 6.2): the particles of one phase of
/// constant/fluidProperties are bubbles, each holding a particle's volume of air.
///
/// - They are a dispersed phase (FluidSystem): in every SPH sum a bubble counts as a
///   particle of the carrier (its volume displaces the water, the pressure pushes it as it
///   would the water it replaces) but it weighs its own rho0, so the pressure that holds
///   water up lifts it: buoyancy, g (1 - rho_air / rho_water) per particle.
/// - Drag couples each bubble to the water around it, pulling its velocity towards theirs
///   at the rate |g| / riseSpeed, so that buoyancy and drag balance when it rises
///   riseSpeed faster than the water (the terminal speed of a bubble of its size): a_i +=
///   -|g| / u_t sum_j w_ij (u_i - u_j) over its water neighbours j, w_ij = W_ij / max(sum_k
///   W_ik, sum of a full neighbourhood), and the water particle j receives the opposite, so
///   momentum is kept and the rising bubbles drag the water up with them. A bubble with
///   little water around it (at the surface, among other bubbles) is dragged in proportion
///   to the water there rather than handing its buoyancy to the few particles beside it.
/// - A bubble with little fluid above it has reached the free surface: when the
///   neighbours strictly above it (against gravity; all of them without gravity), air and
///   water alike, weigh less than burstCover of what that half holds inside the fluid
///   (sum_j W_ij over it below burstCover (rho0 / m - W0) / 2), it bursts and leaves the
///   fluid, and the surface falls back by its volume. Bubbles deep in a cluster, or beside a
///   gap left where two regions were sampled, have fluid above them and stay.
/// - XSPH (models::XsphFilter) leaves the pairs of a bubble and a water particle alone: the
///   drag is their coupling, and XSPH's pull on them, 5% of their relative velocity per
///   step, would hold a bubble at a few cm/s.
///
/// Keyword `bubbles`.
///
/// | key          | meaning                                                    | required | default |
/// |--------------|------------------------------------------------------------|----------|---------|
/// | phase        | the phase of constant/fluidProperties that is air (not the first) | yes |     |
/// | riseSpeed    | terminal rise speed through still water, m/s, > 0          | no       | 0.25    |
/// | burst        | bubbles leave at the free surface                          | no       | yes     |
/// | burstCover   | surface test: the fraction of the upper half's fluid, (0, 1) | no     | 0.3     |
///
/// ```
/// models { air { type bubbles; phase air; riseSpeed 0.25; } }
/// ```
/// 0.25 m/s is the terminal speed of air bubbles of 2 to 20 mm in water (Clift, Grace and
/// Weber 1978), the sizes a particle of a graphics simulation stands for.
class DispersedBubbles final : public FluidModel {
public:
    /// Reads the table above.
    explicit DispersedBubbles(const Dictionary& dict);

    std::string type() const override { return "bubbles"; }
    std::string dispersedPhase() const override { return phaseName_; }
    void setPhases(const std::vector<std::string>& names) override;
    void addAccelerations(const FluidView& view,
                          std::span<const Real> rho,
                          sph::VectorField& a) const override;
    std::size_t markRemovals(const FluidView& view,
                             std::span<const Real> rho,
                             std::vector<unsigned char>& remove) const override;
    std::string describe() const override;

private:
    template <class K>
    void drag(const K& kernel, const FluidView& view, sph::VectorField& a) const;
    template <class K>
    std::size_t markSurfaced(const K& kernel,
                             const FluidView& view,
                             std::vector<unsigned char>& remove) const;

    std::string phaseName_;
    SourceLocation phaseAt_;
    Index phase_ = -1;
    Real riseSpeed_;
    bool burst_;
    Real burstCover_;
    /// Per particle: 1 / sum of W over its water neighbours (bubbles), kept between calls.
    mutable std::vector<Real> inverseWaterWeight_;
};

}  // namespace spindrift::models
