#pragma once

#include "core/Motion.h"
#include "core/TimeFolders.h"
#include "geometry/TriangleMesh.h"
#include "render/RenderSettings.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace spindrift {
class Case;
}

namespace spindrift::render {

/// Seconds per stage of one view of one frame, as the log reports them.
struct StageTimes {
    double load = 0.0;       ///< reading meshes, grids and particle fields
    double bvh = 0.0;        ///< building the Embree BVH
    double surface = 0.0;    ///< tracing and shading surfaces (and the level set)
    double volume = 0.0;     ///< the density volume: shadow cache and integration
    double particles = 0.0;  ///< particle colours and geometry, the screen-space preview
    double write = 0.0;      ///< tone mapping, legend and PNG
};

/// What one rendered view of one time produced.
struct ViewResult {
    std::string view;
    std::filesystem::path file;
    StageTimes times;
    RenderStats stats;
    std::size_t triangles = 0;
    std::size_t particles = 0;
};

/// Renders a case's time folders as renderDict describes: for each time and view, loads what
/// the view draws (`<t>/surface/*.ply`, `constant/geometry/*`, the walls
/// `constant/boundary/<name>.ply` moved to the frame's time, the `density` and `surface`
/// grids of `<t>/surface/*.vdb`, the particle sets `<t>/fluid` and `<t>/whitewater`), builds
/// the scene, renders it, and writes `postProcessing/sphRender/<view>/<view>_<time>.png` (or
/// `.exr`) atomically. Static geometry and walls are read once; one BVH serves every view of a
/// frame that draws the same layers. sphSurface's PLY meshes go through geometry::PlyReader.
///
/// A missing input is an Error naming the file and what makes it (`run sphSurface`); check()
/// finds these for every selected time before anything is rendered.
class CaseRenderer {
public:
    CaseRenderer(const Case& run, RenderSettings settings);

    /// Throws the first missing-input Error for time `t` and `views`, without reading data.
    void check(const Instant& t, const std::vector<const ViewSettings*>& views) const;

    /// Renders `views` of time `t`; `frame` seeds the sampling pattern.
    std::vector<ViewResult> render(const Instant& t,
                                   const std::vector<const ViewSettings*>& views,
                                   std::uint32_t frame);

    /// Writes `<view>/<view>.ffconcat`, the view's images in time order for ffmpeg
    /// (`ffmpeg -f concat -i front.ffconcat front.mp4`), since time names do not sort.
    void writeSequence(const std::string& view) const;

    /// postProcessing/sphRender/<view>/<view>_<time>.png (.exr with `format exr`)
    std::filesystem::path outputPath(const std::string& view, const std::string& timeName) const;

    const RenderSettings& settings() const { return settings_; }
    /// The geometry files read from constant/geometry.
    const std::vector<std::filesystem::path>& geometryFiles() const { return geometryFiles_; }
    /// The wall surfaces constant/boundary/<name>.ply the boundary layer draws.
    const std::vector<std::filesystem::path>& boundaryFiles() const { return boundaryFiles_; }
    /// The walls at time `t`, world frame: each body-frame surface placed by its motion, a
    /// dynamic body's by `<t>/uniform/rigidBodies`.
    std::vector<geometry::TriangleMesh> boundaryMeshes(const Instant& t);

private:
    struct Inputs;
    struct ParticleLook;

    float particleRadius(float configured, const std::string& key) const;
    std::vector<std::filesystem::path> surfaceMeshes(const Instant& t) const;

    // render's steps: what the views draw, read once per time, the particles' colours, and
    // per view its scene (shared by views that draw the same layers), image and file.
    Inputs readInputs(const Instant& t, const std::vector<const ViewSettings*>& views);
    void readParticleSets(const Instant& t,
                          const std::vector<const ViewSettings*>& views,
                          Inputs& in) const;
    ParticleLook particleLook(const std::vector<const ViewSettings*>& views,
                              const Inputs& in) const;
    std::unique_ptr<Scene> buildScene(const ViewSettings& view,
                                      const Inputs& in,
                                      const ParticleLook& look,
                                      StageTimes& times) const;
    void countPrimitives(const ViewSettings& view, const Inputs& in, ViewResult& r) const;
    RenderOutput renderView(const ViewSettings& view,
                            const Scene& scene,
                            const Environment& env,
                            const Inputs& in,
                            std::uint32_t frame,
                            ViewResult& r) const;
    void writeView(const ViewSettings& view,
                   const Instant& t,
                   const Inputs& in,
                   const ParticleLook& look,
                   Image& image,
                   ViewResult& r) const;

    const Case& run_;
    RenderSettings settings_;
    std::vector<std::filesystem::path> geometryFiles_;
    std::vector<geometry::TriangleMesh> geometry_;
    bool geometryLoaded_ = false;
    std::vector<std::filesystem::path> boundaryFiles_;
    std::vector<geometry::TriangleMesh> boundary_;  ///< body frame, read once
    std::vector<Motion> boundaryMotion_;
};

}  // namespace spindrift::render
