#pragma once

#include "core/Dictionary.h"
#include "core/Types.h"
#include "sph/CellGrid.h"
#include "sph/NeighbourList.h"
#include "sph/NeighbourScheme.h"
#include "sph/ParticleSet.h"
#include "sph/VectorField.h"

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace spindrift::sph {

/// |d|^2 exactly as every neighbour test of NeighbourSearch computes it (its SIMD loops and
/// this function agree bit for bit, FMA or not). Reference code that must reproduce the
/// search's neighbour sets exactly (tests, brute force) should use it with the test
/// `distanceSquared(...) < support * support`.
inline Real distanceSquared(Real dx, Real dy, Real dz) {
#if defined(__FMA__)
    return std::fma(dx, dx, std::fma(dy, dy, dz * dz));
#else
    return dx * dx + dy * dy + dz * dz;
#endif
}

namespace detail {
/// Candidate points of one query cell gathered contiguously from the cells around it
/// (structure of arrays, padded for SIMD); scratch of NeighbourSearch.
struct NeighbourCandidates {
    std::vector<Real> x, y, z;
    std::vector<Index> id;
    Index count = 0;
};
}  // namespace detail

/// Settings of the neighbour search (`neighbourSearch` in system/sphSchemes).
///
/// | key          | meaning                                                                                                                  | default |
/// |--------------|--------------------------------------------------------------------------------------------------------------------------|---------|
/// | type         | indexSort, zIndexSort, spatialHashing, compactHashing                                                                    | compactHashing |
/// | sortInterval | updates between reorderings of the fluid particles along the grid's cell order (Z-curve for zIndexSort and compactHashing); 0: never | 1 (indexSort, zIndexSort), 0 (spatialHashing), 100 (compactHashing) |
/// | storeLists   | keep neighbour lists (CSR) after each update                                                                             | yes     |
///
/// ```
/// neighbourSearch
/// {
///     type            compactHashing;
///     sortInterval    100;
/// }
/// ```
struct NeighbourSearchSettings {
    NeighbourScheme scheme = NeighbourScheme::compactHashing;
    /// -1: the scheme's default (table above).
    int sortInterval = -1;
    bool storeLists = true;

    /// Reads the table above from `d` (every key optional; unknown keys are left for
    /// the caller's reportUnused()).
    static NeighbourSearchSettings read(const Dictionary& d);
    /// sortInterval with the scheme's default resolved.
    int effectiveSortInterval() const;
};

/// Seconds spent in the parts of the last update.
struct NeighbourSearchTimings {
    double grid = 0;   ///< cell grid build (keys, sort, cells, lookup table, cell ranges)
    double sort = 0;   ///< reordering the fluid set (when it was due)
    double lists = 0;  ///< the distance tests and the stored lists
};

/// Fixed-radius neighbour search of SPH particles (all pairs closer than the kernel support
/// H) on a uniform grid of cell size H, with the four schemes of the survey's section 2.1
/// (NeighbourScheme): fluid-fluid neighbours, and fluid-boundary neighbours against a static
/// boundary set whose grid is built once.
///
/// Typical use, once per solver step:
/// ```cpp
/// NeighbourSearch search(support(kernel), NeighbourSearchSettings::read(schemes.subDict(
///     "neighbourSearch")));
/// search.setBoundary(boundary);          // once; Z-orders the boundary set
/// search.update(fluid);                  // may reorder `fluid` (all attributes)
/// for (Index j : search.fluidNeighbours()[i]) ...            // stored lists, or
/// search.forEachNeighbour(i, [&](Index j, const Vec3& xij, Real r2) { ... });  // on the fly
/// ```
/// A pair (i, j) is a neighbour when distanceSquared(x_i - x_j) < H^2 (strict: kernels
/// vanish at r = H); i is not its own neighbour. Positions are those of the last update.
/// Lists and queries are exact (the same sets as brute force) and deterministic: the same
/// lists in the same order for every thread count.
///
/// The work is parallel over cells (parallelFor), with no allocation per particle once
/// the buffers have grown, no virtual call, and the scheme dispatched once per loop: each
/// cell's 27 neighbour cells are found once per update; their points that can be within H
/// of the cell's own points (a box test) are gathered into a contiguous buffer, and every
/// point of the cell is tested against the buffer with AVX-512 (16 distances per
/// instruction, hits compressed into the list) where the build has it.
class NeighbourSearch {
public:
    /// `support`: H in m (> 0), the cell size.
    explicit NeighbourSearch(Real support, NeighbourSearchSettings settings = {});

    Real support() const { return support_; }
    const NeighbourSearchSettings& settings() const { return settings_; }

    /// Sets the static boundary set and builds its grid (once; call again if it moves). It
    /// takes part from the next update on. With `reorder`, first sorts `boundary` along the
    /// Z-curve (all its attributes), so that boundary neighbours are close in memory.
    void setBoundary(ParticleSet& boundary, bool reorder = true);
    /// The same for bare positions, which are not reordered.
    void setBoundary(const VectorField& boundaryPositions);
    void clearBoundary();
    bool hasBoundary() const { return boundary_.size() > 0; }

    /// Rebuilds the grid over `fluid`'s positions and, when storeLists, the neighbour lists.
    /// When a reordering is due it first reorders `fluid` (every attribute) into the grid's
    /// cell order and returns true; data indexed by fluid particle kept outside the set must
    /// then be remapped with permutation(). Due: at `step` % sortInterval == 0 when `step`
    /// (the solver's time-step index) is given, else every sortInterval-th call counting
    /// from the first. Pass the step so that a restarted run reorders at the same steps as
    /// an uninterrupted one (and so sums over neighbours in the same order, bit for bit).
    /// Not reentrant: call it outside parallel loops.
    bool update(ParticleSet& fluid, std::int64_t step = -1);
    /// The same for positions the search must not reorder (surface, foam, sampling).
    void update(const VectorField& positions);
    /// After setBoundary() moved the walls, the fluid unmoved since the last update: the
    /// boundary lists afresh over the fluid's grid and lists as they are (what a full
    /// update would give, at the cost of the walls' pairs alone). Not counted in updates().
    void refreshBoundary();

    /// The stored lists of the last update (empty unless storeLists): fluid neighbours of
    /// each fluid particle, and boundary neighbours (boundary indices) of each.
    const NeighbourList& fluidNeighbours() const { return fluidLists_; }
    const NeighbourList& boundaryNeighbours() const { return boundaryLists_; }

    /// Calls f for every fluid neighbour j of fluid particle i, without stored lists:
    /// `f(Index j)` or `f(Index j, const Vec3& xij, Real r2)` with xij = x_i - x_j (m),
    /// r2 = |xij|^2 (m^2). The same set as fluidNeighbours()[i].
    template <class F>
    void forEachNeighbour(Index i, F&& f) const;
    /// As forEachNeighbour, over the boundary neighbours (boundary indices) of fluid i.
    template <class F>
    void forEachBoundaryNeighbour(Index i, F&& f) const;
    /// Every fluid particle within H of an arbitrary point x (for grids, probes): `f(j)` or
    /// `f(j, x - x_j, r2)`. One switch on the scheme per call.
    template <class F>
    void forEachNeighbourOf(const Vec3& x, F&& f) const;
    /// Every boundary particle within H of x.
    template <class F>
    void forEachBoundaryNeighbourOf(const Vec3& x, F&& f) const;

    /// The reordering done by the last update that returned true: new i = old
    /// permutation()[i].
    const std::vector<Index>& permutation() const { return permutation_; }
    /// Number of update calls so far.
    std::int64_t updates() const { return updates_; }
    const NeighbourSearchTimings& lastTimings() const { return timings_; }

    /// The grids, for code that walks cells itself (surface reconstruction).
    const CellGrid& fluidGrid() const { return fluid_; }
    const CellGrid& boundaryGrid() const { return boundary_; }

private:
    static constexpr int maxRanges = 27;

    void rebuild(const VectorField& positions, bool reorderNow, ParticleSet* set);
    void findCellRanges(bool fluidToo);
    template <NeighbourScheme S>
    void findCellRanges(bool fluidToo);
    void buildLists(bool fluidToo = true);

    template <class F>
    static void call(F& f, Index j, Real dx, Real dy, Real dz, Real r2) {
        if constexpr (std::is_invocable_v<F&, Index, const Vec3&, Real>) {
            f(j, Vec3(dx, dy, dz), r2);
        } else {
            f(j);
        }
    }
    /// A query point (m) and the particle it is, skipped in the scan (-1: none).
    struct Query {
        Real x, y, z;
        Index self;
    };
    template <class F>
    void scan(
        const CellGrid& target, const SlotRange* ranges, int count, const Query& q, F& f) const;

    Real support_;
    Real support2_;
    NeighbourSearchSettings settings_;
    int sortInterval_;

    CellGrid fluid_;
    CellGrid boundary_;
    // Per used fluid cell: the slot ranges of its 27 neighbour cells in the fluid grid and
    // in the boundary grid (maxRanges per cell, `...Count_` of them used).
    std::vector<SlotRange> fluidRanges_, boundaryRanges_;
    std::vector<std::uint8_t> fluidRangeCount_, boundaryRangeCount_;

    NeighbourList fluidLists_, boundaryLists_;
    // Scratch of the list build: per chunk of cells, the lists in cell order.
    struct Chunk {
        std::vector<Index> fluid, boundary;
    };
    std::vector<Chunk> chunks_;
    std::vector<Index> chunkCell_;
    std::vector<detail::NeighbourCandidates> candidates_;  // two per thread
    std::vector<Index> chunkOf_;
    std::vector<std::int64_t> fluidStart_, boundaryStart_;

    std::vector<Index> permutation_;
    std::int64_t updates_ = 0;
    NeighbourSearchTimings timings_;
};

template <class F>
void NeighbourSearch::scan(
    const CellGrid& target, const SlotRange* ranges, int count, const Query& q, F& f) const {
    const Real* X = target.slotX().data();
    const Real* Y = target.slotY().data();
    const Real* Z = target.slotZ().data();
    const Index* P = target.slotParticle().data();
    for (int r = 0; r < count; ++r) {
        for (Index k = ranges[r].begin; k < ranges[r].end; ++k) {
            const Real dx = q.x - X[k];
            const Real dy = q.y - Y[k];
            const Real dz = q.z - Z[k];
            const Real r2 = distanceSquared(dx, dy, dz);
            if (r2 < support2_ && P[k] != q.self) {
                call(f, P[k], dx, dy, dz, r2);
            }
        }
    }
}

template <class F>
void NeighbourSearch::forEachNeighbour(Index i, F&& f) const {
    const Index c = fluid_.particleCell(i);
    const Index s = fluid_.particleSlot()[i];
    scan(fluid_, fluidRanges_.data() + std::size_t(c) * maxRanges, fluidRangeCount_[c],
         Query{fluid_.slotX()[s], fluid_.slotY()[s], fluid_.slotZ()[s], i}, f);
}

template <class F>
void NeighbourSearch::forEachBoundaryNeighbour(Index i, F&& f) const {
    if (boundaryRanges_.empty()) {
        return;  // no boundary at the last update
    }
    const Index c = fluid_.particleCell(i);
    const Index s = fluid_.particleSlot()[i];
    scan(boundary_, boundaryRanges_.data() + std::size_t(c) * maxRanges, boundaryRangeCount_[c],
         Query{fluid_.slotX()[s], fluid_.slotY()[s], fluid_.slotZ()[s], -1}, f);
}

template <class F>
void NeighbourSearch::forEachNeighbourOf(const Vec3& x, F&& f) const {
    if (fluid_.size() == 0) {
        return;
    }
    SlotRange ranges[maxRanges];
    const int n = fluid_.rangesAround(fluid_.coordOf(x.x(), x.y(), x.z()), ranges);
    scan(fluid_, ranges, n, Query{x.x(), x.y(), x.z(), -1}, f);
}

template <class F>
void NeighbourSearch::forEachBoundaryNeighbourOf(const Vec3& x, F&& f) const {
    if (!hasBoundary()) {
        return;
    }
    SlotRange ranges[maxRanges];
    const int n = boundary_.rangesAround(boundary_.coordOf(x.x(), x.y(), x.z()), ranges);
    scan(boundary_, ranges, n, Query{x.x(), x.y(), x.z(), -1}, f);
}

}  // namespace spindrift::sph
