#pragma once

#include "surface/ScalarField.h"

namespace spindrift::surface {

/// Zhu & Bridson (2005, "Animating sand as a fluid", section 4): the distance to a sphere
/// about the weighted mean of the neighbours, phi(x) = |x - x_bar| - r_bar, with
/// x_bar = sum_j k_j x_j / sum_j k_j, r_bar the particle radius, k_j = k(|x - x_j| / R),
/// k(s) = max(0, 1 - s^2)^3. A flat fluid gives a flat surface at about r_bar beyond the
/// outer particles; concave corners grow small blobs (removed by SolenthalerField).
///
/// Usage (surfaceDict):
/// | key | meaning | required | default |
/// |---|---|---|---|
/// | type | zhuBridson | yes | |
/// | isoValue | level of phi (m; 0 is the surface), within the kernel support either side | no | 0 |
/// | radius | R in particle spacings (2 r) | no | 4 (the survey's choice) |
/// | particleRadiusFactor | r_bar in particle radii | no | 1 |
///
/// ```
/// field { type zhuBridson; radius 4; }
/// ```
class ZhuBridsonField : public ScalarField {
public:
    ZhuBridsonField(const FieldSettings& settings,
                    double isoValue,
                    double radiusSpacings,
                    double particleRadiusFactor);

    std::string type() const override { return "zhuBridson"; }
    void prepare(const ParticleGrid& grid) override;
    double reach() const override { return radius_; }
    void evaluate(const ParticleGrid&, const LatticePatch&, FieldScratch&, float*) const override;
    /// R: no neighbour in reach, as far outside as the method can tell.
    float farValue() const override { return static_cast<float>(radius_ - iso_); }
    float fog(float g) const override;

protected:
    /// Accumulates at each vertex (one lane each) the sums the two methods need:
    /// acc[0] = sum k, acc[1..3] = sum k (x - x_j) and, with `jacobian`, acc[4..6] =
    /// sum u (x - x_j) and acc[7..12] = sum u (x - x_j)(x - x_j)^T (xx yy zz xy xz yz), with
    /// u = dk/d(|x - x_j|^2) * 2 = -6 (1 - s^2)^2 / R^2. Returns the padded vertex count.
    int accumulate(const ParticleGrid& grid,
                   const LatticePatch& patch,
                   FieldScratch& scratch,
                   bool jacobian) const;

    double radius_;        ///< R, m
    double sphereRadius_;  ///< r_bar, m
};

}  // namespace spindrift::surface
