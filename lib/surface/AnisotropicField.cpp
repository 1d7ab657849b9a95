#include "surface/AnisotropicField.h"

#include "core/Parallel.h"
#include "surface/KernelShape.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace spindrift::surface {

namespace {

// Smallest stretch t_k allowed: keeps G bounded for degenerate neighbourhoods.
constexpr float minStretch = 0.25f;

}  // namespace

AnisotropicField::AnisotropicField(const FieldSettings& settings,
                                   double isoValue,
                                   const Parameters& p)
    : ScalarField(settings, isoValue)
    , p_(p)
    // Until prepare() knows the kernels: the longest allowed axis plus the largest centre
    // shift (lambda R_a), a bound the grid's margin can be sized with.
    , reach_(settings.kernelRadius() * (p.maxStretch + p.smoothing * p.smoothingRadius)) {}

AnisotropicField::Kernel AnisotropicField::kernel(std::size_t s) const {
    Kernel k{};
    k.cx = cx_[s];
    k.cy = cy_[s];
    k.cz = cz_[s];
    for (int a = 0; a < 6; ++a) {
        k.g[a] = g_[a][s];
    }
    k.amplitude = amp_[s];
    k.stretch = reachOf_[s] / static_cast<float>(settings_.kernelRadius());
    return k;
}

void AnisotropicField::prepare(const ParticleGrid& grid) {
    const double h = settings_.kernelRadius();
    const std::size_t n = grid.size();
    const std::vector<float> aIso = kernelWeightedVolumes(grid, h);
    const double ra = p_.neighbourhoodRadius * h;
    const float ra2 = static_cast<float>(ra * ra);
    const float invRa = static_cast<float>(1.0 / ra);
    const double rs = p_.smoothingRadius * h;
    const float invRs = static_cast<float>(1.0 / rs);
    // 1 / covariance of a uniformly filled ball under w = 1 - (r / R_a)^3 (0.15 R_a^2).
    const float ks = static_cast<float>(1.0 / (0.15 * ra * ra));
    const float lambda = static_cast<float>(p_.smoothing);
    const float kr = static_cast<float>(p_.kr), kn = static_cast<float>(p_.kn);
    const float tMax = static_cast<float>(p_.maxStretch);
    const float invH = static_cast<float>(1.0 / h);

    cx_.assign(n, 0.0f);
    cy_.assign(n, 0.0f);
    cz_.assign(n, 0.0f);
    amp_.assign(n, 0.0f);
    reachOf_.assign(n, 0.0f);
    for (auto& g : g_) {
        g.assign(n, 0.0f);
    }

    const int reachCells = static_cast<int>(std::ceil(std::max(ra, rs) / grid.cellSize()));
    const float* px = grid.x();
    const float* py = grid.y();
    const float* pz = grid.z();
    grid.forEachChunk(
        reachCells, [&](std::uint32_t b, std::uint32_t e, const ParticleGrid::Candidates& cand) {
            for (std::uint32_t s = b; s < e; ++s) {
                const float xi = px[s], yi = py[s], zi = pz[s];
                // Sums of w, w d, w d d^T with d = x_j - x_i, the neighbour count, and the
                // smoothing weights' w_s, w_s d.
                SimdF acc[15] = {};
                for (int c = 0; c < cand.padded; c += simdLanes) {
                    const SimdF dx = simdLoad(cand.x + c) - xi;
                    const SimdF dy = simdLoad(cand.y + c) - yi;
                    const SimdF dz = simdLoad(cand.z + c) - zi;
                    const SimdF r2 = dx * dx + dy * dy + dz * dz;
                    const SimdI in = r2 < ra2;
                    const SimdF q = simdMin(simdSqrt(r2) * invRa, simdBroadcast(1.0f));
                    const SimdF wt = simdSelect(in, 1.0f - q * q * q, SimdF{});
                    acc[0] += wt;
                    acc[1] += wt * dx;
                    acc[2] += wt * dy;
                    acc[3] += wt * dz;
                    acc[4] += wt * dx * dx;
                    acc[5] += wt * dy * dy;
                    acc[6] += wt * dz * dz;
                    acc[7] += wt * dx * dy;
                    acc[8] += wt * dx * dz;
                    acc[9] += wt * dy * dz;
                    acc[10] += simdSelect(in, simdBroadcast(1.0f), SimdF{});
                    const SimdF qs = simdMin(simdSqrt(r2) * invRs, simdBroadcast(1.0f));
                    const SimdF ws = 1.0f - qs * qs * qs;
                    acc[11] += ws;
                    acc[12] += ws * dx;
                    acc[13] += ws * dy;
                    acc[14] += ws * dz;
                }
                double sum[15];
                for (int a = 0; a < 15; ++a) {
                    sum[a] = 0.0;
                    for (int l = 0; l < simdLanes; ++l) {
                        sum[a] += acc[a][l];
                    }
                }
                // The particle itself has w = 1, so sum[0] >= 1.
                const double inv = 1.0 / sum[0];
                const double mx = sum[1] * inv, my = sum[2] * inv, mz = sum[3] * inv;
                Eigen::Matrix3d cov;
                cov(0, 0) = sum[4] * inv - mx * mx;
                cov(1, 1) = sum[5] * inv - my * my;
                cov(2, 2) = sum[6] * inv - mz * mz;
                cov(0, 1) = cov(1, 0) = sum[7] * inv - mx * my;
                cov(0, 2) = cov(2, 0) = sum[8] * inv - mx * mz;
                cov(1, 2) = cov(2, 1) = sum[9] * inv - my * mz;
                const int neighbours = static_cast<int>(sum[10]) - 1;

                Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
                double t[3] = {kn, kn, kn};
                if (neighbours > p_.minNeighbours) {
                    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
                    es.computeDirect(cov);
                    rot = es.eigenvectors();
                    // Eigen sorts ascending: sigma_1 (largest) is the last.
                    const double s1 = std::max(es.eigenvalues()(2), 0.0);
                    for (int a = 0; a < 3; ++a) {
                        const double sa = std::max(es.eigenvalues()(a), s1 / kr);
                        t[a] = std::clamp(ks * sa, double(minStretch), double(tMax));
                    }
                }
                const Eigen::Vector3d invT(1.0 / t[0], 1.0 / t[1], 1.0 / t[2]);
                const Eigen::Matrix3d g = invH * rot * invT.asDiagonal() * rot.transpose();
                g_[0][s] = static_cast<float>(g(0, 0));
                g_[1][s] = static_cast<float>(g(1, 1));
                g_[2][s] = static_cast<float>(g(2, 2));
                g_[3][s] = static_cast<float>(g(0, 1));
                g_[4][s] = static_cast<float>(g(0, 2));
                g_[5][s] = static_cast<float>(g(1, 2));
                // V 8 / pi det(G) = (V 8 / (pi h^3)) / (t1 t2 t3).
                amp_[s] = static_cast<float>(aIso[s] / (t[0] * t[1] * t[2]));
                reachOf_[s] = static_cast<float>(h * std::max({t[0], t[1], t[2]}));
                // The particle itself has w_s = 1, so sum[11] >= 1.
                const double invS = 1.0 / sum[11];
                cx_[s] = static_cast<float>(xi + lambda * sum[12] * invS);
                cy_[s] = static_cast<float>(yi + lambda * sum[13] * invS);
                cz_[s] = static_cast<float>(zi + lambda * sum[14] * invS);
            }
        });

    float shift = 0.0f, far = 0.0f;
    for (std::size_t s = 0; s < n; ++s) {
        const float dx = cx_[s] - px[s], dy = cy_[s] - py[s], dz = cz_[s] - pz[s];
        shift = std::max(shift, std::sqrt(dx * dx + dy * dy + dz * dz));
        far = std::max(far, reachOf_[s]);
    }
    maxShift_ = shift;
    reach_ = static_cast<double>(far) + shift;
}

void AnisotropicField::evaluate(const ParticleGrid& grid,
                                const LatticePatch& patch,
                                FieldScratch& scratch,
                                float* out) const {
    const int n = patch.size();
    const int padded = latticePositions(patch, scratch);
    gatherCandidates(grid, patch, reach_, scratch);
    // Keep those whose own stretched kernel reaches the patch's box.
    const double c = settings_.cellSize();
    float lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = static_cast<float>(c * patch.first[a]);
        hi[a] = static_cast<float>(c * (patch.first[a] + patch.stride * (patch.count[a] - 1)));
    }
    for (auto& v : scratch.p) {
        v.clear();
    }
    for (const std::uint32_t s : scratch.candidates) {
        const float dx = std::max({lo[0] - cx_[s], 0.0f, cx_[s] - hi[0]});
        const float dy = std::max({lo[1] - cy_[s], 0.0f, cy_[s] - hi[1]});
        const float dz = std::max({lo[2] - cz_[s], 0.0f, cz_[s] - hi[2]});
        const float r = reachOf_[s] * 1.0001f + 1e-7f;
        if (dx * dx + dy * dy + dz * dz > r * r) {
            continue;
        }
        scratch.p[0].push_back(cx_[s]);
        scratch.p[1].push_back(cy_[s]);
        scratch.p[2].push_back(cz_[s]);
        scratch.p[3].push_back(amp_[s]);
        for (int a = 0; a < 6; ++a) {
            scratch.p[4 + a].push_back(g_[a][s]);
        }
    }
    const int m = static_cast<int>(scratch.p[0].size());
    auto& acc = scratch.acc[0];
    acc.resize(padded);
    const SimdF one = simdBroadcast(1.0f);
    const auto& P = scratch.p;
    for (int v = 0; v < padded; v += simdLanes) {
        const SimdF x = simdLoad(&scratch.vx[v]), y = simdLoad(&scratch.vy[v]),
                    z = simdLoad(&scratch.vz[v]);
        SimdF sum{};
        for (int j = 0; j < m; ++j) {
            const SimdF dx = x - P[0][j], dy = y - P[1][j], dz = z - P[2][j];
            const SimdF gx = P[4][j] * dx + P[7][j] * dy + P[8][j] * dz;
            const SimdF gy = P[7][j] * dx + P[5][j] * dy + P[9][j] * dz;
            const SimdF gz = P[8][j] * dx + P[9][j] * dy + P[6][j] * dz;
            const SimdF q = simdMin(simdSqrt(gx * gx + gy * gy + gz * gz), one);
            sum += P[3][j] * CubicSplineShape::w(q);
        }
        simdStore(&acc[v], sum);
    }
    const float iso = static_cast<float>(iso_);
    for (int i = 0; i < n; ++i) {
        out[i] = iso - acc[i];
    }
}

float AnisotropicField::fog(float g) const {
    return std::clamp(static_cast<float>(iso_) - g, 0.0f, 1.0f);
}

}  // namespace spindrift::surface
