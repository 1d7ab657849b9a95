#pragma once

#include "core/Parallel.h"
#include "core/Types.h"
#include "surface/SimdFloat.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace spindrift::surface {

/// Particles counting-sorted into the cells of a uniform grid (cell-major, z slowest, then y,
/// then x), with their positions copied, in that order, relative to the grid origin.
///
/// Because the order is cell-major, the particles of a row of cells (fixed y and z, a range
/// of x) are one contiguous index range, and visiting cells in increasing linear index visits
/// particles in increasing sorted index: a candidate list gathered that way is always in
/// ascending order, whatever region it was gathered for. The scalar fields rely on this to sum
/// contributions in the same order for a vertex shared by several blocks (see NarrowBandGrid).
/// The sort is stable, so the order is reproducible from run to run.
///
/// Positions are kept in float relative to `origin` (double): a grid far from the world origin
/// keeps its resolution.
///
/// Why not sph::CellGrid: a block's candidates must come as ascending contiguous runs for
/// bit-identical sums where blocks share vertices, which needs this dense, caller-sized,
/// cell-major box; the solver's cells are hashed and Z-ordered, its box the particles'.
class ParticleGrid {
public:
    /// Bins `n` particles (world coordinates, m, any stride-1 arrays) into `dims` cells of edge
    /// `cellSize` (m) starting at `origin`. Particles outside the grid are clamped into the
    /// border cells; the caller sizes the grid so that none are.
    ParticleGrid(const Real* x,
                 const Real* y,
                 const Real* z,
                 std::size_t n,
                 const Vec3d& origin,
                 double cellSize,
                 const std::array<int, 3>& dims);

    std::size_t size() const { return order_.size(); }
    const Vec3d& origin() const { return origin_; }
    double cellSize() const { return cellSize_; }
    const std::array<int, 3>& dims() const { return dims_; }
    std::int64_t cellCount() const {
        return static_cast<std::int64_t>(dims_[0]) * dims_[1] * dims_[2];
    }
    std::int64_t linear(int i, int j, int k) const {
        return (static_cast<std::int64_t>(k) * dims_[1] + j) * dims_[0] + i;
    }

    /// Extra entries after the last particle of x(), y(), z() (at 1e30 m), so that a SIMD
    /// loop may load a whole vector starting at any particle.
    static constexpr std::size_t padding = 16;

    /// Sorted positions relative to origin(), m; size() (+ padding) each.
    const float* x() const { return x_.data(); }
    const float* y() const { return y_.data(); }
    const float* z() const { return z_.data(); }
    /// order()[s] is the input index of sorted particle s.
    const std::vector<Index>& order() const { return order_; }
    /// Particles of cell c are the sorted indices [cellStart(c), cellStart(c+1)).
    std::uint32_t cellStart(std::int64_t c) const { return start_[static_cast<std::size_t>(c)]; }
    bool occupied(std::int64_t c) const { return cellStart(c + 1) > cellStart(c); }

    /// Cell of a position relative to the origin, clamped into the grid.
    std::array<int, 3> cellOf(float px, float py, float pz) const;

    /// Calls `f(begin, end)` for the sorted-index range of each row of cells in the box of
    /// cells [lo, hi] (inclusive, clamped to the grid), rows in increasing linear order, so
    /// the ranges come in ascending order. Empty ranges are skipped.
    template <class F>
    void forEachRun(std::array<int, 3> lo, std::array<int, 3> hi, F&& f) const {
        for (int a = 0; a < 3; ++a) {
            lo[a] = lo[a] < 0 ? 0 : lo[a];
            hi[a] = hi[a] >= dims_[a] ? dims_[a] - 1 : hi[a];
            if (lo[a] > hi[a]) {
                return;
            }
        }
        for (int k = lo[2]; k <= hi[2]; ++k) {
            for (int j = lo[1]; j <= hi[1]; ++j) {
                const std::uint32_t b = cellStart(linear(lo[0], j, k));
                const std::uint32_t e = cellStart(linear(hi[0], j, k) + 1);
                if (e > b) {
                    f(b, e);
                }
            }
        }
    }

    /// The candidates of one chunk of cells: every particle within `reachCells` cells of it,
    /// in ascending sorted order, padded to whole SIMD vectors with points far away (1e30 m),
    /// which a kernel evaluates to zero.
    struct Candidates {
        const float *x, *y, *z;
        int padded;  ///< a multiple of simdLanes
    };

    /// The particle-to-particle sweep of the per-particle fields (kernel-weighted volumes,
    /// anisotropy): calls f(begin, end, candidates) in parallel for each chunk of 4
    /// consecutive cells along x that holds particles, [begin, end) its sorted indices. A
    /// chunk shares one gathered candidate buffer: fewer copies per particle for a few more
    /// (vectorised) distance tests.
    template <class F>
    void forEachChunk(int reachCells, F&& f) const {
        constexpr int chunk = 4;
        const int chunksPerRow = (dims_[0] + chunk - 1) / chunk;
        const std::int64_t work = static_cast<std::int64_t>(dims_[1]) * dims_[2] * chunksPerRow;
        parallelForDynamic(
            0, work,
            [&](std::int64_t w) {
                const int i0 = static_cast<int>(w % chunksPerRow) * chunk;
                const std::int64_t row = w / chunksPerRow;
                const int j = static_cast<int>(row % dims_[1]);
                const int k = static_cast<int>(row / dims_[1]);
                const int i1 = std::min(i0 + chunk, dims_[0]) - 1;
                const std::uint32_t b = cellStart(linear(i0, j, k));
                const std::uint32_t e = cellStart(linear(i1, j, k) + 1);
                if (b == e) {
                    return;
                }
                thread_local std::vector<float> cx, cy, cz;
                cx.clear();
                cy.clear();
                cz.clear();
                forEachRun({i0 - reachCells, j - reachCells, k - reachCells},
                           {i1 + reachCells, j + reachCells, k + reachCells},
                           [&](std::uint32_t rb, std::uint32_t re) {
                               cx.insert(cx.end(), x_.data() + rb, x_.data() + re);
                               cy.insert(cy.end(), y_.data() + rb, y_.data() + re);
                               cz.insert(cz.end(), z_.data() + rb, z_.data() + re);
                           });
                const int m = static_cast<int>(cx.size());
                const int padded = (m + simdLanes - 1) / simdLanes * simdLanes;
                cx.resize(padded, 1e30f);
                cy.resize(padded, 1e30f);
                cz.resize(padded, 1e30f);
                f(b, e, Candidates{cx.data(), cy.data(), cz.data(), padded});
            },
            8);
    }

    /// Scatters a sorted-order array back to input order: out[order()[s]] = in[s].
    template <class T>
    void unsort(const T* in, T* out) const {
        for (std::size_t s = 0; s < order_.size(); ++s) {
            out[order_[s]] = in[s];
        }
    }

private:
    Vec3d origin_;
    double cellSize_;
    std::array<int, 3> dims_;
    std::vector<std::uint32_t> start_;  ///< cellCount() + 1 offsets
    std::vector<Index> order_;
    std::vector<float> x_, y_, z_;
};

}  // namespace spindrift::surface
