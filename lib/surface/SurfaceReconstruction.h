#pragma once

#include "core/Error.h"
#include "geometry/BoundingBox.h"
#include "geometry/TriangleMesh.h"
#include "surface/AttributeInterpolation.h"
#include "surface/MeshDecimation.h"
#include "surface/MeshSmoothing.h"
#include "surface/NarrowBandGrid.h"
#include "surface/ParticleGrid.h"
#include "surface/ScalarField.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace spindrift {
class Dictionary;
class Log;
}  // namespace spindrift

namespace spindrift::surface {

/// Everything sphSurface reads from system/surfaceDict.
///
/// | key | meaning | required | default |
/// |---|---|---|---|
/// | particleRadius | r, m (splashsurf -r) | yes | |
/// | smoothingLength | l in r; kernel support h = 2 l r (splashsurf -l) | no | 2 |
/// | cubeSize | grid cell in r (splashsurf -c) | no | 0.5 |
/// | field | sub-dictionary: `type` (see Register.cpp) and the method's keys; `isoValue` is splashsurf's -t | no | { type colourField; } |
/// | blockCells | narrow-band block edge, cells | no | 4 |
/// | bounds | ((x0 y0 z0) (x1 y1 z1)): particles outside are left out | no | none |
/// | mesh/smoothing | see MeshSmoothing | no | none |
/// | mesh/decimation | see MeshDecimation | no | none |
/// | mesh/normals | write vertex normals | no | yes |
/// | mesh/attributes | particle fields to interpolate onto the vertices | no | (U) when present |
/// | write/ply, write/obj, write/vdb | output files | no | yes, no, yes |
struct SurfaceSettings {
    FieldSettings field;
    int blockCells = 4;
    std::optional<geometry::BoundingBox> bounds;
    MeshSmoothing::Settings smoothing;
    MeshDecimation::Settings decimation;
    bool normals = true;
    /// Names of the fields to interpolate; empty with `defaultAttributes` means "U if the
    /// set has it".
    std::vector<std::string> attributes;
    bool defaultAttributes = true;
    bool writePly = true, writeObj = false, writeVdb = true;
    /// Where cubeSize was read (or the dictionary, for the default): the key a grid too
    /// large for memory is reported at.
    SourceLocation cubeSizeWhere;
    std::string cubeSizeKey = "cubeSize";

    /// Reads the table above, except `field` (see SurfaceReconstruction). Unknown keys are
    /// left for reportUnused().
    static SurfaceSettings read(const Dictionary& d);
};

/// Wall-clock seconds of the stages of one reconstruction.
struct SurfaceTimings {
    double sort = 0, prepare = 0, band = 0, mesh = 0, post = 0, total = 0;
};

/// The pipeline from particles to a surface: bin the particles (ParticleGrid), prepare the
/// scalar field (densities, anisotropy), sample it in a narrow band (NarrowBandGrid), run
/// marching cubes, then optional decimation and smoothing, vertex normals and attributes.
/// The grid is laid out from the particles' bounding box padded by the field's reach and
/// two blocks, its origin snapped to whole blocks so that successive frames share a lattice.
///
/// ```cpp
/// SurfaceReconstruction rec(dict);               // validates everything
/// rec.run(x, y, z, n, {{"U", 3, u}}, &log);       // log: per-stage timers
/// rec.mesh().save("surface.ply");
/// VdbWriter::write("surface.vdb", rec.band(), {});
/// ```
class SurfaceReconstruction {
public:
    /// Reads the settings and creates the field (`field/type`); throws Error with file:line
    /// for a bad entry.
    explicit SurfaceReconstruction(const Dictionary& surfaceDict);
    /// From settings and a field made by the caller (tests, benchmarks).
    SurfaceReconstruction(const SurfaceSettings& settings, std::unique_ptr<ScalarField> field);
    ~SurfaceReconstruction();
    /// Movable: the band refers to the grid and field through stable heap addresses.
    SurfaceReconstruction(SurfaceReconstruction&&) noexcept;
    SurfaceReconstruction& operator=(SurfaceReconstruction&&) noexcept;

    const SurfaceSettings& settings() const { return settings_; }
    const ScalarField& field() const { return *field_; }

    /// Reconstructs the surface of `n` particles (world coordinates, m). Positions must be
    /// finite (an Error names the first that is not). `log`: per-stage timers, may be null.
    void run(const Real* x,
             const Real* y,
             const Real* z,
             std::size_t n,
             const std::vector<ParticleAttribute>& attributes = {},
             Log* log = nullptr);

    /// Results of the last run().
    const geometry::TriangleMesh& mesh() const { return mesh_; }
    geometry::TriangleMesh& mesh() { return mesh_; }
    /// Throws Error before the first run() or when it had no particles.
    const NarrowBandGrid& band() const;
    const ParticleGrid& grid() const;
    bool hasBand() const { return band_ != nullptr; }
    std::size_t particleCount() const { return particles_; }
    const SurfaceTimings& timings() const { return timings_; }

private:
    SurfaceSettings settings_;
    std::unique_ptr<ScalarField> field_;
    std::unique_ptr<ParticleGrid> grid_;
    std::unique_ptr<NarrowBandGrid> band_;
    geometry::TriangleMesh mesh_;
    std::size_t particles_ = 0;
    SurfaceTimings timings_;
};

}  // namespace spindrift::surface
