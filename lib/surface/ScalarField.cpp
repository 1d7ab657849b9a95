#include "surface/ScalarField.h"

#include "core/Parallel.h"
#include "surface/KernelShape.h"

#include <algorithm>
#include <cmath>

namespace spindrift::surface {

Registry<ScalarField, const FieldSettings&>& scalarFields() {
    static Registry<ScalarField, const FieldSettings&> registry = [] {
        Registry<ScalarField, const FieldSettings&> r;
        registerScalarFields(r);
        return r;
    }();
    return registry;
}

ScalarField::ScalarField(const FieldSettings& settings, double isoValue)
    : settings_(settings), iso_(isoValue) {}

int ScalarField::latticePositions(const LatticePatch& patch,
                                  FieldScratch& scratch,
                                  int multiple) const {
    const int n = patch.size();
    const int padded = (n + multiple - 1) / multiple * multiple;
    scratch.vx.resize(padded);
    scratch.vy.resize(padded);
    scratch.vz.resize(padded);
    const float c = static_cast<float>(settings_.cellSize());
    int v = 0;
    for (int k = 0; k < patch.count[2]; ++k) {
        // One rounding from the exact global index: the same vertex gets the same position
        // in every patch (coarse or fine) that contains it.
        const float z = c * static_cast<float>(patch.first[2] + patch.stride * k);
        for (int j = 0; j < patch.count[1]; ++j) {
            const float y = c * static_cast<float>(patch.first[1] + patch.stride * j);
            for (int i = 0; i < patch.count[0]; ++i, ++v) {
                scratch.vx[v] = c * static_cast<float>(patch.first[0] + patch.stride * i);
                scratch.vy[v] = y;
                scratch.vz[v] = z;
            }
        }
    }
    for (; v < padded; ++v) {
        scratch.vx[v] = scratch.vx[n - 1];
        scratch.vy[v] = scratch.vy[n - 1];
        scratch.vz[v] = scratch.vz[n - 1];
    }
    return padded;
}

void ScalarField::gatherCandidates(const ParticleGrid& grid,
                                   const LatticePatch& patch,
                                   double radius,
                                   FieldScratch& scratch) const {
    const double c = settings_.cellSize();
    double lo[3], hi[3];
    std::array<int, 3> clo{}, chi{};
    // A relative margin far above float rounding, so that every particle whose contribution
    // rounds to non-zero at some vertex of the patch is a candidate.
    const double r = radius * (1.0 + 1e-4) + 1e-7;
    for (int a = 0; a < 3; ++a) {
        lo[a] = c * patch.first[a];
        hi[a] = c * (patch.first[a] + patch.stride * (patch.count[a] - 1));
        clo[a] = static_cast<int>(std::floor((lo[a] - r) / grid.cellSize()));
        chi[a] = static_cast<int>(std::floor((hi[a] + r) / grid.cellSize()));
    }
    const float r2 = static_cast<float>(r * r);
    const float lx = static_cast<float>(lo[0]), ly = static_cast<float>(lo[1]),
                lz = static_cast<float>(lo[2]);
    const float hx = static_cast<float>(hi[0]), hy = static_cast<float>(hi[1]),
                hz = static_cast<float>(hi[2]);
    const float* px = grid.x();
    const float* py = grid.y();
    const float* pz = grid.z();
    auto& out = scratch.candidates;
    out.clear();
    grid.forEachRun(clo, chi, [&](std::uint32_t b, std::uint32_t e) {
#if defined(__AVX512F__)
        // Sixteen distance tests at once, the accepted indices compressed in order (the
        // grid pads its arrays, so the last load may run past e).
        const std::size_t at = out.size();
        out.resize(at + (e - b) + 16);
        std::uint32_t* dst = out.data() + at;
        const __m512i lane =
            _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        for (std::uint32_t s = b; s < e; s += 16) {
            const SimdF x = simdLoad(px + s), y = simdLoad(py + s), z = simdLoad(pz + s);
            const SimdF dx = simdMax(simdMax(lx - x, x - hx), SimdF{});
            const SimdF dy = simdMax(simdMax(ly - y, y - hy), SimdF{});
            const SimdF dz = simdMax(simdMax(lz - z, z - hz), SimdF{});
            const SimdF d2 = dx * dx + dy * dy + dz * dz;
            const __mmask16 valid =
                static_cast<__mmask16>(e - s >= 16 ? 0xffffu : ((1u << (e - s)) - 1u));
            const __mmask16 keep =
                _mm512_mask_cmp_ps_mask(valid, d2, _mm512_set1_ps(r2), _CMP_LE_OQ);
            const __m512i idx = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(s)), lane);
            _mm512_mask_compressstoreu_epi32(dst, keep, idx);
            dst += __builtin_popcount(keep);
        }
        out.resize(static_cast<std::size_t>(dst - out.data()));
#else
        for (std::uint32_t s = b; s < e; ++s) {
            const float dx = std::max({lx - px[s], 0.0f, px[s] - hx});
            const float dy = std::max({ly - py[s], 0.0f, py[s] - hy});
            const float dz = std::max({lz - pz[s], 0.0f, pz[s] - hz});
            if (dx * dx + dy * dy + dz * dz <= r2) {
                out.push_back(s);
            }
        }
#endif
    });
}

int ScalarField::candidatePositions(const ParticleGrid& grid,
                                    FieldScratch& scratch,
                                    const float* extra) const {
    const auto& cand = scratch.candidates;
    const int m = static_cast<int>(cand.size());
    for (int d = 0; d < (extra ? 4 : 3); ++d) {
        scratch.p[d].resize(m);
    }
    for (int c = 0; c < m; ++c) {
        const std::uint32_t s = cand[c];
        scratch.p[0][c] = grid.x()[s];
        scratch.p[1][c] = grid.y()[s];
        scratch.p[2][c] = grid.z()[s];
        if (extra) {
            scratch.p[3][c] = extra[s];
        }
    }
    return m;
}

std::vector<float> ScalarField::kernelWeightedVolumes(const ParticleGrid& grid, double h) const {
    const std::size_t n = grid.size();
    std::vector<float> a(n, 0.0f);
    const int reachCells = static_cast<int>(std::ceil(h / grid.cellSize()));
    const float invH = static_cast<float>(1.0 / h);
    const float* px = grid.x();
    const float* py = grid.y();
    const float* pz = grid.z();
    grid.forEachChunk(reachCells,
                      [&](std::uint32_t b, std::uint32_t e, const ParticleGrid::Candidates& c) {
                          const SimdF one = simdBroadcast(1.0f);
                          for (std::uint32_t s = b; s < e; ++s) {
                              SimdF sum{};
                              const float xi = px[s], yi = py[s], zi = pz[s];
                              for (int q = 0; q < c.padded; q += simdLanes) {
                                  const SimdF dx = simdLoad(c.x + q) - xi;
                                  const SimdF dy = simdLoad(c.y + q) - yi;
                                  const SimdF dz = simdLoad(c.z + q) - zi;
                                  const SimdF r = simdSqrt(dx * dx + dy * dy + dz * dz);
                                  sum += CubicSplineShape::w(simdMin(r * invH, one));
                              }
                              float total = 0.0f;
                              for (int l = 0; l < simdLanes; ++l) {
                                  total += sum[l];
                              }
                              // The particle itself is among the candidates, so total >= w(0) = 1.
                              a[s] = 1.0f / total;
                          }
                      });
    return a;
}

}  // namespace spindrift::surface
