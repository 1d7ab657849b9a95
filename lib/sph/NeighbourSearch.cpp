#include "sph/NeighbourSearch.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "sph/ParallelForAtLeast.h"
#include "sph/ZOrder.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <string>

#if defined(__AVX512F__) && defined(__FMA__)
#include <immintrin.h>
#define SPINDRIFT_NEIGHBOUR_AVX512 1
#endif

namespace spindrift::sph {

namespace {

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

// Lanes per SIMD step; candidate buffers are padded to a multiple of it.
constexpr Index lanes = 16;
// Padding coordinate: its squared distance to any particle overflows to +inf, never < H^2.
constexpr Real far = std::numeric_limits<Real>::max();

using Candidates = detail::NeighbourCandidates;

// The bounding box of the query points of one cell.
struct Box {
    Real lo[3];
    Real hi[3];
};

Box boxOf(const CellGrid& g, SlotRange slots) {
    Box b{{g.slotX()[slots.begin], g.slotY()[slots.begin], g.slotZ()[slots.begin]},
          {g.slotX()[slots.begin], g.slotY()[slots.begin], g.slotZ()[slots.begin]}};
    for (Index s = slots.begin + 1; s < slots.end; ++s) {
        const Real p[3] = {g.slotX()[s], g.slotY()[s], g.slotZ()[s]};
        for (int d = 0; d < 3; ++d) {
            b.lo[d] = std::min(b.lo[d], p[d]);
            b.hi[d] = std::max(b.hi[d], p[d]);
        }
    }
    return b;
}

// Gathers into c the points of `ranges` of grid g that may lie within the support of a
// point of `box`: distance to the box^2 <= limit, a bound widened above H^2 so that
// rounding never drops a true neighbour (the exact test comes after). Roughly a quarter
// of the 27 cells' points (the far corners and edges) go, and with them as many distance
// tests for every point of the cell. Padded to a multiple of `lanes`.
void gather(
    Candidates& c, const CellGrid& g, const SlotRange* ranges, int n, const Box& box, Real limit) {
    Index total = 0;
    for (int r = 0; r < n; ++r) {
        total += ranges[r].end - ranges[r].begin;
    }
    const Index room = (total + lanes - 1) / lanes * lanes + lanes;
    if (static_cast<Index>(c.x.size()) < room) {
        const std::size_t grow = std::max<std::size_t>(room, 2 * c.x.size());
        c.x.resize(grow);
        c.y.resize(grow);
        c.z.resize(grow);
        c.id.resize(grow);
    }
    Index at = 0;
    const Real* X = g.slotX().data();
    const Real* Y = g.slotY().data();
    const Real* Z = g.slotZ().data();
    const Index* P = g.slotParticle().data();
    Real* cx = c.x.data();
    Real* cy = c.y.data();
    Real* cz = c.z.data();
    Index* cid = c.id.data();
#if defined(SPINDRIFT_NEIGHBOUR_AVX512) && !(defined(SPINDRIFT_DOUBLE) && SPINDRIFT_DOUBLE)
    const __m512 lox = _mm512_set1_ps(box.lo[0]), hix = _mm512_set1_ps(box.hi[0]);
    const __m512 loy = _mm512_set1_ps(box.lo[1]), hiy = _mm512_set1_ps(box.hi[1]);
    const __m512 loz = _mm512_set1_ps(box.lo[2]), hiz = _mm512_set1_ps(box.hi[2]);
    const __m512 lim = _mm512_set1_ps(limit);
    const __m512 zero = _mm512_setzero_ps();
    // maskz_max, not max: GCC 12's _mm512_max_ps trips -Wmaybe-uninitialized
    const auto vmax = [](__m512 a, __m512 b) { return _mm512_maskz_max_ps(0xffff, a, b); };
    for (int r = 0; r < n; ++r) {
        const Index b = ranges[r].begin;
        const Index len = ranges[r].end - b;
        for (Index o = 0; o < len; o += lanes) {
            const __mmask16 in = len - o >= lanes ? __mmask16(0xffff)
                                                  : static_cast<__mmask16>((1u << (len - o)) - 1);
            const __m512 x = _mm512_maskz_loadu_ps(in, X + b + o);
            const __m512 y = _mm512_maskz_loadu_ps(in, Y + b + o);
            const __m512 z = _mm512_maskz_loadu_ps(in, Z + b + o);
            const __m512 dx = vmax(vmax(_mm512_sub_ps(lox, x), _mm512_sub_ps(x, hix)), zero);
            const __m512 dy = vmax(vmax(_mm512_sub_ps(loy, y), _mm512_sub_ps(y, hiy)), zero);
            const __m512 dz = vmax(vmax(_mm512_sub_ps(loz, z), _mm512_sub_ps(z, hiz)), zero);
            const __m512 d2 =
                _mm512_fmadd_ps(dx, dx, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dz, dz)));
            const __mmask16 keep = _mm512_mask_cmp_ps_mask(in, d2, lim, _CMP_LE_OQ);
            _mm512_storeu_ps(cx + at, _mm512_maskz_compress_ps(keep, x));
            _mm512_storeu_ps(cy + at, _mm512_maskz_compress_ps(keep, y));
            _mm512_storeu_ps(cz + at, _mm512_maskz_compress_ps(keep, z));
            _mm512_storeu_si512(cid + at, _mm512_maskz_compress_epi32(
                                              keep, _mm512_maskz_loadu_epi32(in, P + b + o)));
            at += static_cast<Index>(_mm_popcnt_u32(keep));
        }
    }
#else
    for (int r = 0; r < n; ++r) {
        for (Index k = ranges[r].begin; k < ranges[r].end; ++k) {
            const Real dx = std::max({box.lo[0] - X[k], X[k] - box.hi[0], Real(0)});
            const Real dy = std::max({box.lo[1] - Y[k], Y[k] - box.hi[1], Real(0)});
            const Real dz = std::max({box.lo[2] - Z[k], Z[k] - box.hi[2], Real(0)});
            cx[at] = X[k];
            cy[at] = Y[k];
            cz[at] = Z[k];
            cid[at] = P[k];
            at += distanceSquared(dx, dy, dz) <= limit ? 1 : 0;
        }
    }
#endif
    const Index padded = (at + lanes - 1) / lanes * lanes;
    for (; at < padded; ++at) {
        cx[at] = far;
        cy[at] = far;
        cz[at] = far;
        cid[at] = -1;
    }
    c.count = padded;
}

// Writes the ids of the candidates closer than sqrt(h2) to q, other than `self`, to `out`
// (room for c.count + lanes entries); returns how many.
Index testCandidates(
    Real qx, Real qy, Real qz, Index self, const Candidates& c, Real h2, Index* out) {
    Index hits = 0;
#if defined(SPINDRIFT_NEIGHBOUR_AVX512) && !(defined(SPINDRIFT_DOUBLE) && SPINDRIFT_DOUBLE)
    const __m512 vx = _mm512_set1_ps(qx);
    const __m512 vy = _mm512_set1_ps(qy);
    const __m512 vz = _mm512_set1_ps(qz);
    const __m512 vh2 = _mm512_set1_ps(h2);
    const __m512i vself = _mm512_set1_epi32(self);
    for (Index k = 0; k < c.count; k += lanes) {
        const __m512 dx = _mm512_sub_ps(vx, _mm512_loadu_ps(c.x.data() + k));
        const __m512 dy = _mm512_sub_ps(vy, _mm512_loadu_ps(c.y.data() + k));
        const __m512 dz = _mm512_sub_ps(vz, _mm512_loadu_ps(c.z.data() + k));
        // distanceSquared(): fma(dx, dx, fma(dy, dy, dz * dz)), bit for bit
        const __m512 r2 = _mm512_fmadd_ps(dx, dx, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dz, dz)));
        const __m512i id = _mm512_loadu_si512(c.id.data() + k);
        const __mmask16 m =
            _mm512_mask_cmpneq_epi32_mask(_mm512_cmp_ps_mask(r2, vh2, _CMP_LT_OQ), id, vself);
        _mm512_storeu_si512(out + hits, _mm512_maskz_compress_epi32(m, id));
        hits += static_cast<Index>(_mm_popcnt_u32(m));
    }
#else
    for (Index k = 0; k < c.count; ++k) {
        const Real r2 = distanceSquared(qx - c.x[k], qy - c.y[k], qz - c.z[k]);
        out[hits] = c.id[k];
        hits += (r2 < h2) & (c.id[k] != self);
    }
#endif
    return hits;
}

// dst[0..n) = src[0..n) for short index runs (a neighbour list).
inline void copyIndices(Index* dst, const Index* src, std::int64_t n) {
#if defined(SPINDRIFT_NEIGHBOUR_AVX512)
    for (std::int64_t o = 0; o < n; o += lanes) {
        const __mmask16 m =
            n - o >= lanes ? __mmask16(0xffff) : static_cast<__mmask16>((1u << (n - o)) - 1);
        _mm512_mask_storeu_epi32(dst + o, m, _mm512_maskz_loadu_epi32(m, src + o));
    }
#else
    for (std::int64_t k = 0; k < n; ++k) {
        dst[k] = src[k];
    }
#endif
}

// A growable output whose size is only ever raised, so that no write zero-fills it again.
void reserveOut(std::vector<Index>& buffer, std::size_t needed) {
    if (buffer.size() < needed) {
        buffer.resize(std::max(needed, 2 * buffer.size()));
    }
}

}  // namespace

NeighbourSearchSettings NeighbourSearchSettings::read(const Dictionary& d) {
    NeighbourSearchSettings s;
    s.scheme = readNeighbourScheme(d);
    if (d.found("sortInterval")) {
        s.sortInterval = d.getCheck<int>(
            "sortInterval", [](int v) { return v >= 0; }, "a number of updates >= 0");
    }
    s.storeLists = d.getOrDefault<bool>("storeLists", true);
    return s;
}

int NeighbourSearchSettings::effectiveSortInterval() const {
    if (sortInterval >= 0) {
        return sortInterval;
    }
    switch (scheme) {
        case NeighbourScheme::indexSort:
        case NeighbourScheme::zIndexSort:
            return 1;
        case NeighbourScheme::spatialHashing:
            return 0;
        case NeighbourScheme::compactHashing:
            return 100;
    }
    return 0;
}

NeighbourSearch::NeighbourSearch(Real support, NeighbourSearchSettings settings)
    : support_(support)
    , support2_(support * support)
    , settings_(settings)
    , sortInterval_(settings.effectiveSortInterval()) {
    if (!(support > 0) || !std::isfinite(support)) {
        throw Error("neighbour search: support: expected a radius > 0 (m), found " +
                    std::to_string(support));
    }
}

void NeighbourSearch::setBoundary(ParticleSet& boundary, bool reorder) {
    if (reorder) {
        zOrderSort(boundary, support_);
    }
    setBoundary(boundary.positions());
}

void NeighbourSearch::setBoundary(const VectorField& boundaryPositions) {
    boundary_.build(boundaryPositions, support_, settings_.scheme);
    // Most fluid cells are far from the walls: one lookup tells them so.
    boundary_.buildNearSet();
}

void NeighbourSearch::clearBoundary() {
    boundary_.build(VectorField(), support_, settings_.scheme);
}

bool NeighbourSearch::update(ParticleSet& fluid, std::int64_t step) {
    const std::int64_t count = step >= 0 ? step : updates_;
    const bool due = sortInterval_ > 0 && count % sortInterval_ == 0;
    rebuild(fluid.positions(), due, &fluid);
    return due;
}

void NeighbourSearch::update(const VectorField& positions) {
    rebuild(positions, false, nullptr);
}

void NeighbourSearch::rebuild(const VectorField& positions, bool reorderNow, ParticleSet* set) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    timings_ = {};
    if (reorderNow && settings_.scheme == NeighbourScheme::spatialHashing) {
        // Bucket order has no locality: reorder along the Z-curve, then hash.
        permutation_ = zOrderSort(*set, support_);
        const auto t1 = Clock::now();
        timings_.sort = seconds(t0, t1);
        fluid_.build(set->positions(), support_, settings_.scheme);
    } else {
        fluid_.build(positions, support_, settings_.scheme);
        if (reorderNow) {
            const auto t1 = Clock::now();
            permutation_ = fluid_.slotParticle();
            set->reorder(permutation_);
            fluid_.pointsReordered();
            timings_.sort = seconds(t1, Clock::now());
        }
    }
    findCellRanges(true);
    const auto t2 = Clock::now();
    timings_.grid = seconds(t0, t2) - timings_.sort;
    if (settings_.storeLists) {
        buildLists();
    } else {
        fluidLists_ = {};
        boundaryLists_ = {};
    }
    timings_.lists = seconds(t2, Clock::now());
    ++updates_;
}

void NeighbourSearch::refreshBoundary() {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    timings_ = {};
    findCellRanges(false);
    const auto t1 = Clock::now();
    timings_.grid = seconds(t0, t1);
    if (settings_.storeLists) {
        buildLists(false);
    }
    timings_.lists = seconds(t1, Clock::now());
}

void NeighbourSearch::findCellRanges(bool fluidToo) {
    switch (settings_.scheme) {
        case NeighbourScheme::indexSort:
            findCellRanges<NeighbourScheme::indexSort>(fluidToo);
            break;
        case NeighbourScheme::zIndexSort:
            findCellRanges<NeighbourScheme::zIndexSort>(fluidToo);
            break;
        case NeighbourScheme::spatialHashing:
            findCellRanges<NeighbourScheme::spatialHashing>(fluidToo);
            break;
        case NeighbourScheme::compactHashing:
            findCellRanges<NeighbourScheme::compactHashing>(fluidToo);
            break;
    }
}

template <NeighbourScheme S>
void NeighbourSearch::findCellRanges(bool fluidToo) {
    const Index cells = fluid_.cellCount();
    if (fluidToo) {
        fluidRanges_.resize(std::size_t(cells) * maxRanges);
        fluidRangeCount_.resize(cells);
    }
    const bool withBoundary = hasBoundary();
    boundaryRanges_.resize(withBoundary ? std::size_t(cells) * maxRanges : 0);
    boundaryRangeCount_.assign(cells, 0);
    // Blocks of consecutive (Z-ordered) cells, each swept with its own lookup memo.
    constexpr Index block = 512;
    const Index blocks = (cells + block - 1) / block;
    parallelForAtLeast(0, blocks, 2, [&](std::int64_t b) {
        CellGrid::LookupMemo memo;
        if constexpr (S == NeighbourScheme::compactHashing) {
            memo.reset();
        }
        const Index end = std::min<Index>(cells, static_cast<Index>((b + 1) * block));
        for (Index c = static_cast<Index>(b * block); c < end; ++c) {
            const CellCoord cc = fluid_.cellCoord(c);
            SlotRange* out = fluidRanges_.data() + std::size_t(c) * maxRanges;
            if (fluidToo) {  // else the fluid's ranges stand
                if constexpr (S == NeighbourScheme::compactHashing) {
                    fluidRangeCount_[c] =
                        static_cast<std::uint8_t>(fluid_.rangesAroundMemo(cc, out, memo));
                } else {
                    fluidRangeCount_[c] =
                        static_cast<std::uint8_t>(fluid_.rangesAround<S>(cc, out));
                }
            }
            if (withBoundary && boundary_.nearUsed(cc)) {
                boundaryRangeCount_[c] = static_cast<std::uint8_t>(boundary_.rangesAround<S>(
                    cc, boundaryRanges_.data() + std::size_t(c) * maxRanges));
            }
        }
    });
}

void NeighbourSearch::buildLists(bool fluidToo) {
    const Index n = fluid_.size();
    const Index cells = fluid_.cellCount();
    const bool withBoundary = hasBoundary();
    // Chunks of consecutive cells with about the same number of points, their number a
    // function of n only: the lists come out the same for every thread count.
    const Index chunkCount = std::clamp<Index>(n / 2048, 1, 4096);
    chunks_.resize(chunkCount);
    std::vector<Index>& chunkCell = chunkCell_;
    chunkCell.assign(std::size_t(chunkCount) + 1, cells);
    chunkCell[0] = 0;
    {
        Index c = 0;
        for (Index k = 1; k < chunkCount; ++k) {
            const Index slot = static_cast<Index>(std::int64_t(n) * k / chunkCount);
            while (c < cells && fluid_.cellSlots(c).begin < slot) {
                ++c;
            }
            chunkCell[k] = c;
        }
    }
    chunkOf_.resize(n);
    fluidStart_.resize(n);
    boundaryStart_.resize(withBoundary ? n : 0);
    auto& fOffsets = fluidLists_.offsets();
    auto& bOffsets = boundaryLists_.offsets();
    if (fluidToo) {
        fOffsets.assign(std::size_t(n) + 1, 0);
    }
    bOffsets.assign(withBoundary ? std::size_t(n) + 1 : 0, 0);

    candidates_.resize(std::size_t(std::max(1, threadCount())) * 2);
    // H^2 widened by 1e-4 relative: far above the rounding of a box distance, so the
    // prefilter in gather() keeps every point the exact test could accept.
    const Real limit = support2_ * Real(1.0001);
    std::vector<Candidates>& scratch = candidates_;
    const Real* SX = fluid_.slotX().data();
    const Real* SY = fluid_.slotY().data();
    const Real* SZ = fluid_.slotZ().data();
    const Index* SP = fluid_.slotParticle().data();

    parallelForDynamicAtLeast(
        0, chunkCount, 2,
        [&](std::int64_t k) {
            Candidates& fc = scratch[2 * threadIndex()];
            Candidates& bc = scratch[2 * threadIndex() + 1];
            Chunk& chunk = chunks_[k];
            std::size_t fUsed = 0, bUsed = 0;
            for (Index c = chunkCell[k]; c < chunkCell[k + 1]; ++c) {
                const SlotRange slots = fluid_.cellSlots(c);
                const Box box = boxOf(fluid_, slots);
                if (fluidToo) {
                    gather(fc, fluid_, fluidRanges_.data() + std::size_t(c) * maxRanges,
                           fluidRangeCount_[c], box, limit);
                }
                if (withBoundary) {
                    gather(bc, boundary_, boundaryRanges_.data() + std::size_t(c) * maxRanges,
                           boundaryRangeCount_[c], box, limit);
                }
                for (Index s = slots.begin; s < slots.end; ++s) {
                    const Index p = SP[s];
                    chunkOf_[p] = static_cast<Index>(k);
                    if (fluidToo) {
                        reserveOut(chunk.fluid, fUsed + fc.count + lanes);
                        const Index nf = testCandidates(SX[s], SY[s], SZ[s], p, fc, support2_,
                                                        chunk.fluid.data() + fUsed);
                        fluidStart_[p] = static_cast<std::int64_t>(fUsed);
                        fOffsets[p + 1] = nf;
                        fUsed += nf;
                    }
                    if (withBoundary) {
                        reserveOut(chunk.boundary, bUsed + bc.count + lanes);
                        const Index nb = testCandidates(SX[s], SY[s], SZ[s], -1, bc, support2_,
                                                        chunk.boundary.data() + bUsed);
                        boundaryStart_[p] = static_cast<std::int64_t>(bUsed);
                        bOffsets[p + 1] = nb;
                        bUsed += nb;
                    }
                }
            }
        },
        1);

    if (fluidToo) {
        for (Index i = 0; i < n; ++i) {
            fOffsets[i + 1] += fOffsets[i];
        }
        fluidLists_.indices().resize(static_cast<std::size_t>(fOffsets[n]));
    }
    if (withBoundary) {
        for (Index i = 0; i < n; ++i) {
            bOffsets[i + 1] += bOffsets[i];
        }
        boundaryLists_.indices().resize(static_cast<std::size_t>(bOffsets[n]));
    } else {
        boundaryLists_.indices().clear();
    }
    Index* fOut = fluidLists_.indices().data();
    Index* bOut = boundaryLists_.indices().data();
    if (fluid_.identityOrder()) {
        // Chunks hold consecutive particles in order: each chunk's lists are one CSR block.
        parallelForAtLeast(0, chunkCount, 2, [&](std::int64_t k) {
            const Index first = fluid_.cellSlots(chunkCell[k]).begin;
            const Index last =
                chunkCell[k + 1] < cells ? fluid_.cellSlots(chunkCell[k + 1]).begin : n;
            if (first == last) {
                return;
            }
            if (fluidToo) {
                std::memcpy(
                    fOut + fOffsets[first], chunks_[k].fluid.data(),
                    static_cast<std::size_t>(fOffsets[last] - fOffsets[first]) * sizeof(Index));
            }
            if (withBoundary) {
                std::memcpy(
                    bOut + bOffsets[first], chunks_[k].boundary.data(),
                    static_cast<std::size_t>(bOffsets[last] - bOffsets[first]) * sizeof(Index));
            }
        });
        return;
    }
    parallelForAtLeast(0, n, 1 << 14, [&](std::int64_t i) {
        const Chunk& chunk = chunks_[chunkOf_[i]];
        if (fluidToo) {
            copyIndices(fOut + fOffsets[i], chunk.fluid.data() + fluidStart_[i],
                        fOffsets[i + 1] - fOffsets[i]);
        }
        if (withBoundary) {
            copyIndices(bOut + bOffsets[i], chunk.boundary.data() + boundaryStart_[i],
                        bOffsets[i + 1] - bOffsets[i]);
        }
    });
}

}  // namespace spindrift::sph
