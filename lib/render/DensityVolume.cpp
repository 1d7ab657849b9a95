#include "render/DensityVolume.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/Stopwatch.h"
#include "render/Environment.h"
#include "render/ShadowCache.h"
#include "render/VoxelGridData.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace spindrift::render {

namespace {

Vec3f expNeg(const Vec3f& sigma, float d) {
    return Vec3f(std::exp(-sigma.x() * d), std::exp(-sigma.y() * d), std::exp(-sigma.z() * d));
}

/// exp(x) for x <= 0 within 2e-6 relative (2^x as 2^floor(x) times a degree-5 polynomial on
/// [0, 1), the Cephes exp2f coefficients): half the cost of expf in the march's inner loop.
inline float expNegFast(float x) {
    x = std::max(x, -87.0f);
    const float y = x * std::numbers::log2e_v<float>;
    const float fi = std::floor(y);
    const float fr = y - fi;
    float p = 1.8775767e-3f;
    p = p * fr + 8.9893397e-3f;
    p = p * fr + 5.5826318e-2f;
    p = p * fr + 2.4015361e-1f;
    p = p * fr + 6.9315308e-1f;
    p = p * fr + 9.9999994e-1f;
    return p * std::bit_cast<float>(std::uint32_t(int(fi) + 127) << 23);
}

using Node = ShadowCache::Node;

/// What a march along a ray gathers (integrate's L, T and samples).
struct March {
    Vec3f L = Vec3f::Zero();
    Vec3f T = Vec3f::Ones();
    std::int64_t samples = 0;
};

}  // namespace

/// The state of a DensityVolume beyond its grid: the optical settings and the per-frame caches.
struct DensityVolume::Impl : VoxelGrid::Data {
    explicit Impl(openvdb::FloatGrid::Ptr g) : Data(withBuffersLoaded(std::move(g))) {}

    /// Delayed loading leaves voxel buffers on disk until first touched; the samplers read
    /// leaf buffers from many threads, so `grid`'s are all loaded first.
    static openvdb::FloatGrid::Ptr withBuffersLoaded(openvdb::FloatGrid::Ptr g) {
        g->tree().readNonresidentBuffers();
        return g;
    }

    VolumeSettings settings;
    Vec3f sigmaT = Vec3f::Zero();     // (absorption + scattering) per unit density, 1/m
    Vec3f sunSource = Vec3f::Zero();  // scattering * E_sun / (4 pi)
    Vec3f skySource = Vec3f::Zero();  // scattering * mean sky radiance
    bool grey = false;                // sigmaT the same in every channel (and > 0)
    double prepareSeconds = 0.0;

    ShadowCache cache;  // the density and the sun's path, per frame
    // With one node per voxel (and background 0) the nodes are the grid itself, dense, and the
    // march reads them instead of the tree, skipping bricks of brick^3 cells whose nodes are
    // all empty (their trilinear density is zero everywhere).
    bool dense = false;
    static constexpr int brickShift = 3;
    static constexpr int brick = 1 << brickShift;
    std::array<int, 3> nb = {0, 0, 0};
    // Per brick, x fastest: 0 where empty, else the step factor (a power of two) the march
    // takes from there.
    std::vector<std::uint8_t> brickStep;
    // Per brick: 0 where occupied, else the Chebyshev distance (in bricks, at most 255) to the
    // nearest occupied one, so that the march leaves a whole cube of empty bricks at once
    // (the "proximity clouds" of Cohen and Sheffer 1994).
    std::vector<std::uint8_t> brickEmpty;
    // World to node coordinates (index - lo, cell 1), an affine map: x = A p + b.
    Eigen::Matrix3d toNodeA = Eigen::Matrix3d::Identity();
    Eigen::Vector3d toNodeB = Eigen::Vector3d::Zero();

    std::size_t brickIndex(int I, int J, int K) const {
        return std::size_t(I) + std::size_t(nb[0]) * (std::size_t(J) + std::size_t(nb[1]) * K);
    }
    /// Calls f(x, y, z) for brick (I, J, K) and its neighbours (26 inside), x fastest.
    template <class F>
    void forNeighbourBricks(int I, int J, int K, F&& f) const {
        for (int z = std::max(K - 1, 0); z <= std::min(K + 1, nb[2] - 1); ++z) {
            for (int y = std::max(J - 1, 0); y <= std::min(J + 1, nb[1] - 1); ++y) {
                for (int x = std::max(I - 1, 0); x <= std::min(I + 1, nb[0] - 1); ++x) {
                    f(x, y, z);
                }
            }
        }
    }

    void buildCaches(bool shadows, const Vec3f& sunDirection);
    void buildBricks();
    void measureEmptyBricks();
    void mapWorldToNodes();
    /// The sun's transmittance `T` at index-space `x` from the cache; false where it says
    /// nothing (no shadows, or nothing in the way toward the sun).
    bool cachedSunTransmittance(const openvdb::Vec3d& x, Vec3f& T) const;
    /// The march through the dense nodes, and through the tree with steps of stepSize (its
    /// leaf spans for empty space): integrate's two ways.
    template <bool Grey>
    March marchDense(const Vec3f& origin, const Vec3f& dir, double tEnd, float u) const;
    March marchTree(const Vec3f& origin, const Vec3f& dir, double tEnd, float u) const;
};

DensityVolume::DensityVolume(std::unique_ptr<Impl> impl) : VoxelGrid(std::move(impl)) {}

DensityVolume::Impl& DensityVolume::impl() {
    return static_cast<Impl&>(data());
}

const DensityVolume::Impl& DensityVolume::impl() const {
    return static_cast<const Impl&>(data());
}

DensityVolume::~DensityVolume() = default;

std::unique_ptr<DensityVolume> DensityVolume::read(const std::filesystem::path& file,
                                                   const std::string& gridName) {
    const auto found = vdb::findGridFile(file, gridName, "run sphSurface");
    auto grid = vdb::readFloatGrid(found, gridName, "run sphSurface");
    return std::unique_ptr<DensityVolume>(
        new DensityVolume(std::make_unique<Impl>(std::move(grid))));
}

std::unique_ptr<DensityVolume> DensityVolume::fromDense(const Vec3f& origin,
                                                        float voxelSize,
                                                        const std::array<int, 3>& dims,
                                                        std::span<const float> values) {
    vdb::initialize();
    const std::size_t count = std::size_t(dims[0]) * dims[1] * dims[2];
    if (voxelSize <= 0.0f || dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || values.size() != count) {
        throw Error("density volume: expected a positive voxel size and " + std::to_string(count) +
                    " values, found " + std::to_string(values.size()));
    }
    auto grid = denseFloatGrid(origin, voxelSize, dims, values, 0.0f, openvdb::GRID_FOG_VOLUME,
                               [](auto& acc, const openvdb::Coord& ijk, float v) {
                                   if (v > 0.0f) {
                                       acc.setValue(ijk, v);
                                   }
                               });
    if (grid->activeVoxelCount() == 0) {
        throw Error("density volume: every value is zero");
    }
    return std::unique_ptr<DensityVolume>(
        new DensityVolume(std::make_unique<Impl>(std::move(grid))));
}

void DensityVolume::write(const std::filesystem::path& file, const std::string& gridName) const {
    writeGrid(file, gridName);
}

double DensityVolume::prepareSeconds() const {
    return impl().prepareSeconds;
}

void DensityVolume::prepare(const VolumeSettings& settings, const Environment& environment) {
    const auto t0 = std::chrono::steady_clock::now();
    Impl& m = impl();
    m.settings = settings;
    m.sigmaT = settings.absorption + settings.scattering;
    m.grey = m.sigmaT.x() > 0.0f && m.sigmaT.x() == m.sigmaT.y() && m.sigmaT.x() == m.sigmaT.z();
    m.sunSource = settings.scattering.cwiseProduct(environment.sunIrradiance()) /
                  (4.0f * std::numbers::pi_v<float>);
    m.skySource = settings.scattering.cwiseProduct(environment.skyMean());
    m.buildCaches(settings.shadows && m.sunSource.maxCoeff() > 0.0f, environment.sunDirection());
    m.prepareSeconds = secondsSince(t0);
}

void DensityVolume::Impl::buildCaches(bool shadows, const Vec3f& sunDirection) {
    cache.clear();
    dense = false;
    openvdb::CoordBBox b = grid->evalActiveVoxelBoundingBox();
    b.expand(1);  // the trilinear ramp beyond the outermost active voxels
    const openvdb::Vec3d extent = (b.max() - b.min()).asVec3d();
    int c = settings.shadowCellVoxels;
    if (c <= 0) {
        const double cells = (extent.x() + 1.0) * (extent.y() + 1.0) * (extent.z() + 1.0);
        c = std::max(1, int(std::ceil(std::cbrt(cells / double(1 << 24)))));
    }
    const bool denseGrid = c == 1 && grid->background() == 0.0f;
    if (!shadows && !denseGrid) {
        return;  // the tree alone: nothing to cache
    }
    cache.fill(*grid, b, c);
    if (denseGrid) {
        buildBricks();
        measureEmptyBricks();
        mapWorldToNodes();
        dense = true;
    }
    if (shadows) {
        cache.sweepSun(*grid, sunDirection, grey ? sigmaT.x() : 0.0f);
    }
}

void DensityVolume::Impl::buildBricks() {
    const std::array<int, 3>& n = cache.size();
    // A brick is occupied when any node of its cells' stencils, [brick I, brick (I + 1)],
    // holds density; its step factor is bounded by the densest node of it and its 26
    // neighbours (a long step may reach into the next brick).
    for (int a = 0; a < 3; ++a) {
        nb[a] = (n[a] - 2) / brick + 1;
    }
    const std::size_t bricks = std::size_t(nb[0]) * nb[1] * nb[2];
    std::vector<float> brickMax(bricks, 0.0f);
    parallelFor(0, std::int64_t(nb[1]) * nb[2], [&](std::int64_t jk) {
        const int J = int(jk % nb[1]);
        const int K = int(jk / nb[1]);
        for (int I = 0; I < nb[0]; ++I) {
            float top = 0.0f;
            for (int k = K * brick; k <= std::min(K * brick + brick, n[2] - 1); ++k) {
                for (int j = J * brick; j <= std::min(J * brick + brick, n[1] - 1); ++j) {
                    const Node* row = cache.nodes() + cache.node(0, j, k);
                    for (int i = I * brick; i <= std::min(I * brick + brick, n[0] - 1); ++i) {
                        top = std::max(top, row[i].rho);
                    }
                }
            }
            brickMax[brickIndex(I, J, K)] = top;
        }
    });
    const float stepDepth =
        sigmaT.maxCoeff() * float(settings.stepSize > 0.0f ? settings.stepSize : voxel);
    const int maxFactor = std::clamp(settings.maxStepFactor, 1, 64);
    brickStep.assign(bricks, 0);
    parallelFor(0, std::int64_t(nb[1]) * nb[2], [&](std::int64_t jk) {
        const int J = int(jk % nb[1]);
        const int K = int(jk / nb[1]);
        for (int I = 0; I < nb[0]; ++I) {
            if (!(brickMax[brickIndex(I, J, K)] > 0.0f)) {
                continue;
            }
            float top = 0.0f;
            forNeighbourBricks(I, J, K, [&](int x, int y, int z) {
                top = std::max(top, brickMax[brickIndex(x, y, z)]);
            });
            int f = 1;
            while (2 * f <= maxFactor && 2 * f * stepDepth * top <= settings.thinStepDepth) {
                f *= 2;
            }
            brickStep[brickIndex(I, J, K)] = std::uint8_t(f);
        }
    });
}

void DensityVolume::Impl::measureEmptyBricks() {
    const std::size_t bricks = std::size_t(nb[0]) * nb[1] * nb[2];
    brickEmpty.assign(bricks, 255);
    for (std::size_t q = 0; q < bricks; ++q) {
        if (brickStep[q]) {
            brickEmpty[q] = 0;
        }
    }
    // Min-filter passes over the 26 neighbours until nothing changes (a few dozen passes
    // over a few ten thousand bricks).
    for (bool changed = true; changed;) {
        changed = false;
        for (int K = 0; K < nb[2]; ++K) {
            for (int J = 0; J < nb[1]; ++J) {
                for (int I = 0; I < nb[0]; ++I) {
                    std::uint8_t& e = brickEmpty[brickIndex(I, J, K)];
                    forNeighbourBricks(I, J, K, [&](int x, int y, int z) {
                        const int near = brickEmpty[brickIndex(x, y, z)] + 1;
                        if (near < e) {
                            e = std::uint8_t(near);
                            changed = true;
                        }
                    });
                }
            }
        }
    }
}

void DensityVolume::Impl::mapWorldToNodes() {
    const openvdb::Vec3d& lo = cache.lo();
    const openvdb::math::MapBase& map = *grid->transform().baseMap();
    const openvdb::Vec3d b0 = map.applyInverseMap(openvdb::Vec3d(0.0)) - lo;
    toNodeB = Eigen::Vector3d(b0.x(), b0.y(), b0.z());
    for (int a = 0; a < 3; ++a) {
        openvdb::Vec3d e(0.0);
        e[a] = 1.0;
        const openvdb::Vec3d col = map.applyInverseMap(e) - lo - b0;
        toNodeA.col(a) = Eigen::Vector3d(col.x(), col.y(), col.z());
    }
}

bool DensityVolume::Impl::cachedSunTransmittance(const openvdb::Vec3d& x, Vec3f& T) const {
    float v = 0.0f;
    if (!cache.holdsSun() || !cache.sunAt(x, v)) {
        return false;
    }
    T = cache.sunIsTransmittance() ? Vec3f::Constant(v) : expNeg(sigmaT, v);
    return true;
}

float DensityVolume::density(const Vec3f& p) const {
    auto acc = data().grid->getConstUnsafeAccessor();
    return trilinear(acc, data().grid->worldToIndex(openvdb::Vec3d(p.x(), p.y(), p.z())));
}

Vec3f DensityVolume::sunTransmittance(const Vec3f& p) const {
    const Impl& m = impl();
    Vec3f T = Vec3f::Ones();
    m.cachedSunTransmittance(m.grid->worldToIndex(openvdb::Vec3d(p.x(), p.y(), p.z())), T);
    return T;
}

template <bool Grey>
March DensityVolume::Impl::marchDense(const Vec3f& origin,
                                      const Vec3f& dir,
                                      double tEnd,
                                      float u) const {
    March out;
    // The ray in node coordinates (index - lo, one node per voxel), parametrised as OpenVDB's
    // index-space rays are: unit direction, t = world distance / voxel size.
    const std::array<int, 3>& n = cache.size();
    const Eigen::Vector3d o = toNodeA * origin.cast<double>() + toNodeB;
    Eigen::Vector3d d = toNodeA * dir.cast<double>();
    const double len = d.norm();
    if (!(len > 0.0)) {
        return out;
    }
    d /= len;
    double ta = 0.0;
    double tb = tEnd * len;
    for (int a = 0; a < 3; ++a) {
        const double hi = double(n[a] - 1);
        if (d[a] == 0.0) {
            if (o[a] < 0.0 || o[a] > hi) {
                return out;
            }
            continue;
        }
        double t0 = -o[a] / d[a];
        double t1 = (hi - o[a]) / d[a];
        if (t0 > t1) {
            std::swap(t0, t1);
        }
        ta = std::max(ta, t0);
        tb = std::min(tb, t1);
    }
    if (!(ta <= tb)) {
        return out;
    }
    const double invD[3] = {1.0 / d[0], 1.0 / d[1], 1.0 / d[2]};  // inf where d is 0: unused
    const VolumeSettings& s = settings;
    const double step = s.stepSize > 0.0f ? double(s.stepSize) / voxel : 1.0;
    const float dtw = float(step * voxel);
    const double phase = s.jitter ? double(u) : 0.5;
    const bool adaptive = s.maxStepFactor > 1;
    const std::size_t sy = std::size_t(n[0]);
    const std::size_t sz = std::size_t(n[0]) * std::size_t(n[1]);
    const Node* base = cache.nodes();
    const bool cached = cache.holdsSun();
    const auto cellOf = [&](const double* g, int* i0) {
        for (int a = 0; a < 3; ++a) {
            i0[a] = std::clamp(int(g[a]), 0, n[a] - 2);
        }
        return std::size_t(i0[0] >> brickShift) +
               std::size_t(nb[0]) * (std::size_t(i0[1] >> brickShift) +
                                     std::size_t(nb[1]) * std::size_t(i0[2] >> brickShift));
    };
    // Grey media: L += T (1 - exp(-sigma rho dt)) (emission + sun T_sun + sky) / sigma, the
    // exact step with rho cancelled; these are the two constant vectors of that sum.
    const float sigma = sigmaT.x();
    const Vec3f K = Grey ? Vec3f((settings.emission + skySource) / sigma) : Vec3f::Zero();
    const Vec3f Ksun = Grey ? Vec3f(sunSource / sigma) : Vec3f::Zero();
    const float stepFactor = -sigma * dtw;
    // Accumulated in locals (L and T may alias anything the compiler cannot see through).
    float Lr = 0.0f;
    float Lg = 0.0f;
    float Lb = 0.0f;
    float Tr = 1.0f;  // the grey transmittance, or red's
    float Tg = 1.0f;
    float Tb = 1.0f;
    std::int64_t count = 0;
    // Steps are intervals [k, k + f) of one lattice along the ray (in units of `step`), each
    // sampled at k + f phase: with f = 1, the points (k + phase) step of the tree's march.
    auto k = std::int64_t(std::ceil(ta / step - phase));
    int next = 1;
    for (;;) {
        int f = next;
        while (f > 1 && double(k + f) * step > tb) {
            f /= 2;  // the last step ends at the surface
        }
        int i0[3];
        const double t = (double(k) + double(f) * phase) * step;
        if (t > tb) {
            break;
        }
        const double g[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
        const std::size_t b = cellOf(g, i0);
        if (const int e = brickEmpty[b]) {
            // The bricks within e - 1 of this one are empty: go on from the first lattice
            // point past the exit of that cube.
            double tExit = std::numeric_limits<double>::infinity();
            for (int a = 0; a < 3; ++a) {
                const int I = i0[a] >> brickShift;
                if (d[a] > 0.0) {
                    tExit = std::min(tExit, (double((I + e) << brickShift) - o[a]) * invD[a]);
                } else if (d[a] < 0.0) {
                    tExit = std::min(tExit, (double((I - e + 1) << brickShift) - o[a]) * invD[a]);
                }
            }
            k = std::max(k + 1, std::int64_t(std::ceil(tExit / step - phase)));
            next = 1;
            continue;
        }
        // The next step's factor: this brick's (bounded over its neighbours too, so it holds
        // wherever in them the next step begins).
        next = adaptive ? int(brickStep[b]) : 1;
        k += f;
        ++count;
        float w[3];
        for (int a = 0; a < 3; ++a) {
            w[a] = std::clamp(float(g[a] - i0[a]), 0.0f, 1.0f);
        }
        const Node* v = base + cache.node(i0[0], i0[1], i0[2]);
        const auto lerp3 = [&](auto field) {
            const float c00 = field(v[0]) + w[0] * (field(v[1]) - field(v[0]));
            const float c10 = field(v[sy]) + w[0] * (field(v[sy + 1]) - field(v[sy]));
            const float c01 = field(v[sz]) + w[0] * (field(v[sz + 1]) - field(v[sz]));
            const float c11 =
                field(v[sz + sy]) + w[0] * (field(v[sz + sy + 1]) - field(v[sz + sy]));
            const float c0 = c00 + w[1] * (c10 - c00);
            const float c1 = c01 + w[1] * (c11 - c01);
            return c0 + w[2] * (c1 - c0);
        };
        const float rho = lerp3([](const Node& x) { return x.rho; });
        if (rho <= 0.0f) {
            continue;
        }
        const float sun = cached ? lerp3([](const Node& x) { return x.sun; }) : 0.0f;
        if constexpr (Grey) {
            const float stepT = expNegFast(stepFactor * float(f) * rho);
            const float a = Tr * (1.0f - stepT);
            const float sunT = cached ? sun : 1.0f;
            Lr += a * (K.x() + sunT * Ksun.x());
            Lg += a * (K.y() + sunT * Ksun.y());
            Lb += a * (K.z() + sunT * Ksun.z());
            Tr *= stepT;
            if (Tr < s.cutoff) {
                break;
            }
        } else {
            const float dt = dtw * float(f);
            const Vec3f sig = sigmaT * rho;
            const Vec3f stepT = expNeg(sig, dt);
            const Vec3f sunL =
                cached ? Vec3f(sunSource.cwiseProduct(expNeg(sigmaT, sun))) : sunSource;
            const Vec3f source = rho * (settings.emission + sunL + skySource);
            // Exact for a constant source over the step; the limit dt where sigma = 0.
            const auto weight = [&](int c) {
                return sig[c] > 0.0f ? (1.0f - stepT[c]) / sig[c] : dt;
            };
            Lr += Tr * source[0] * weight(0);
            Lg += Tg * source[1] * weight(1);
            Lb += Tb * source[2] * weight(2);
            Tr *= stepT[0];
            Tg *= stepT[1];
            Tb *= stepT[2];
            if (std::max({Tr, Tg, Tb}) < s.cutoff) {
                break;
            }
        }
    }
    out.L = Vec3f(Lr, Lg, Lb);
    out.T = Grey ? Vec3f::Constant(Tr) : Vec3f(Tr, Tg, Tb);
    out.samples = count;
    return out;
}

March DensityVolume::Impl::marchTree(const Vec3f& origin,
                                     const Vec3f& dir,
                                     double tEnd,
                                     float u) const {
    March out;
    Vec3f& L = out.L;
    Vec3f& T = out.T;
    // Large grids: the tree's trilinear density, OpenVDB's leaf spans for empty space, the sun
    // from the coarser cache.
    VdbIntersector inter(*intersector);  // shallow copy with its own accessor
    const VdbRay ray(openvdb::Vec3d(origin.x(), origin.y(), origin.z()),
                     openvdb::Vec3d(dir.x(), dir.y(), dir.z()), 0.0, tEnd);
    if (!inter.setWorldRay(ray)) {
        return out;
    }
    auto acc = grid->getConstUnsafeAccessor();
    const VolumeSettings& s = settings;
    // Index-space ray times are world times / voxel size (uniform voxels).
    const double step = s.stepSize > 0.0f ? double(s.stepSize) / voxel : 1.0;
    const float dtw = float(step * voxel);
    const double phase = s.jitter ? double(u) : 0.5;
    std::int64_t count = 0;
    double t0 = 0.0;
    double t1 = 0.0;
    while (inter.march(t0, t1)) {
        for (double t = (std::ceil(t0 / step - phase) + phase) * step; t <= t1; t += step) {
            ++count;
            const openvdb::Vec3d x = inter.getIndexPos(t);
            const float rho = trilinear(acc, x);
            if (rho <= 0.0f) {
                continue;
            }
            const Vec3f sigma = sigmaT * rho;
            const Vec3f stepT = expNeg(sigma, dtw);
            Vec3f sun = sunSource;
            Vec3f sunT;
            if (cachedSunTransmittance(x, sunT)) {
                sun = sun.cwiseProduct(sunT);
            }
            const Vec3f source = rho * (s.emission + sun + skySource);
            for (int c = 0; c < 3; ++c) {
                // Exact for a constant source over the step; the limit dtw where sigma = 0.
                const float w = sigma[c] > 0.0f ? (1.0f - stepT[c]) / sigma[c] : dtw;
                L[c] += T[c] * source[c] * w;
            }
            T = T.cwiseProduct(stepT);
            if (T.maxCoeff() < s.cutoff) {
                out.samples = count;
                return out;
            }
        }
    }
    out.samples = count;
    return out;
}

void DensityVolume::integrate(const Vec3f& origin,
                              const Vec3f& dir,
                              float tMax,
                              float u,
                              Vec3f& L,
                              Vec3f& T,
                              std::int64_t& samples) const {
    const Impl& m = impl();
    L.setZero();
    T.setOnes();
    const double tEnd = std::isfinite(tMax) ? double(tMax) : std::numeric_limits<double>::max();
    if (tEnd <= 0.0) {
        return;
    }
    const March r = !m.dense ? m.marchTree(origin, dir, tEnd, u)
                    : m.grey ? m.marchDense<true>(origin, dir, tEnd, u)
                             : m.marchDense<false>(origin, dir, tEnd, u);
    L = r.L;
    T = r.T;
    samples += r.samples;
}

}  // namespace spindrift::render
