#pragma once

#include "surface/ScalarField.h"

#include <vector>

namespace spindrift::surface {

/// The volume-weighted SPH colour field of Mueller, Charypar & Gross (2003, eq. 15 with
/// c = 1): f(x) = sum_j V_j W(x - x_j, h), V_j = m_j / rho_j, rho_j the SPH density of
/// particle j (cubic spline, support h = 2 l r). f is about 1 inside the fluid and 0 outside;
/// the surface is f = iso. This is splashsurf's level-set function, so equal settings give
/// equal surfaces.
///
/// Usage (surfaceDict):
/// | key | meaning | required | default |
/// |---|---|---|---|
/// | type | colourField | yes | |
/// | isoValue | surface threshold on f (splashsurf -t), in (0, 1) | no | 0.6 |
///
/// ```
/// field { type colourField; isoValue 0.6; }
/// ```
class ColourField : public ScalarField {
public:
    ColourField(const FieldSettings& settings, double isoValue);

    std::string type() const override { return "colourField"; }
    void prepare(const ParticleGrid& grid) override;
    void evaluate(const ParticleGrid&, const LatticePatch&, FieldScratch&, float*) const override;
    float fog(float g) const override;

    /// a_j = V_j 8 / (pi h^3), sorted order (after prepare()).
    const std::vector<float>& weights() const { return weights_; }

private:
    std::vector<float> weights_;
};

}  // namespace spindrift::surface
