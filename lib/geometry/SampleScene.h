#pragma once

#include "core/Dictionary.h"
#include "core/FluidProperties.h"
#include "core/Log.h"
#include "core/Motion.h"
#include "core/SolidProperties.h"
#include "core/Types.h"
#include "geometry/BoundarySampler.h"
#include "geometry/FluidSampler.h"
#include "geometry/Lattice.h"
#include "geometry/Shape.h"
#include "geometry/SignedDistanceGrid.h"
#include "geometry/TriangleMesh.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace spindrift::geometry {

/// One boundary after sampling: particles in the body frame (the world frame for a static
/// one), its motion, and its signed distance and surface for the solver and the renderer.
struct SampledBoundary {
    std::string name;
    BoundaryParticles particles;  ///< positions and normals in the body frame
    Motion motion;
    Dictionary motionDict;  ///< as given (type none when absent), for particleProperties
    int layers = 1;
    SignedDistanceGrid distance;  ///< body frame, class level set
    TriangleMesh surface;         ///< its zero level, body frame
    /// A rigid body's solid of unit density (body frame), for particleProperties.
    std::optional<SolidProperties> solid;
};

/// One fluid region after sampling, for the log and particleProperties.
struct RegionReport {
    std::string name;
    std::string kind;            ///< shape kind ("box", "mesh", "union", ...)
    std::size_t count = 0;       ///< particles after the gap removal
    double sampledVolume = 0;    ///< count * particle volume, m^3
    double referenceVolume = 0;  ///< analytic or mesh volume, m^3; NaN when unknown
};

/// Everything sphSample makes.
struct SampleResult {
    FluidParticles fluid;
    std::vector<SampledBoundary> boundaries;
    std::vector<RegionReport> regions;
    std::size_t removedNearBoundaries = 0;
    Dictionary particleProperties;  ///< constant/particleProperties
};

/// `system/sampleDict`: what sphSample makes from which geometry. Reading it validates
/// everything (shapes, meshes loaded and voxelised, phases, numbers) so that a bad entry is
/// an error before anything is sampled or written; sample() then adds the errors only
/// sampling can find (an empty region, regions of different phases overlapping).
///
/// | key               | meaning                                                   | default |
/// |-------------------|-----------------------------------------------------------|---------|
/// | particleSpacing   | fluid lattice spacing s (m), > 0                          | required |
/// | lattice           | cubic or hcp                                              | cubic |
/// | latticeOrigin     | a point of one lattice shared by all regions (m)          | per region: box min + s/2 |
/// | jitter            | random displacement / s, in [0, 0.5)                      | 0 |
/// | seed              | jitter and Poisson disk seed                              | 1 |
/// | gap               | no fluid particle closer than this to a boundary particle | 0.9 s (wallClearance) |
/// | kernelSupport     | support of the boundary volume sum (m)                    | 2 s |
/// | boundaryLayers    | layers of boundary particles                              | max(1, ceil((support - gap)/s)) |
/// | meshVoxelSize     | voxel of mesh distance grids (m)                          | s / 2 |
/// | distanceVoxelSize | voxel of the boundary distance grids (m; halved for a thinner body) | s |
/// | domain            | { min (..); max (..); } : nothing is sampled outside      | required |
/// | fluid             | { <region> { <shape>; phase; U; velocityField; ocean; fraction; } } | required |
/// | boundaries        | { <name> { <shape>; layers; motion { ... } } }            | none |
///
/// Shapes are described in ShapeFactory.h; docs/sphSample.md has the whole reference.
class SampleScene {
public:
    /// `gravity` orients oceans (up = -g); `caseDir` resolves mesh files.
    SampleScene(const Dictionary& sampleDict,
                const FluidProperties& fluidProperties,
                const Vec3d& gravity,
                const std::filesystem::path& caseDir);
    ~SampleScene();

    /// Samples the fluid and the boundaries, logging one line per region and boundary.
    SampleResult sample(Log& log) const;

    const Lattice& lattice() const { return lattice_; }
    const std::vector<Phase>& phases() const { return phases_; }

private:
    struct Boundary {
        std::string name;
        std::shared_ptr<const Shape> shape;
        int layers = 1;
        Motion motion;
        Dictionary motionDict;
    };

    /// Refuses, naming the key, a scene whose particles or distance grids cannot fit in the
    /// memory free now (core/MemoryBudget.h), before sample() allocates any of them.
    void checkMemory(const Dictionary& sampleDict) const;

    Lattice lattice_{Lattice::Type::cubic, 1.0, Vec3d::Zero()};
    bool sharedLattice_ = false;
    double jitter_ = 0;
    std::uint64_t seed_ = 1;
    double gap_ = 0;
    double support_ = 0;
    double distanceVoxel_ = 0;
    BoundingBox domain_;
    std::vector<Phase> phases_;
    std::vector<FluidRegion> regions_;
    std::vector<Boundary> boundaries_;
    std::vector<std::string> readWarnings_;  ///< found while reading, logged by sample()
};

}  // namespace spindrift::geometry
