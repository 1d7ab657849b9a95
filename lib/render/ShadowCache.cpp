#include "render/ShadowCache.h"

#include "core/Parallel.h"
#include "render/VoxelGridData.h"

#include <algorithm>
#include <cmath>

namespace spindrift::render {

void ShadowCache::clear() {
    holdsSun_ = false;
    sunIsT_ = false;
}

void ShadowCache::fill(const openvdb::FloatGrid& grid,
                       const openvdb::CoordBBox& box,
                       int cellVoxels) {
    cell_ = cellVoxels;
    lo_ = box.min().asVec3d();
    const openvdb::Vec3d extent = (box.max() - box.min()).asVec3d();
    for (int a = 0; a < 3; ++a) {
        n_[a] = int(std::ceil(extent[a] / cell_)) + 1;
    }
    const std::size_t total = std::size_t(n_[0]) * n_[1] * n_[2];
    if (total > capacity_) {
        // Not value-initialised: every node is written below, by the thread that will use its
        // pages (zeroing the buffer first cost a tenth of the volume's time in page faults).
        nodes_.reset(new Node[total]);
        capacity_ = total;
    }
    if (cellVoxels == 1) {
        copyVoxels(grid, box);
    } else {
        sampleGrid(grid);
    }
}

void ShadowCache::copyVoxels(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& b) {
    // Leaf-aligned blocks over the box: a block holds a leaf (copied voxel by voxel, inactive
    // ones too, as the tree's sampler reads them) or lies inside one tile (its value when active,
    // else 0: empty).
    constexpr int D = int(VdbLeaf::DIM);
    const openvdb::Coord first(b.min().x() & ~(D - 1), b.min().y() & ~(D - 1),
                               b.min().z() & ~(D - 1));
    int blocks[3];
    for (int a = 0; a < 3; ++a) {
        blocks[a] = (b.max()[a] - first[a]) / D + 1;
    }
    const openvdb::Coord bmin = b.min();
    parallelFor(0, std::int64_t(blocks[1]) * blocks[2], [&](std::int64_t jk) {
        auto acc = grid.getConstUnsafeAccessor();
        const int by = int(jk % blocks[1]);
        const int bz = int(jk / blocks[1]);
        for (int bx = 0; bx < blocks[0]; ++bx) {
            const openvdb::Coord o = first + openvdb::Coord(bx * D, by * D, bz * D);
            // The block's voxels inside the box, in node coordinates (voxel - bmin).
            int q0[3];
            int q1[3];
            for (int a = 0; a < 3; ++a) {
                q0[a] = std::max(o[a], bmin[a]) - bmin[a];
                q1[a] = std::min(o[a] + D, bmin[a] + n_[a]) - bmin[a];
            }
            const VdbLeaf* leaf = acc.probeConstLeaf(o);
            const float tile = leaf || !acc.isValueOn(o) ? 0.0f : acc.getValue(o);
            for (int k = q0[2]; k < q1[2]; ++k) {
                for (int j = q0[1]; j < q1[1]; ++j) {
                    Node* row = nodes_.get() + node(0, j, k);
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

void ShadowCache::sampleGrid(const openvdb::FloatGrid& grid) {
    // Nodes coarser than the voxels (a cache kept under 2^24 nodes): trilinear samples.
    parallelFor(0, std::int64_t(n_[1]) * n_[2], [&](std::int64_t jk) {
        auto acc = grid.getConstUnsafeAccessor();
        const int j = int(jk % n_[1]);
        const int k = int(jk / n_[1]);
        for (int i = 0; i < n_[0]; ++i) {
            nodes_[node(i, j, k)] = {trilinear(acc, lo_ + cell_ * openvdb::Vec3d(i, j, k)), 0.0f};
        }
    });
}

void ShadowCache::sweepSun(const openvdb::FloatGrid& grid,
                           const Vec3f& sunDirection,
                           float greySigma) {
    const double voxel = grid.voxelSize()[0];
    const auto s = grid.transform().baseMap()->applyInverseJacobian(
        openvdb::Vec3d(sunDirection.x(), sunDirection.y(), sunDirection.z()));
    sunIndexDir_ = s.unit();
    int a = 0;
    for (int q = 1; q < 3; ++q) {
        if (std::abs(sunIndexDir_[q]) > std::abs(sunIndexDir_[a])) {
            a = q;
        }
    }
    const std::size_t stride[3] = {1, std::size_t(n_[0]), std::size_t(n_[0]) * std::size_t(n_[1])};
    // The inner loop runs along the slice's axis of smaller stride (x unless x is axis a).
    int b1 = (a + 1) % 3;
    int b2 = (a + 2) % 3;
    if (stride[b1] > stride[b2]) {
        std::swap(b1, b2);
    }
    const double sa = std::abs(sunIndexDir_[a]);
    const int up = sunIndexDir_[a] > 0.0 ? 1 : -1;
    // One slice upstream: a step of `cell` along axis a is this far (m) along the sun ray and
    // shifts the other axes by these many cells: the same bilinear weights for every node.
    const float dist = float(cell_ * voxel / sa);
    const double shift1 = sunIndexDir_[b1] / sa;
    const double shift2 = sunIndexDir_[b2] / sa;
    const int f1 = int(std::floor(shift1));
    const int f2 = int(std::floor(shift2));
    const float w1 = float(shift1 - f1);
    const float w2 = float(shift2 - f2);
    const auto at = [&](int ia, int i1, int i2) {
        return std::size_t(ia) * stride[a] + std::size_t(i1) * stride[b1] +
               std::size_t(i2) * stride[b2];
    };
    const int firstSlice = up > 0 ? n_[a] - 1 : 0;
    const int last = up > 0 ? -1 : n_[a];
    // The first slice (upstream end) sees only itself: half a step of its own density.
    for (int i2 = 0; i2 < n_[b2]; ++i2) {
        for (int i1 = 0; i1 < n_[b1]; ++i1) {
            Node& v = nodes_[at(firstSlice, i1, i2)];
            v.sun = 0.5f * dist * v.rho;
        }
    }
    // A parallel loop per slice pays a barrier per slice, which on a loaded machine waits for
    // a descheduled thread: small slices go serially.
    const bool parallel = std::size_t(n_[b1]) * std::size_t(n_[b2]) >= 16384;
    for (int q = firstSlice - up; q != last; q -= up) {
        const int upstream = q + up;
        const auto row = [&](std::int64_t i2) {
            for (int i1 = 0; i1 < n_[b1]; ++i1) {
                float tauUp = 0.0f;
                float rhoUp = 0.0f;
                for (int d2 = 0; d2 < 2; ++d2) {
                    const int j2 = int(i2) + f2 + d2;
                    if (j2 < 0 || j2 >= n_[b2]) {
                        continue;  // outside the cache: no density, nothing toward the sun
                    }
                    for (int d1 = 0; d1 < 2; ++d1) {
                        const int j1 = i1 + f1 + d1;
                        if (j1 < 0 || j1 >= n_[b1]) {
                            continue;
                        }
                        const float w = (d1 ? w1 : 1.0f - w1) * (d2 ? w2 : 1.0f - w2);
                        const Node& v = nodes_[at(upstream, j1, j2)];
                        tauUp += w * v.sun;
                        rhoUp += w * v.rho;
                    }
                }
                Node& v = nodes_[at(q, i1, int(i2))];
                v.sun = tauUp + 0.5f * dist * (v.rho + rhoUp);
            }
        };
        if (parallel) {
            parallelFor(0, n_[b2], row);
        } else {
            for (int i2 = 0; i2 < n_[b2]; ++i2) {
                row(i2);
            }
        }
    }
    holdsSun_ = true;
    if (greySigma > 0.0f) {
        storeTransmittance(greySigma);
    }
}

void ShadowCache::storeTransmittance(float sigma) {
    // Grey media: one transmittance for every channel, so store it instead of tau and the
    // march interpolates it instead of taking an exponential per sample.
    const std::size_t total = std::size_t(n_[0]) * n_[1] * n_[2];
    parallelFor(0, std::int64_t(total), [&](std::int64_t id) {
        nodes_[std::size_t(id)].sun = std::exp(-sigma * nodes_[std::size_t(id)].sun);
    });
    sunIsT_ = true;
}

bool ShadowCache::sunAt(openvdb::Vec3d x, float& value) const {
    openvdb::Vec3d g = (x - lo_) / cell_;
    // Outside the cache there is no density: move toward the sun to where the cache begins.
    const openvdb::Vec3d s = sunIndexDir_;
    double tEnter = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double hi = double(n_[a] - 1);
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
            if (g[a] < -1e-6 || g[a] > double(n_[a] - 1) + 1e-6) {
                return false;  // the path passes beside the cache
            }
        }
    }
    // Every axis has at least 3 nodes (the box is padded by a voxel on each side), so the
    // 2 x 2 x 2 stencil starting at i0 <= n - 2 stays inside.
    int i0[3];
    float w[3];
    for (int a = 0; a < 3; ++a) {
        const double c = std::clamp(g[a], 0.0, double(n_[a] - 1));
        i0[a] = std::min(int(c), n_[a] - 2);
        w[a] = float(c - i0[a]);
    }
    const std::size_t sy = std::size_t(n_[0]);
    const std::size_t sz = std::size_t(n_[0]) * std::size_t(n_[1]);
    const Node* v = nodes_.get() + node(i0[0], i0[1], i0[2]);
    const float c00 = v[0].sun + w[0] * (v[1].sun - v[0].sun);
    const float c10 = v[sy].sun + w[0] * (v[sy + 1].sun - v[sy].sun);
    const float c01 = v[sz].sun + w[0] * (v[sz + 1].sun - v[sz].sun);
    const float c11 = v[sz + sy].sun + w[0] * (v[sz + sy + 1].sun - v[sz + sy].sun);
    const float c0 = c00 + w[1] * (c10 - c00);
    const float c1 = c01 + w[1] * (c11 - c01);
    value = c0 + w[2] * (c1 - c0);
    return true;
}

}  // namespace spindrift::render
