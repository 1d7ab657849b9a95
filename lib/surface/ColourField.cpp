#include "surface/ColourField.h"

#include "surface/KernelShape.h"

#include <algorithm>

namespace spindrift::surface {

namespace {

// NV vectors of vertices at once: the candidate's data is loaded once for NV * simdLanes
// vertices, and every lane does the same operations in the same order.
template <int NV>
void colourSum(const float* vx,
               const float* vy,
               const float* vz,
               const float* cx,
               const float* cy,
               const float* cz,
               const float* ca,
               int candidates,
               float invH,
               float* out) {
    SimdF x[NV], y[NV], z[NV], acc[NV];
    for (int v = 0; v < NV; ++v) {
        x[v] = simdLoad(vx + v * simdLanes);
        y[v] = simdLoad(vy + v * simdLanes);
        z[v] = simdLoad(vz + v * simdLanes);
        acc[v] = SimdF{};
    }
    const SimdF one = simdBroadcast(1.0f);
    for (int c = 0; c < candidates; ++c) {
        const float px = cx[c], py = cy[c], pz = cz[c], a = ca[c];
        for (int v = 0; v < NV; ++v) {
            const SimdF dx = x[v] - px;
            const SimdF dy = y[v] - py;
            const SimdF dz = z[v] - pz;
            const SimdF q = simdMin(simdSqrt(dx * dx + dy * dy + dz * dz) * invH, one);
            acc[v] += a * CubicSplineShape::w(q);
        }
    }
    for (int v = 0; v < NV; ++v) {
        simdStore(out + v * simdLanes, acc[v]);
    }
}

}  // namespace

ColourField::ColourField(const FieldSettings& settings, double isoValue)
    : ScalarField(settings, isoValue) {}

void ColourField::prepare(const ParticleGrid& grid) {
    weights_ = kernelWeightedVolumes(grid, settings_.kernelRadius());
}

void ColourField::evaluate(const ParticleGrid& grid,
                           const LatticePatch& patch,
                           FieldScratch& scratch,
                           float* out) const {
    const int n = patch.size();
    // One code path for every vertex: groups of four vectors, the patch padded to fill them,
    // so no vertex is summed by differently compiled code (FMA contraction may differ).
    constexpr int group = 4 * simdLanes;
    const int padded = latticePositions(patch, scratch, group);
    gatherCandidates(grid, patch, reach(), scratch);
    const int m = candidatePositions(grid, scratch, weights_.data());
    auto& acc = scratch.acc[0];
    acc.resize(padded);
    const float invH = static_cast<float>(1.0 / settings_.kernelRadius());
    const float* vx = scratch.vx.data();
    const float* vy = scratch.vy.data();
    const float* vz = scratch.vz.data();
    for (int v = 0; v < padded; v += group) {
        colourSum<4>(vx + v, vy + v, vz + v, scratch.p[0].data(), scratch.p[1].data(),
                     scratch.p[2].data(), scratch.p[3].data(), m, invH, acc.data() + v);
    }
    const float iso = static_cast<float>(iso_);
    for (int i = 0; i < n; ++i) {
        out[i] = iso - acc[i];
    }
}

float ColourField::fog(float g) const {
    return std::clamp(static_cast<float>(iso_) - g, 0.0f, 1.0f);
}

}  // namespace spindrift::surface
