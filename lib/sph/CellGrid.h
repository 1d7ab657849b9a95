#pragma once

#include "core/Types.h"
#include "sph/Morton.h"
#include "sph/NeighbourScheme.h"
#include "sph/VectorField.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace spindrift::sph {

/// Integer coordinates of a grid cell: cell (i, j, k) covers [i s, (i+1) s) x ... for the
/// cell size s. Negative coordinates are fine.
struct CellCoord {
    std::int32_t x = 0, y = 0, z = 0;
    friend bool operator==(const CellCoord&, const CellCoord&) = default;
};

/// A half-open range of slots [begin, end) in a CellGrid's cell-sorted arrays.
struct SlotRange {
    Index begin = 0;
    Index end = 0;
    bool empty() const { return begin >= end; }
};

/// A uniform grid of cubic cells over one point set, built with one of the survey's four
/// schemes (NeighbourScheme). Whatever the scheme, the build puts the points into *slots*
/// so that the points of one cell are consecutive, and keeps a copy of their coordinates in
/// slot order (three arrays, SIMD-ready); the schemes differ in how cells are numbered,
/// ordered and found (dense table, Morton table, hash buckets, compact hash of used cells).
///
/// Cell coordinates are floor(x / s) computed in double, with s the requested cell size
/// widened by one part in 2^20: the float distance test |x_i - x_j|^2 < H^2 can accept a
/// pair whose exact distance exceeds H by a rounding of the subtraction (relative 2^-24),
/// and the widening keeps such a pair in adjacent cells, so that the 27 cells around a
/// point always hold all its neighbours. Coordinates must satisfy |x| / s < 2^20 - 2
/// (about 52 km at s = 5 cm); NaN or larger coordinates are an Error naming the point.
class CellGrid {
public:
    /// Builds the grid over `positions` (m) with cell size `cellSize` (m, > 0). Parallel;
    /// no allocation once the arrays have grown to the largest set seen.
    void build(const VectorField& positions, Real cellSize, NeighbourScheme scheme);

    NeighbourScheme scheme() const { return scheme_; }
    /// The requested cell size (m), before the widening.
    Real cellSize() const { return cellSize_; }
    /// Number of points.
    Index size() const { return static_cast<Index>(slotParticle_.size()); }

    /// Coordinates in slot order (m), each size() long; `slotParticle()[s]` is the point in
    /// slot s, `particleSlot()[i]` the slot of point i.
    const std::vector<Real>& slotX() const { return slotX_; }
    const std::vector<Real>& slotY() const { return slotY_; }
    const std::vector<Real>& slotZ() const { return slotZ_; }
    const std::vector<Index>& slotParticle() const { return slotParticle_; }
    const std::vector<Index>& particleSlot() const { return particleSlot_; }

    /// The used (non-empty) cells, in slot order: cell c holds slots cellSlots(c).
    Index cellCount() const { return static_cast<Index>(cellCoord_.size()); }
    SlotRange cellSlots(Index c) const { return {cellBegin_[c], cellBegin_[c + 1]}; }
    CellCoord cellCoord(Index c) const { return cellCoord_[c]; }
    /// The used cell of point i.
    Index particleCell(Index i) const { return particleCell_[i]; }

    /// The cell of a point (m); the same arithmetic as the build.
    CellCoord coordOf(Real x, Real y, Real z) const {
        return {cellIndex(x), cellIndex(y), cellIndex(z)};
    }

    /// The slots that may hold points of cell `c`: that cell's slots (empty when unused);
    /// for spatialHashing those of its whole bucket, which can hold other cells' points too.
    template <NeighbourScheme S>
    SlotRange lookup(const CellCoord& c) const;
    /// lookup<S> for the grid's own scheme (a switch: call the template in loops).
    SlotRange lookup(const CellCoord& c) const;

    /// The slot ranges of the 27 cells around `c` (c and its face, edge and corner
    /// neighbours) written to `out` (room for 27): empty ones dropped, duplicates (hash
    /// buckets shared by several of the 27 cells) removed, a range that starts where the
    /// previous one ends merged into it. Returns how many; the ranges are disjoint. Every point
    /// within one cell size of a point in c is in one of them.
    template <NeighbourScheme S>
    int rangesAround(const CellCoord& c, SlotRange* out) const;

    /// A small direct-mapped memo of compactHashing lookups (found cells and empty ones)
    /// for a sweep over cells in Z-order: entry (x & 7, y & 7, z & 7) holds an aligned
    /// 8 x 8 x 8 window of cells, so the 27 around every cell of a Z-order 4 x 4 x 4 block
    /// are each hashed once instead of up to 27 times. Reset it for a new sweep.
    struct LookupMemo {
        static constexpr int size = 512;
        std::uint64_t key[size];
        Index cell[size];
        void reset() {
            for (auto& k : key) {
                k = emptyKey;
            }
        }
    };
    /// rangesAround<compactHashing> through `memo` (same result).
    int rangesAroundMemo(const CellCoord& c, SlotRange* out, LookupMemo& memo) const;

    /// rangesAround<S> for the grid's own scheme.
    int rangesAround(const CellCoord& c, SlotRange* out) const;

    /// Builds a coarse occupancy set: the blocks of 4 x 4 x 4 cells that hold a used cell
    /// (for a grid queried from many cells, most of them far from it: a boundary). Cheap
    /// enough to redo every step for a moving boundary (one insert per used cell).
    void buildNearSet();
    /// False when no cell of the 27 around c is used; a few lookups (the 1 to 8 blocks
    /// the 27 cells overlap) instead of 27. Always true without buildNearSet.
    bool nearUsed(const CellCoord& c) const {
        if (nearMask_ == 0) {
            return true;
        }
        for (std::int32_t z = (c.z - 1) >> 2; z <= (c.z + 1) >> 2; ++z) {
            for (std::int32_t y = (c.y - 1) >> 2; y <= (c.y + 1) >> 2; ++y) {
                for (std::int32_t x = (c.x - 1) >> 2; x <= (c.x + 1) >> 2; ++x) {
                    const std::uint64_t key = packedKey(x, y, z);
                    for (std::uint64_t h = mix(key) & nearMask_;; h = (h + 1) & nearMask_) {
                        if (near_[h] == key) {
                            return true;
                        }
                        if (near_[h] == emptyKey) {
                            break;
                        }
                    }
                }
            }
        }
        return false;
    }

    /// True when slot s holds point s for every s (just after pointsReordered, or when the
    /// build found the points already in cell order).
    bool identityOrder() const { return identity_; }

    /// Tells the grid that its owner reordered the points by slotParticle() (new point i =
    /// old point slotParticle()[i]), so that point i is now in slot i.
    void pointsReordered();

    /// Bytes held by the grid's arrays (for the benchmark's memory column).
    std::size_t memoryBytes() const;

private:
    static constexpr std::int32_t keyOffset = 1 << 20;
    static constexpr std::uint64_t emptyKey = ~std::uint64_t(0);

    // Appends a non-empty range to out[0, n), merged into the last one when it starts where
    // that one ends (the next cell right behind the last: indexSort's x neighbours).
    static void appendRange(SlotRange* out, int& n, const SlotRange& r) {
        if (n > 0 && out[n - 1].end == r.begin) {
            out[n - 1].end = r.end;
        } else {
            out[n++] = r;
        }
    }

    // The used cell with packed key `key`, or -1 (compactHashing's table).
    Index tableFind(std::uint64_t key) const {
        for (std::uint64_t h = mix(key) & tableMask_;; h = (h + 1) & tableMask_) {
            const TableEntry& e = table_[h];
            if (e.key == key) {
                return e.cell;
            }
            if (e.key == emptyKey) {
                return -1;
            }
        }
    }

    std::int32_t cellIndex(Real v) const {
        return static_cast<std::int32_t>(std::floor(static_cast<double>(v) * invCell_));
    }
    static std::uint64_t packedKey(std::int32_t x, std::int32_t y, std::int32_t z) {
        return (std::uint64_t(std::uint32_t(x + keyOffset)) << 42) |
               (std::uint64_t(std::uint32_t(y + keyOffset)) << 21) |
               std::uint64_t(std::uint32_t(z + keyOffset));
    }
    static std::uint32_t spatialHash(const CellCoord& c, std::uint32_t buckets) {
        // eq. (10); unsigned arithmetic wraps, as the original's integer overflow does.
        const std::uint32_t h = (std::uint32_t(c.x) * 73856093u) ^
                                (std::uint32_t(c.y) * 19349663u) ^ (std::uint32_t(c.z) * 83492791u);
        return h % buckets;
    }
    static std::uint64_t mix(std::uint64_t k) {
        // splitmix64 finaliser: spreads Morton codes over the compact hash table.
        k ^= k >> 31;
        k *= 0x7fb5d329728ea185ULL;
        k ^= k >> 27;
        k *= 0x81dadef4bc2dd44dULL;
        k ^= k >> 33;
        return k;
    }
    // Dense index of c in the index-sort or z-index table, or -1 when outside it.
    template <NeighbourScheme S>
    std::int64_t denseIndex(const CellCoord& c) const;
    void sortSlots(Index n);
    void buildCells(Index n);
    void buildLookup();

    NeighbourScheme scheme_ = NeighbourScheme::compactHashing;
    Real cellSize_ = 0;
    double invCell_ = 0;

    std::vector<Real> slotX_, slotY_, slotZ_;
    std::vector<Index> slotParticle_, particleSlot_, particleCell_;
    std::vector<Index> cellBegin_{0};
    std::vector<CellCoord> cellCoord_;

    // Scratch of the build, kept to avoid reallocation.
    std::vector<std::uint64_t> packed_;   // per point: its cell's packed coordinates
    std::vector<std::uint64_t> sortKey_;  // per point: the scheme's ordering key
    std::vector<std::uint64_t> keyScratch_;
    std::vector<Index> indexScratch_;

    // indexSort and zIndexSort: the bounding box of the used cells and the dense table.
    CellCoord origin_;
    CellCoord dims_;
    int mortonLevel_ = 0;  // zIndexSort: bits per axis of the Morton table
    std::vector<Index> dense_;
    std::vector<std::int64_t> denseUsed_;  // entries set by the last build, to clear them

    // spatialHashing: m buckets and their slot ranges.
    std::uint32_t buckets_ = 1;
    Index bucketsFor_ = -1;  // the point count buckets_ was chosen for
    std::vector<Index> bucketBegin_;

    // compactHashing: open addressing with linear probing, power-of-two size, keys are
    // packed coordinates; key and cell side by side so that a probe touches one line.
    struct TableEntry {
        std::uint64_t key;
        Index cell;
    };
    std::vector<TableEntry> table_;
    std::uint64_t tableMask_ = 0;

    // buildNearSet: packed keys of the 4^3 blocks holding a used cell (open addressing).
    std::vector<std::uint64_t> near_;
    std::uint64_t nearMask_ = 0;
    bool identity_ = false;
};

template <NeighbourScheme S>
inline SlotRange CellGrid::lookup(const CellCoord& c) const {
    Index cell = -1;
    if constexpr (S == NeighbourScheme::indexSort || S == NeighbourScheme::zIndexSort) {
        const std::int64_t d = denseIndex<S>(c);
        if (d < 0) {
            return {};
        }
        cell = dense_[static_cast<std::size_t>(d)];
    } else if constexpr (S == NeighbourScheme::spatialHashing) {
        if (bucketBegin_.size() < 2) {
            return {};
        }
        const std::uint32_t b = spatialHash(c, buckets_);
        return {bucketBegin_[b], bucketBegin_[b + 1]};
    } else {
        if (table_.empty()) {
            return {};
        }
        cell = tableFind(packedKey(c.x, c.y, c.z));
    }
    if (cell < 0) {
        return {};
    }
    return {cellBegin_[cell], cellBegin_[cell + 1]};
}

template <NeighbourScheme S>
inline int CellGrid::rangesAround(const CellCoord& c, SlotRange* out) const {
    int n = 0;
    if constexpr (S == NeighbourScheme::compactHashing) {
        if (table_.empty()) {
            return 0;
        }
        // All 27 keys and home slots first, then the probes: independent loads that the
        // processor overlaps, instead of one dependent hash-and-probe chain per cell.
        // Neighbour keys differ from c's by +-1 in each 21-bit field (no carries: the
        // coordinates are range-checked), so they are c's key plus a constant.
        const std::uint64_t base = packedKey(c.x, c.y, c.z);
        std::uint64_t key[27];
        std::uint64_t slot[27];
        int k = 0;
        for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx, ++k) {
                    key[k] = base + (std::uint64_t(std::int64_t(dx)) << 42) +
                             (std::uint64_t(std::int64_t(dy)) << 21) +
                             std::uint64_t(std::int64_t(dz));
                    slot[k] = mix(key[k]) & tableMask_;
                }
            }
        }
        for (k = 0; k < 27; ++k) {
            std::uint64_t h = slot[k];
            while (table_[h].key != key[k] && table_[h].key != emptyKey) {
                h = (h + 1) & tableMask_;
            }
            if (table_[h].key != key[k]) {
                continue;
            }
            const Index cell = table_[h].cell;
            appendRange(out, n, {cellBegin_[cell], cellBegin_[cell + 1]});
        }
        return n;
    }
    for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const SlotRange r = lookup<S>({c.x + dx, c.y + dy, c.z + dz});
                if (r.empty()) {
                    continue;
                }
                if constexpr (S == NeighbourScheme::spatialHashing) {
                    // several of the 27 cells may share a bucket: keep each bucket once
                    bool seen = false;
                    for (int k = 0; k < n; ++k) {
                        seen |= out[k].begin == r.begin;
                    }
                    if (seen) {
                        continue;
                    }
                }
                appendRange(out, n, r);
            }
        }
    }
    return n;
}

inline int CellGrid::rangesAroundMemo(const CellCoord& c, SlotRange* out, LookupMemo& memo) const {
    if (table_.empty()) {
        return 0;
    }
    int n = 0;
    for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const std::int32_t x = c.x + dx, y = c.y + dy, z = c.z + dz;
                const std::uint64_t key = packedKey(x, y, z);
                const int m = (x & 7) | ((y & 7) << 3) | ((z & 7) << 6);
                Index cell;
                if (memo.key[m] == key) {
                    cell = memo.cell[m];
                } else {
                    cell = tableFind(key);
                    memo.key[m] = key;
                    memo.cell[m] = cell;
                }
                if (cell < 0) {
                    continue;
                }
                appendRange(out, n, {cellBegin_[cell], cellBegin_[cell + 1]});
            }
        }
    }
    return n;
}

template <NeighbourScheme S>
inline std::int64_t CellGrid::denseIndex(const CellCoord& c) const {
    const std::int64_t x = std::int64_t(c.x) - origin_.x;
    const std::int64_t y = std::int64_t(c.y) - origin_.y;
    const std::int64_t z = std::int64_t(c.z) - origin_.z;
    if (x < 0 || y < 0 || z < 0 || x >= dims_.x || y >= dims_.y || z >= dims_.z) {
        return -1;
    }
    if constexpr (S == NeighbourScheme::indexSort) {
        return x + dims_.x * (y + std::int64_t(dims_.y) * z);
    } else {
        return static_cast<std::int64_t>(mortonEncode(static_cast<std::uint32_t>(x),
                                                      static_cast<std::uint32_t>(y),
                                                      static_cast<std::uint32_t>(z)));
    }
}

}  // namespace spindrift::sph
