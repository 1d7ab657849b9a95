#include "surface/MetaballsField.h"

#include <algorithm>
#include <cmath>

namespace spindrift::surface {

MetaballsField::MetaballsField(const FieldSettings& settings,
                               double isoValue,
                               double blobRadius,
                               double blobbiness)
    : ScalarField(settings, isoValue)
    , radius_(blobRadius * settings.particleRadius)
    , blobbiness_(blobbiness) {}

void MetaballsField::prepare(const ParticleGrid&) {}

void MetaballsField::evaluate(const ParticleGrid& grid,
                              const LatticePatch& patch,
                              FieldScratch& scratch,
                              float* out) const {
    const int n = patch.size();
    const int padded = latticePositions(patch, scratch);
    gatherCandidates(grid, patch, reach(), scratch);
    const int m = candidatePositions(grid, scratch);
    const float h2 = static_cast<float>(reach() * reach());
    const float b = static_cast<float>(blobbiness_);
    const float invR2 = static_cast<float>(1.0 / (radius_ * radius_));
    // The blob's value at h, computed by the same operations as the terms below, so that a
    // particle at or beyond h adds exactly zero.
    const SimdF cut = simdExp(b * (1.0f - simdBroadcast(h2) * invR2));
    auto& acc = scratch.acc[0];
    acc.resize(padded);
    for (int v = 0; v < padded; v += simdLanes) {
        const SimdF x = simdLoad(&scratch.vx[v]), y = simdLoad(&scratch.vy[v]),
                    z = simdLoad(&scratch.vz[v]);
        SimdF sum{};
        for (int c = 0; c < m; ++c) {
            const SimdF dx = x - scratch.p[0][c], dy = y - scratch.p[1][c],
                        dz = z - scratch.p[2][c];
            const SimdF d2 = simdMin(dx * dx + dy * dy + dz * dz, simdBroadcast(h2));
            sum += simdMax(simdExp(b * (1.0f - d2 * invR2)) - cut, SimdF{});
        }
        simdStore(&acc[v], sum);
    }
    const float iso = static_cast<float>(iso_);
    for (int i = 0; i < n; ++i) {
        out[i] = iso - acc[i];
    }
}

float MetaballsField::fog(float g) const {
    // f = iso on the surface (fog 1/2), twice that and more inside (fog 1).
    return std::clamp(0.5f * (static_cast<float>(iso_) - g) / static_cast<float>(iso_), 0.0f, 1.0f);
}

}  // namespace spindrift::surface
