#pragma once

#include "core/Types.h"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace spindrift::geometry {

/// A uniform grid over a fixed set of points for fixed-radius neighbour queries: points
/// sorted by cell (a counting sort over cell keys), cells found through a hash map, each
/// query visiting the 27 cells around it. Used by sampling (gap removal, Poisson disk,
/// boundary volumes); the solver's own search lives in lib/sph.
///
/// Why not sph::CellGrid: sampling keeps or drops points at distances equal to the spacing
/// anywhere in the domain, so its neighbours must be exact in double; the solver's grid
/// holds float coordinates, whose rounding far from the origin exceeds its cell widening.
class PointGrid {
public:
    /// `cellSize` (m) must be at least the largest query radius. `points` is referenced, not
    /// copied: it must outlive the grid.
    PointGrid(const std::vector<Vec3d>& points, double cellSize);

    /// Calls `f(j)` for every point j with |p - x_j| <= radius (radius <= cellSize).
    template <class F>
    void forEachNeighbour(const Vec3d& p, double radius, F&& f) const {
        const double r2 = radius * radius;
        visitAround(p, [&](std::uint32_t j, double d2) {
            if (d2 <= r2) {
                f(static_cast<std::size_t>(j));
            }
            return false;
        });
    }

    /// True when some point lies within `radius` of p (strictly closer than radius).
    bool anyCloserThan(const Vec3d& p, double radius) const;

    std::size_t size() const { return points_.size(); }

private:
    // Calls stop(j, |p - x_j|^2) for every point j in the 27 cells around p's, until it
    // returns true; returns whether it did.
    template <class F>
    bool visitAround(const Vec3d& p, F&& stop) const {
        const Eigen::Vector3i c = cellOf(p);
        for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const auto it = cells_.find(key(c.x() + dx, c.y() + dy, c.z() + dz));
                    if (it == cells_.end()) {
                        continue;
                    }
                    for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
                        const std::uint32_t j = order_[k];
                        if (stop(j, (points_[j] - p).squaredNorm())) {
                            return true;
                        }
                    }
                }
            }
        }
        return false;
    }
    Eigen::Vector3i cellOf(const Vec3d& p) const;
    static std::uint64_t key(int x, int y, int z) {
        // 21 bits per axis around an offset: +-1e6 cells, far more than a case needs.
        constexpr std::uint64_t off = 1u << 20;
        return ((static_cast<std::uint64_t>(x) + off) & 0x1fffff) |
               (((static_cast<std::uint64_t>(y) + off) & 0x1fffff) << 21) |
               (((static_cast<std::uint64_t>(z) + off) & 0x1fffff) << 42);
    }

    const std::vector<Vec3d>& points_;
    double inverseCell_;
    std::vector<std::uint32_t> order_;
    std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

}  // namespace spindrift::geometry

namespace spindrift::geometry {

/// Greedy thinning: walks `points` in order and keeps each one that has no kept point
/// closer than `radius`. Returns the kept indices, ascending. On dense random candidates
/// this is dart throwing, i.e. a Poisson disk set (Cook 1986); on coincident samples it
/// removes the duplicates.
std::vector<std::size_t> thinPoints(const std::vector<Vec3d>& points, double radius);

}  // namespace spindrift::geometry
