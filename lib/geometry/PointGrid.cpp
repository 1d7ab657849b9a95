#include "geometry/PointGrid.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace spindrift::geometry {

PointGrid::PointGrid(const std::vector<Vec3d>& points, double cellSize)
    : points_(points), inverseCell_(1.0 / cellSize) {
    if (!(cellSize > 0)) {
        throw Error("PointGrid: cell size must be positive, found " + std::to_string(cellSize));
    }
    std::vector<std::uint64_t> keys(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3i c = cellOf(points[i]);
        keys[i] = key(c.x(), c.y(), c.z());
    }
    order_.resize(points.size());
    std::iota(order_.begin(), order_.end(), 0u);
    std::sort(order_.begin(), order_.end(),
              [&keys](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    cells_.reserve(points.size() / 4 + 1);
    std::uint32_t start = 0;
    for (std::uint32_t k = 1; k <= order_.size(); ++k) {
        if (k == order_.size() || keys[order_[k]] != keys[order_[start]]) {
            cells_.emplace(keys[order_[start]], std::make_pair(start, k));
            start = k;
        }
    }
}

Eigen::Vector3i PointGrid::cellOf(const Vec3d& p) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() * inverseCell_)),
                           static_cast<int>(std::floor(p.y() * inverseCell_)),
                           static_cast<int>(std::floor(p.z() * inverseCell_)));
}

bool PointGrid::anyCloserThan(const Vec3d& p, double radius) const {
    const double r2 = radius * radius;
    return visitAround(p, [r2](std::uint32_t, double d2) { return d2 < r2; });
}

}  // namespace spindrift::geometry

namespace spindrift::geometry {

std::vector<std::size_t> thinPoints(const std::vector<Vec3d>& points, double radius) {
    if (!(radius > 0)) {
        throw Error("thinPoints: radius must be positive");
    }
    const double inv = 1.0 / radius;
    auto cell = [inv](const Vec3d& p) {
        return Eigen::Vector3i(static_cast<int>(std::floor(p.x() * inv)),
                               static_cast<int>(std::floor(p.y() * inv)),
                               static_cast<int>(std::floor(p.z() * inv)));
    };
    auto key = [](int x, int y, int z) {
        constexpr std::uint64_t off = 1u << 20;
        return ((static_cast<std::uint64_t>(x) + off) & 0x1fffff) |
               (((static_cast<std::uint64_t>(y) + off) & 0x1fffff) << 21) |
               (((static_cast<std::uint64_t>(z) + off) & 0x1fffff) << 42);
    };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> kept;
    std::vector<std::size_t> out;
    const double r2 = radius * radius;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3i c = cell(points[i]);
        bool free = true;
        for (int dz = -1; dz <= 1 && free; ++dz) {
            for (int dy = -1; dy <= 1 && free; ++dy) {
                for (int dx = -1; dx <= 1 && free; ++dx) {
                    const auto it = kept.find(key(c.x() + dx, c.y() + dy, c.z() + dz));
                    if (it == kept.end()) {
                        continue;
                    }
                    for (std::size_t j : it->second) {
                        if ((points[j] - points[i]).squaredNorm() < r2) {
                            free = false;
                            break;
                        }
                    }
                }
            }
        }
        if (free) {
            kept[key(c.x(), c.y(), c.z())].push_back(i);
            out.push_back(i);
        }
    }
    return out;
}

}  // namespace spindrift::geometry
