#pragma once

#include "core/Types.h"

#include <array>
#include <utility>
#include <vector>

namespace spindrift::test {

/// A closed box [lo, hi] as 8 vertices and 12 triangles, outward (inward when `flip`): the
/// surface a rigid body's mass properties and contact hull are made of.
struct BoxSurface {
    std::vector<Vec3f> vertices;
    std::vector<std::array<int, 3>> triangles;

    BoxSurface(const Vec3f& lo, const Vec3f& hi, bool flip = false) {
        for (int k = 0; k < 8; ++k) {
            vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                                  k & 4 ? hi.z() : lo.z());
        }
        const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        for (const auto& f : faces) {
            triangles.push_back({f[0], f[1], f[2]});
            triangles.push_back({f[0], f[2], f[3]});
            if (flip) {
                std::swap(triangles[triangles.size() - 2][1], triangles[triangles.size() - 2][2]);
                std::swap(triangles.back()[1], triangles.back()[2]);
            }
        }
    }
};

}  // namespace spindrift::test
