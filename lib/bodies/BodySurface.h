#pragma once

#include "core/Types.h"

#include <array>
#include <filesystem>
#include <vector>

namespace spindrift::bodies {

/// A boundary's closed surface as sphSample wrote it (`constant/boundary/<name>.ply`, in the
/// body frame, which for a rigid body is the world at the start): the shape its mass, its
/// inertia and its contacts are made of.
struct BodySurface {
    std::vector<Vec3f> vertices;
    std::vector<std::array<int, 3>> triangles;

    /// Throws spindrift::Error naming the file when it is missing or holds no triangles.
    static BodySurface read(const std::filesystem::path& file);
    /// A wall's surface for contact: the zero level of its distance grid `vdb` meshed with
    /// flat regions merged (a tank's floor a few large triangles rather than thousands,
    /// each of which a resting body's contact clips against), else the surface `ply`.
    static BodySurface forContact(const std::filesystem::path& vdb,
                                  const std::filesystem::path& ply);
};

}  // namespace spindrift::bodies
