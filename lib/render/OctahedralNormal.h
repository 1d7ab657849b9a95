#pragma once

#include "core/Types.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace spindrift::render {

/// A unit vector packed into 32 bits by the octahedral map (Meyer et al. 2010, "On
/// floating-point normal vectors"; Cigolle et al. 2014, "A survey of efficient representations
/// for independent unit vectors", section 3.1): n / |n|_1 projects the sphere onto the
/// octahedron |x| + |y| + |z| = 1, whose lower half folds over the upper one into the square
/// [-1, 1]^2; x and y are then stored as 16-bit fixed point. The largest angular error is
/// under 7e-5 rad (half a step of 2 / 65535 in the square, stretched by at most sqrt(18) on
/// the way to the sphere), far below what shading shows.
///
/// The renderer keeps a mesh's vertex normals this way, three per triangle, so that a hit
/// reads one 12-byte record instead of the triangle's indices and three scattered normals.
struct OctahedralNormal {
    /// Packs the unit (or any non-zero) vector n; the zero vector packs as +z.
    static std::uint32_t encode(const Vec3f& n) {
        const float l1 = std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z());
        float x = l1 > 0.0f ? n.x() / l1 : 0.0f;
        float y = l1 > 0.0f ? n.y() / l1 : 0.0f;
        if (l1 > 0.0f && n.z() < 0.0f) {
            const float fx = (1.0f - std::abs(y)) * (x >= 0.0f ? 1.0f : -1.0f);
            const float fy = (1.0f - std::abs(x)) * (y >= 0.0f ? 1.0f : -1.0f);
            x = fx;
            y = fy;
        }
        const auto quantise = [](float s) {
            return std::uint32_t(std::lround((std::clamp(s, -1.0f, 1.0f) + 1.0f) * 32767.5f));
        };
        return quantise(x) | (quantise(y) << 16);
    }

    /// The unit vector of a packed one.
    static Vec3f decode(std::uint32_t packed) {
        const float x = float(packed & 0xFFFFu) * (1.0f / 32767.5f) - 1.0f;
        const float y = float(packed >> 16) * (1.0f / 32767.5f) - 1.0f;
        const float z = 1.0f - std::abs(x) - std::abs(y);
        // The lower half: fold back by the amount z is below the equator.
        const float t = std::max(-z, 0.0f);
        const Vec3f n(x + (x >= 0.0f ? -t : t), y + (y >= 0.0f ? -t : t), z);
        return n.normalized();
    }
};

}  // namespace spindrift::render
