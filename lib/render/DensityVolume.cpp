#include "render/DensityVolume.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/Stopwatch.h"
#include "render/Environment.h"
#include "render/VoxelGridData.h"

#include <openvdb/tools/Interpolation.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace spindrift::render {

namespace {

using Accessor = openvdb::FloatGrid::ConstUnsafeAccessor;
using Leaf = openvdb::FloatTree::LeafNodeType;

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

/// Trilinear interpolation at index position x, the value of OpenVDB's BoxSampler, read
/// straight from the leaf's voxel buffer when the 2x2x2 stencil lies inside one leaf (for
/// (7/8)^3 of the positions), else through BoxSampler. Without a leaf there, the stencil
/// lies in one tile (or the background) and has its constant value.
float trilinear(Accessor& acc, const openvdb::Vec3d& x) {
    const openvdb::Coord ijk(int(std::floor(x.x())), int(std::floor(x.y())),
                             int(std::floor(x.z())));
    const int lx = ijk.x() & int(Leaf::DIM - 1);
    const int ly = ijk.y() & int(Leaf::DIM - 1);
    const int lz = ijk.z() & int(Leaf::DIM - 1);
    if (lx == int(Leaf::DIM - 1) || ly == int(Leaf::DIM - 1) || lz == int(Leaf::DIM - 1)) {
        return openvdb::tools::BoxSampler::sample(acc, x);
    }
    const Leaf* leaf = acc.probeConstLeaf(ijk);
    if (!leaf) {
        return acc.getValue(ijk);
    }
    const float* v = leaf->buffer().data() + ((lx << 6) | (ly << 3) | lz);
    const float fx = float(x.x() - ijk.x());
    const float fy = float(x.y() - ijk.y());
    const float fz = float(x.z() - ijk.z());
    // Offsets: +1 in z, +8 in y, +64 in x (LeafNode::coordToOffset).
    const float c00 = v[0] + fz * (v[1] - v[0]);
    const float c01 = v[8] + fz * (v[9] - v[8]);
    const float c10 = v[64] + fz * (v[65] - v[64]);
    const float c11 = v[72] + fz * (v[73] - v[72]);
    const float c0 = c00 + fy * (c01 - c00);
    const float c1 = c10 + fy * (c11 - c10);
    return c0 + fx * (c1 - c0);
}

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

    // Per-frame cache on nodes lo + cell * (i, j, k) in index space: the density and, with
    // shadows, the optical depth toward the sun tau (m), or for grey media the sun's
    // transmittance exp(-sigma_t tau) itself, interleaved so that one trilinear stencil reads
    // both.
    struct Node {
        float rho;
        float sun;
    };
    std::array<int, 3> n = {0, 0, 0};
    openvdb::Vec3d lo{0.0};
    double cell = 1.0;
    std::unique_ptr<Node[]> nodes;
    std::size_t capacity = 0;                   // nodes allocated (kept from frame to frame)
    bool cached = false;                        // nodes hold the sun's path (shadows on)
    bool sunIsT = false;                        // Node::sun is the transmittance, not tau
    openvdb::Vec3d sunIndexDir{0.0, 0.0, 1.0};  // unit, index space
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

    void buildCache(bool shadows, const Vec3f& sunDirection);
    void fillDense(const openvdb::CoordBBox& b);
    void sweepSun(const Vec3f& sunDirection);
    /// The cached sun value (Node::sun, trilinear) at index-space `x`; false where the path
    /// toward the sun never meets the cache (nothing in the way).
    bool cachedSun(openvdb::Vec3d x, float& value) const;
    /// The march through the dense nodes; see integrate.
    template <bool Grey>
    void marchDense(const Vec3f& origin,
                    const Vec3f& dir,
                    double tEnd,
                    float u,
                    Vec3f& L,
                    Vec3f& T,
                    std::int64_t& samples) const;

    std::size_t node(int i, int j, int k) const {
        return std::size_t(i) +
               std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
    }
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
    m.buildCache(settings.shadows && m.sunSource.maxCoeff() > 0.0f, environment.sunDirection());
    m.prepareSeconds = secondsSince(t0);
}

void DensityVolume::Impl::buildCache(bool shadows, const Vec3f& sunDirection) {
    cached = false;
    sunIsT = false;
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
    cell = c;
    lo = b.min().asVec3d();
    for (int a = 0; a < 3; ++a) {
        n[a] = int(std::ceil(extent[a] / cell)) + 1;
    }
    const std::size_t total = std::size_t(n[0]) * n[1] * n[2];
    if (total > capacity) {
        // Not value-initialised: every node is written below, by the thread that will use its
        // pages (zeroing the buffer first cost a tenth of the volume's time in page faults).
        nodes.reset(new Node[total]);
        capacity = total;
    }
    if (c == 1) {
        fillDense(b);
    } else {
        parallelFor(0, std::int64_t(n[1]) * n[2], [&](std::int64_t jk) {
            auto acc = grid->getConstUnsafeAccessor();
            const int j = int(jk % n[1]);
            const int k = int(jk / n[1]);
            for (int i = 0; i < n[0]; ++i) {
                nodes[node(i, j, k)] = {trilinear(acc, lo + cell * openvdb::Vec3d(i, j, k)), 0.0f};
            }
        });
    }
    if (denseGrid) {
        // A brick is occupied when any node of its cells' stencils, [brick I, brick (I + 1)],
        // holds density; its step factor is bounded by the densest node of it and its 26
        // neighbours (a long step may reach into the next brick).
        for (int a = 0; a < 3; ++a) {
            nb[a] = (n[a] - 2) / brick + 1;
        }
        const std::size_t bricks = std::size_t(nb[0]) * nb[1] * nb[2];
        std::vector<float> brickMax(bricks, 0.0f);
        const auto brickIndex = [&](int I, int J, int K) {
            return std::size_t(I) + std::size_t(nb[0]) * (std::size_t(J) + std::size_t(nb[1]) * K);
        };
        parallelFor(0, std::int64_t(nb[1]) * nb[2], [&](std::int64_t jk) {
            const int J = int(jk % nb[1]);
            const int K = int(jk / nb[1]);
            for (int I = 0; I < nb[0]; ++I) {
                float top = 0.0f;
                for (int k = K * brick; k <= std::min(K * brick + brick, n[2] - 1); ++k) {
                    for (int j = J * brick; j <= std::min(J * brick + brick, n[1] - 1); ++j) {
                        const Node* row = nodes.get() + node(0, j, k);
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
                for (int z = std::max(K - 1, 0); z <= std::min(K + 1, nb[2] - 1); ++z) {
                    for (int y = std::max(J - 1, 0); y <= std::min(J + 1, nb[1] - 1); ++y) {
                        for (int x = std::max(I - 1, 0); x <= std::min(I + 1, nb[0] - 1); ++x) {
                            top = std::max(top, brickMax[brickIndex(x, y, z)]);
                        }
                    }
                }
                int f = 1;
                while (2 * f <= maxFactor && 2 * f * stepDepth * top <= settings.thinStepDepth) {
                    f *= 2;
                }
                brickStep[brickIndex(I, J, K)] = std::uint8_t(f);
            }
        });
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
                        for (int z = std::max(K - 1, 0); z <= std::min(K + 1, nb[2] - 1); ++z) {
                            for (int y = std::max(J - 1, 0); y <= std::min(J + 1, nb[1] - 1); ++y) {
                                for (int x = std::max(I - 1, 0); x <= std::min(I + 1, nb[0] - 1);
                                     ++x) {
                                    const int near = brickEmpty[brickIndex(x, y, z)] + 1;
                                    if (near < e) {
                                        e = std::uint8_t(near);
                                        changed = true;
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        const openvdb::math::MapBase& map = *grid->transform().baseMap();
        const openvdb::Vec3d b0 = map.applyInverseMap(openvdb::Vec3d(0.0)) - lo;
        toNodeB = Eigen::Vector3d(b0.x(), b0.y(), b0.z());
        for (int a = 0; a < 3; ++a) {
            openvdb::Vec3d e(0.0);
            e[a] = 1.0;
            const openvdb::Vec3d col = map.applyInverseMap(e) - lo - b0;
            toNodeA.col(a) = Eigen::Vector3d(col.x(), col.y(), col.z());
        }
        dense = true;
    }
    if (shadows) {
        sweepSun(sunDirection);
        cached = true;
        if (grey) {
            // Grey media: one transmittance for every channel, so store it instead of tau and
            // the march interpolates it instead of taking an exponential per sample.
            const float sigma = sigmaT.x();
            parallelFor(0, std::int64_t(total), [&](std::int64_t id) {
                nodes[std::size_t(id)].sun = std::exp(-sigma * nodes[std::size_t(id)].sun);
            });
            sunIsT = true;
        }
    }
}

void DensityVolume::Impl::fillDense(const openvdb::CoordBBox& b) {
    // Leaf-aligned blocks over the box: a block holds a leaf (copied voxel by voxel, inactive
    // ones too, as the tree's sampler reads them) or lies inside one tile (its value when active,
    // else 0: empty).
    constexpr int D = int(Leaf::DIM);
    const openvdb::Coord first(b.min().x() & ~(D - 1), b.min().y() & ~(D - 1),
                               b.min().z() & ~(D - 1));
    int blocks[3];
    for (int a = 0; a < 3; ++a) {
        blocks[a] = (b.max()[a] - first[a]) / D + 1;
    }
    const openvdb::Coord bmin = b.min();
    parallelFor(0, std::int64_t(blocks[1]) * blocks[2], [&](std::int64_t jk) {
        auto acc = grid->getConstUnsafeAccessor();
        const int by = int(jk % blocks[1]);
        const int bz = int(jk / blocks[1]);
        for (int bx = 0; bx < blocks[0]; ++bx) {
            const openvdb::Coord o = first + openvdb::Coord(bx * D, by * D, bz * D);
            // The block's voxels inside the box, in node coordinates (voxel - bmin).
            int q0[3];
            int q1[3];
            for (int a = 0; a < 3; ++a) {
                q0[a] = std::max(o[a], bmin[a]) - bmin[a];
                q1[a] = std::min(o[a] + D, bmin[a] + n[a]) - bmin[a];
            }
            const Leaf* leaf = acc.probeConstLeaf(o);
            const float tile = leaf || !acc.isValueOn(o) ? 0.0f : acc.getValue(o);
            for (int k = q0[2]; k < q1[2]; ++k) {
                for (int j = q0[1]; j < q1[1]; ++j) {
                    Node* row = nodes.get() + node(0, j, k);
                    if (!leaf) {
                        for (int i = q0[0]; i < q1[0]; ++i) {
                            row[i] = {tile, 0.0f};
                        }
                        continue;
                    }
                    const int ly = j + bmin[1] - o[1];
                    const int lz = k + bmin[2] - o[2];
                    const float* v = leaf->buffer().data() + ((ly << 3) | lz);
                    for (int i = q0[0]; i < q1[0]; ++i) {
                        row[i] = {v[(i + bmin[0] - o[0]) << 6], 0.0f};
                    }
                }
            }
        }
    });
}

void DensityVolume::Impl::sweepSun(const Vec3f& sunDirection) {
    const auto s = grid->transform().baseMap()->applyInverseJacobian(
        openvdb::Vec3d(sunDirection.x(), sunDirection.y(), sunDirection.z()));
    sunIndexDir = s.unit();
    int a = 0;
    for (int q = 1; q < 3; ++q) {
        if (std::abs(sunIndexDir[q]) > std::abs(sunIndexDir[a])) {
            a = q;
        }
    }
    const std::size_t stride[3] = {1, std::size_t(n[0]), std::size_t(n[0]) * std::size_t(n[1])};
    // The inner loop runs along the slice's axis of smaller stride (x unless x is axis a).
    int b1 = (a + 1) % 3;
    int b2 = (a + 2) % 3;
    if (stride[b1] > stride[b2]) {
        std::swap(b1, b2);
    }
    const double sa = std::abs(sunIndexDir[a]);
    const int up = sunIndexDir[a] > 0.0 ? 1 : -1;
    // One slice upstream: a step of `cell` along axis a is this far (m) along the sun ray and
    // shifts the other axes by these many cells: the same bilinear weights for every node.
    const float dist = float(cell * voxel / sa);
    const double shift1 = sunIndexDir[b1] / sa;
    const double shift2 = sunIndexDir[b2] / sa;
    const int f1 = int(std::floor(shift1));
    const int f2 = int(std::floor(shift2));
    const float w1 = float(shift1 - f1);
    const float w2 = float(shift2 - f2);
    const auto at = [&](int ia, int i1, int i2) {
        return std::size_t(ia) * stride[a] + std::size_t(i1) * stride[b1] +
               std::size_t(i2) * stride[b2];
    };
    const int firstSlice = up > 0 ? n[a] - 1 : 0;
    const int last = up > 0 ? -1 : n[a];
    // The first slice (upstream end) sees only itself: half a step of its own density.
    for (int i2 = 0; i2 < n[b2]; ++i2) {
        for (int i1 = 0; i1 < n[b1]; ++i1) {
            Node& v = nodes[at(firstSlice, i1, i2)];
            v.sun = 0.5f * dist * v.rho;
        }
    }
    // A parallel loop per slice pays a barrier per slice, which on a loaded machine waits for
    // a descheduled thread: small slices go serially.
    const bool parallel = std::size_t(n[b1]) * std::size_t(n[b2]) >= 16384;
    for (int q = firstSlice - up; q != last; q -= up) {
        const int upstream = q + up;
        const auto row = [&](std::int64_t i2) {
            for (int i1 = 0; i1 < n[b1]; ++i1) {
                float tauUp = 0.0f;
                float rhoUp = 0.0f;
                for (int d2 = 0; d2 < 2; ++d2) {
                    const int j2 = int(i2) + f2 + d2;
                    if (j2 < 0 || j2 >= n[b2]) {
                        continue;  // outside the cache: no density, nothing toward the sun
                    }
                    for (int d1 = 0; d1 < 2; ++d1) {
                        const int j1 = i1 + f1 + d1;
                        if (j1 < 0 || j1 >= n[b1]) {
                            continue;
                        }
                        const float w = (d1 ? w1 : 1.0f - w1) * (d2 ? w2 : 1.0f - w2);
                        const Node& v = nodes[at(upstream, j1, j2)];
                        tauUp += w * v.sun;
                        rhoUp += w * v.rho;
                    }
                }
                Node& v = nodes[at(q, i1, int(i2))];
                v.sun = tauUp + 0.5f * dist * (v.rho + rhoUp);
            }
        };
        if (parallel) {
            parallelFor(0, n[b2], row);
        } else {
            for (int i2 = 0; i2 < n[b2]; ++i2) {
                row(i2);
            }
        }
    }
}

bool DensityVolume::Impl::cachedSun(openvdb::Vec3d x, float& value) const {
    openvdb::Vec3d g = (x - lo) / cell;
    // Outside the cache there is no density: move toward the sun to where the cache begins.
    const openvdb::Vec3d s = sunIndexDir;
    double tEnter = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double hi = double(n[a] - 1);
        if (g[a] < 0.0 || g[a] > hi) {
            if (s[a] == 0.0) {
                return false;
            }
            const double target = g[a] < 0.0 ? 0.0 : hi;
            const double t = (target - g[a]) / s[a];
            if (t < 0.0) {
                return false;  // the sun is on the far side: the path never meets the volume
            }
            tEnter = std::max(tEnter, t);
        }
    }
    if (tEnter > 0.0) {
        g += s * tEnter;
        for (int a = 0; a < 3; ++a) {
            if (g[a] < -1e-6 || g[a] > double(n[a] - 1) + 1e-6) {
                return false;  // the path passes beside the cache
            }
        }
    }
    // Every axis has at least 3 nodes (the box is padded by a voxel on each side), so the
    // 2 x 2 x 2 stencil starting at i0 <= n - 2 stays inside.
    int i0[3];
    float w[3];
    for (int a = 0; a < 3; ++a) {
        const double c = std::clamp(g[a], 0.0, double(n[a] - 1));
        i0[a] = std::min(int(c), n[a] - 2);
        w[a] = float(c - i0[a]);
    }
    const std::size_t sy = std::size_t(n[0]);
    const std::size_t sz = std::size_t(n[0]) * std::size_t(n[1]);
    const Node* v = nodes.get() + node(i0[0], i0[1], i0[2]);
    const float c00 = v[0].sun + w[0] * (v[1].sun - v[0].sun);
    const float c10 = v[sy].sun + w[0] * (v[sy + 1].sun - v[sy].sun);
    const float c01 = v[sz].sun + w[0] * (v[sz + 1].sun - v[sz].sun);
    const float c11 = v[sz + sy].sun + w[0] * (v[sz + sy + 1].sun - v[sz + sy].sun);
    const float c0 = c00 + w[1] * (c10 - c00);
    const float c1 = c01 + w[1] * (c11 - c01);
    value = c0 + w[2] * (c1 - c0);
    return true;
}

float DensityVolume::density(const Vec3f& p) const {
    auto acc = data().grid->getConstUnsafeAccessor();
    return trilinear(acc, data().grid->worldToIndex(openvdb::Vec3d(p.x(), p.y(), p.z())));
}

Vec3f DensityVolume::sunTransmittance(const Vec3f& p) const {
    const Impl& m = impl();
    float v = 0.0f;
    if (!m.cached || !m.cachedSun(m.grid->worldToIndex(openvdb::Vec3d(p.x(), p.y(), p.z())), v)) {
        return Vec3f::Ones();
    }
    return m.sunIsT ? Vec3f::Constant(v) : expNeg(m.sigmaT, v);
}

template <bool Grey>
void DensityVolume::Impl::marchDense(const Vec3f& origin,
                                     const Vec3f& dir,
                                     double tEnd,
                                     float u,
                                     Vec3f& L,
                                     Vec3f& T,
                                     std::int64_t& samples) const {
    // The ray in node coordinates (index - lo, one node per voxel), parametrised as OpenVDB's
    // index-space rays are: unit direction, t = world distance / voxel size.
    const Eigen::Vector3d o = toNodeA * origin.cast<double>() + toNodeB;
    Eigen::Vector3d d = toNodeA * dir.cast<double>();
    const double len = d.norm();
    if (!(len > 0.0)) {
        return;
    }
    d /= len;
    double ta = 0.0;
    double tb = tEnd * len;
    for (int a = 0; a < 3; ++a) {
        const double hi = double(n[a] - 1);
        if (d[a] == 0.0) {
            if (o[a] < 0.0 || o[a] > hi) {
                return;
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
        return;
    }
    const double invD[3] = {1.0 / d[0], 1.0 / d[1], 1.0 / d[2]};  // inf where d is 0: unused
    const VolumeSettings& s = settings;
    const double step = s.stepSize > 0.0f ? double(s.stepSize) / voxel : 1.0;
    const float dtw = float(step * voxel);
    const double phase = s.jitter ? double(u) : 0.5;
    const bool adaptive = s.maxStepFactor > 1;
    const std::size_t sy = std::size_t(n[0]);
    const std::size_t sz = std::size_t(n[0]) * std::size_t(n[1]);
    const Node* base = nodes.get();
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
        const Node* v = base + node(i0[0], i0[1], i0[2]);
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
    L = Vec3f(Lr, Lg, Lb);
    T = Grey ? Vec3f::Constant(Tr) : Vec3f(Tr, Tg, Tb);
    samples += count;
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
    if (m.dense) {
        if (m.grey) {
            m.marchDense<true>(origin, dir, tEnd, u, L, T, samples);
        } else {
            m.marchDense<false>(origin, dir, tEnd, u, L, T, samples);
        }
        return;
    }
    // Large grids: the tree's trilinear density, OpenVDB's leaf spans for empty space, the sun
    // from the coarser cache.
    VdbIntersector inter(*m.intersector);  // shallow copy with its own accessor
    const VdbRay ray(openvdb::Vec3d(origin.x(), origin.y(), origin.z()),
                     openvdb::Vec3d(dir.x(), dir.y(), dir.z()), 0.0, tEnd);
    if (!inter.setWorldRay(ray)) {
        return;
    }
    auto acc = m.grid->getConstUnsafeAccessor();
    const VolumeSettings& s = m.settings;
    // Index-space ray times are world times / voxel size (uniform voxels).
    const double step = s.stepSize > 0.0f ? double(s.stepSize) / m.voxel : 1.0;
    const float dtw = float(step * m.voxel);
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
            const Vec3f sigma = m.sigmaT * rho;
            const Vec3f stepT = expNeg(sigma, dtw);
            Vec3f sun = m.sunSource;
            float v = 0.0f;
            if (m.cached && m.cachedSun(x, v)) {
                sun = sun.cwiseProduct(m.sunIsT ? Vec3f::Constant(v) : expNeg(m.sigmaT, v));
            }
            const Vec3f source = rho * (s.emission + sun + m.skySource);
            for (int c = 0; c < 3; ++c) {
                // Exact for a constant source over the step; the limit dtw where sigma = 0.
                const float w = sigma[c] > 0.0f ? (1.0f - stepT[c]) / sigma[c] : dtw;
                L[c] += T[c] * source[c] * w;
            }
            T = T.cwiseProduct(stepT);
            if (T.maxCoeff() < s.cutoff) {
                samples += count;
                return;
            }
        }
    }
    samples += count;
}

}  // namespace spindrift::render
