#pragma once

#include "surface/ScalarField.h"

namespace spindrift::surface {

/// Blinn's (1982) "blobby molecules": every particle is a Gaussian blob,
/// f(x) = sum_j exp(B (1 - |x - x_j|^2 / R^2)), so that a lone particle's surface f = 1 is
/// the sphere of radius R; B (the blobbiness) sets how readily neighbours melt together.
/// Each blob is cut off at the kernel support h = 2 l r, with its value there subtracted so
/// the field stays continuous (exp(-12 B) at the defaults: nothing visible).
///
/// Usage (surfaceDict):
/// | key | meaning | required | default |
/// |---|---|---|---|
/// | type | metaballs | yes | |
/// | isoValue | surface level of f, > 0 | no | 1 |
/// | blobRadius | R in particle radii | no | 1.1 |
/// | blobbiness | B (> 0) | no | 1 |
///
/// The defaults make a lattice of spacing 2 r one connected surface about r beyond its outer
/// particles (a ball's mesh holds its particles' volume to 1-2%); larger B makes separate
/// blobs with cavities between them.
///
/// ```
/// field { type metaballs; blobRadius 1.1; blobbiness 1; }
/// ```
class MetaballsField : public ScalarField {
public:
    MetaballsField(const FieldSettings& settings, double iso, double blobRadius, double blobbiness);

    std::string type() const override { return "metaballs"; }
    void prepare(const ParticleGrid& grid) override;
    void evaluate(const ParticleGrid&, const LatticePatch&, FieldScratch&, float*) const override;
    float fog(float g) const override;

private:
    double radius_;  ///< R, m
    double blobbiness_;
};

}  // namespace spindrift::surface
