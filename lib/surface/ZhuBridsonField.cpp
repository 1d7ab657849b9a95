#include "surface/ZhuBridsonField.h"

#include "surface/KernelShape.h"

#include <algorithm>
#include <cmath>

namespace spindrift::surface {

namespace {

// The candidate loop of ZhuBridsonField::accumulate, with the Jacobian sums compiled in or out.
template <bool Jacobian>
void sumAverages(FieldScratch& scratch, int padded, int m, float invR2) {
    constexpr int sums = Jacobian ? 13 : 4;
    for (int a = 0; a < sums; ++a) {
        scratch.acc[a].resize(padded);
    }
    for (int v = 0; v < padded; v += simdLanes) {
        const SimdF x = simdLoad(&scratch.vx[v]), y = simdLoad(&scratch.vy[v]),
                    z = simdLoad(&scratch.vz[v]);
        SimdF s[sums] = {};
        for (int c = 0; c < m; ++c) {
            const SimdF dx = x - scratch.p[0][c], dy = y - scratch.p[1][c],
                        dz = z - scratch.p[2][c];
            const SimdF s2 = (dx * dx + dy * dy + dz * dz) * invR2;
            const SimdF t = simdMax(1.0f - s2, SimdF{});
            const SimdF k = t * t * t;
            s[0] += k;
            s[1] += k * dx;
            s[2] += k * dy;
            s[3] += k * dz;
            if constexpr (Jacobian) {
                const SimdF u = (-6.0f * invR2) * (t * t);
                const SimdF ux = u * dx, uy = u * dy, uz = u * dz;
                s[4] += ux;
                s[5] += uy;
                s[6] += uz;
                s[7] += ux * dx;
                s[8] += uy * dy;
                s[9] += uz * dz;
                s[10] += ux * dy;
                s[11] += ux * dz;
                s[12] += uy * dz;
            }
        }
        for (int a = 0; a < sums; ++a) {
            simdStore(&scratch.acc[a][v], s[a]);
        }
    }
}

}  // namespace

ZhuBridsonField::ZhuBridsonField(const FieldSettings& settings,
                                 double isoValue,
                                 double radiusSpacings,
                                 double particleRadiusFactor)
    : ScalarField(settings, isoValue)
    , radius_(radiusSpacings * 2.0 * settings.particleRadius)
    , sphereRadius_(particleRadiusFactor * settings.particleRadius) {}

void ZhuBridsonField::prepare(const ParticleGrid&) {}

int ZhuBridsonField::accumulate(const ParticleGrid& grid,
                                const LatticePatch& patch,
                                FieldScratch& scratch,
                                bool jacobian) const {
    const int padded = latticePositions(patch, scratch);
    gatherCandidates(grid, patch, radius_, scratch);
    const int m = candidatePositions(grid, scratch);
    const float invR2 = static_cast<float>(1.0 / (radius_ * radius_));
    if (jacobian) {
        sumAverages<true>(scratch, padded, m, invR2);
    } else {
        sumAverages<false>(scratch, padded, m, invR2);
    }
    return padded;
}

void ZhuBridsonField::evaluate(const ParticleGrid& grid,
                               const LatticePatch& patch,
                               FieldScratch& scratch,
                               float* out) const {
    accumulate(grid, patch, scratch, false);
    const int n = patch.size();
    const float far = farValue();
    const float r = static_cast<float>(sphereRadius_), iso = static_cast<float>(iso_);
    for (int i = 0; i < n; ++i) {
        const float w = scratch.acc[0][i];
        if (w <= 0.0f) {
            out[i] = far;
            continue;
        }
        // x - x_bar = sum k (x - x_j) / sum k.
        const float ex = scratch.acc[1][i], ey = scratch.acc[2][i], ez = scratch.acc[3][i];
        out[i] = std::min(std::sqrt(ex * ex + ey * ey + ez * ez) / w - r - iso, far);
    }
}

float ZhuBridsonField::fog(float g) const {
    // A linear ramp two cells either side of the surface.
    const float width = 4.0f * static_cast<float>(settings_.cellSize());
    return std::clamp(0.5f - g / width, 0.0f, 1.0f);
}

}  // namespace spindrift::surface
