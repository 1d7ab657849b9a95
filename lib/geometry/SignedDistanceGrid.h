#pragma once

#include "core/Types.h"
#include "geometry/BoundingBox.h"
#include "geometry/TriangleMesh.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace spindrift::geometry {

class Shape;

/// A narrow-band signed distance field on a sparse OpenVDB level set grid (a FloatGrid of
/// class GRID_LEVEL_SET): negative inside, exact to interpolation error within the band,
/// +/- the band width (with the right sign) beyond it. The one place Spindrift keeps its
/// OpenVDB includes for distances (they cost ~20 s per translation unit); code that needs
/// the grid itself (the renderer) includes geometry/OpenVdb.h.
///
/// Meshes are converted with OpenVDB's meshToVolume (Alden; OpenVDB 10 tools/MeshToVolume.h):
/// it voxelises the triangles, sweeps the exterior sign in from the grid's faces along
/// scanlines up to the surface voxels and then floods it, so the inside/outside answer does
/// not depend on the triangles' orientation (flipped triangles are harmless) and holes
/// smaller than about a voxel are closed by the surface voxels around them. That is why
/// Spindrift uses it for mesh inside tests, rather than a generalised winding number (which
/// sums signed solid angles, so a flipped triangle subtracts) or ray parity (a ray through a
/// hole flips its answer): the same grid then serves the gap to boundaries, the solver's
/// wall distance and the renderer.
///
/// Copies share the (immutable) grid. Queries are thread-safe.
class SignedDistanceGrid {
public:
    /// Level set of a closed triangle mesh: voxels of `voxelSize` (m), active within
    /// `exteriorWidth` outside and `interiorWidth` inside the surface (m, at least a voxel).
    static SignedDistanceGrid fromMesh(const TriangleMesh& mesh,
                                       double voxelSize,
                                       double exteriorWidth,
                                       double interiorWidth);
    /// Level set of any shape, evaluated at the voxel centres of `region` (m) within
    /// `halfWidth` (m) of its surface; outside `region` the grid reads as outside.
    static SignedDistanceGrid fromShape(const Shape& shape,
                                        double voxelSize,
                                        double halfWidth,
                                        const BoundingBox& region);
    /// Reads grid `gridName` of a .vdb file.
    static SignedDistanceGrid read(const std::filesystem::path& file,
                                   const std::string& gridName = "surface");

    SignedDistanceGrid();
    ~SignedDistanceGrid();
    SignedDistanceGrid(const SignedDistanceGrid&);
    SignedDistanceGrid& operator=(const SignedDistanceGrid&);

    /// Signed distance at `p` (m), trilinear.
    double value(const Vec3d& p) const;
    /// Many values at once, in parallel: out[i] = value(points[i]).
    void values(const std::vector<Vec3d>& points, std::vector<double>& out) const;
    /// Gradient of the trilinear field (unit length near the surface), central differences
    /// over half a voxel.
    Vec3d gradient(const Vec3d& p) const;

    double voxelSize() const;
    double exteriorWidth() const;
    double interiorWidth() const;
    std::size_t activeVoxelCount() const;
    /// World bounds of the active voxels.
    BoundingBox activeBounds() const;
    bool valid() const { return impl_ != nullptr; }

    /// The iso-surface `isovalue` (m) as an outward oriented triangle mesh (OpenVDB
    /// volumeToMesh, quads split in two; `adaptivity` 0..1 merges flat regions).
    TriangleMesh isoSurface(double isovalue = 0.0, double adaptivity = 0.0) const;

    /// Writes the grid named `gridName` with class level set to a .vdb file, atomically.
    void write(const std::filesystem::path& file, const std::string& gridName = "surface") const;

    struct Impl;
    const Impl* impl() const { return impl_.get(); }
    explicit SignedDistanceGrid(std::shared_ptr<const Impl> impl);

private:
    std::shared_ptr<const Impl> impl_;
};

}  // namespace spindrift::geometry
