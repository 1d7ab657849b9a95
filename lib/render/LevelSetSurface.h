#pragma once

#include "core/Types.h"
#include "render/VoxelGrid.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

namespace spindrift::render {

/// A narrow-band signed-distance level set (OpenVDB FloatGrid `surface` written by sphSurface:
/// negative inside the fluid) ray cast directly, without a mesh, by sphere tracing (Hart 1996,
/// "Sphere tracing"; Ihmsen et al. 2014, section 7.2).
///
/// The trace visits only the leaf-node spans that hold active (narrow-band) voxels, found with
/// OpenVDB's VolumeRayIntersector: outside the band the sign cannot change, so the surface can
/// only be crossed inside these spans. Within a span it steps by |phi| (trilinear BoxSampler),
/// at least a tenth of a voxel, until phi changes sign or falls below a hundredth of a voxel,
/// then refines the root by bisection between the last two points. The normal is the normalised
/// central-difference gradient of phi.
///
/// OpenVDB stays in the translation units: LevelSetSurface.cpp (and VoxelGrid.cpp).
class LevelSetSurface : public VoxelGrid {
public:
    /// Reads grid `gridName` from a .vdb file, or from a folder's `<gridName>.vdb` or else the
    /// first of its `*.vdb` files that holds the grid. Throws spindrift::Error naming the file and
    /// the grid when it is missing, not a float grid, empty, or has non-uniform voxels.
    static std::unique_ptr<LevelSetSurface> read(const std::filesystem::path& file,
                                                 const std::string& gridName = "surface");

    /// A level set from dense signed distances `values` (m; dims[0] * dims[1] * dims[2], x
    /// fastest) of voxels centred at origin + voxelSize * (i, j, k). Voxels with |phi| below
    /// `halfWidth` (m) form the narrow band; the others take the background value +-halfWidth.
    static std::unique_ptr<LevelSetSurface> fromDense(const Vec3f& origin,
                                                      float voxelSize,
                                                      const std::array<int, 3>& dims,
                                                      std::span<const float> values,
                                                      float halfWidth);

    ~LevelSetSurface();

    /// Writes the grid as `gridName` (class level set) to a .vdb file, atomically.
    void write(const std::filesystem::path& file, const std::string& gridName = "surface") const;

    /// First crossing of the zero level along origin + t dir (dir unit) with t in (tMin, tMax):
    /// returns true and sets t (m) and the unit outward normal. Thread safe.
    bool intersect(const Vec3f& origin,
                   const Vec3f& dir,
                   float tMin,
                   float tMax,
                   float& t,
                   Vec3f& normal) const;

    /// Signed distance at world point p (m), trilinear; the background value far away.
    float distance(const Vec3f& p) const;

private:
    explicit LevelSetSurface(std::unique_ptr<Data> data);
};

}  // namespace spindrift::render
