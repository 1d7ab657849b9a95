#pragma once

#include "surface/ZhuBridsonField.h"

namespace spindrift::surface {

/// Solenthaler, Schlaefli & Pajarola (2007, "A unified particle model for fluid-solid
/// interactions", section 5): Zhu & Bridson's field with the particle radius scaled down where
/// the weighted centre moves fast, phi(x) = |x - x_bar| - r f, f = 1 below t_low, 0 above
/// t_high and gamma^3 - 3 gamma^2 + 3 gamma between, gamma = (t_high - EVmax) /
/// (t_high - t_low), EVmax the largest eigenvalue of the Jacobian of x_bar(x). In concave
/// regions x_bar jumps, EVmax is large and the spurious blobs of zhuBridson disappear.
/// The Jacobian is not symmetric; we take the eigenvalues of its symmetric part, which are
/// real (the paper leaves this open).
///
/// Usage (surfaceDict): the keys of zhuBridson (with `type solenthaler`), and
///
/// | key | meaning | required | default |
/// |---|---|---|---|
/// | tLow | EVmax below which f = 1 | no | 0.4 (the paper's) |
/// | tHigh | EVmax above which f = 0 | no | 3.5 (the paper's) |
///
/// ```
/// field { type solenthaler; radius 4; tLow 0.4; tHigh 3.5; }
/// ```
class SolenthalerField : public ZhuBridsonField {
public:
    SolenthalerField(const FieldSettings& settings,
                     double isoValue,
                     double radiusSpacings,
                     double particleRadiusFactor,
                     double tLow,
                     double tHigh);

    std::string type() const override { return "solenthaler"; }
    void evaluate(const ParticleGrid&, const LatticePatch&, FieldScratch&, float*) const override;

    /// The radius factor f(EVmax) of the paper.
    float radiusFactor(float evMax) const;
    /// Largest eigenvalue of the symmetric matrix (xx yy zz xy xz yz) (Smith 1961, closed
    /// form).
    static float largestEigenvalue(float xx, float yy, float zz, float xy, float xz, float yz);

private:
    double tLow_, tHigh_;
};

}  // namespace spindrift::surface
