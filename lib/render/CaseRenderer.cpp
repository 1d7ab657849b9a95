#include "render/CaseRenderer.h"

#include "core/AtomicFile.h"
#include "core/Case.h"
#include "core/Error.h"
#include "core/FieldIO.h"
#include "core/Parallel.h"
#include "core/RigidBodyRecord.h"
#include "core/Stopwatch.h"
#include "geometry/PlyReader.h"
#include "render/ColorLegend.h"
#include "render/ColorMap.h"
#include "render/DensityVolume.h"
#include "render/LevelSetSurface.h"
#include "render/Renderer.h"
#include "render/Scene.h"
#include "render/ScreenSpaceFluid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <map>
#include <memory>

namespace spindrift::render {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

/// `*` matches any run of characters, everything else itself (shell-style file patterns).
bool matches(std::string_view pattern, std::string_view name) {
    if (pattern.empty()) {
        return name.empty();
    }
    if (pattern[0] == '*') {
        for (std::size_t i = 0; i <= name.size(); ++i) {
            if (matches(pattern.substr(1), name.substr(i))) {
                return true;
            }
        }
        return false;
    }
    return !name.empty() && pattern[0] == name[0] && matches(pattern.substr(1), name.substr(1));
}

bool isMeshFile(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    for (const char* e :
         {".obj", ".stl", ".ply", ".off", ".gltf", ".glb", ".fbx", ".dae", ".3ds"}) {
        if (ext == e) {
            return true;
        }
    }
    return false;
}

/// Per-particle scalar of `field`: the value, or the magnitude of a vector.
std::vector<float> scalarOf(const Field& f) {
    if (f.type() == FieldType::vector) {
        const auto v = f.asVectors<float>();
        std::vector<float> out(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) {
            out[i] = v[i].norm();
        }
        return out;
    }
    if (f.type() == FieldType::label) {
        const auto v = f.values<std::int32_t>();
        return std::vector<float>(v.begin(), v.end());
    }
    return f.values<float>();
}

/// Layers that live in the Embree scene, as a bit mask: views with the same mask share a BVH.
unsigned sceneMask(const ViewSettings& v) {
    unsigned m = 0;
    for (Layer l :
         {Layer::surface, Layer::geometry, Layer::boundary, Layer::particles, Layer::whitewater}) {
        if (v.draws(l)) {
            m |= 1u << unsigned(l);
        }
    }
    return m;
}

/// Whether any of `views` draws layer `l`.
bool anyDraws(const std::vector<const ViewSettings*>& views, Layer l) {
    return std::any_of(views.begin(), views.end(),
                       [&](const ViewSettings* v) { return v->draws(l); });
}

/// The scene's first material, the level set's: buildScene adds it before any other.
constexpr int levelSetMaterial = 0;

}  // namespace

CaseRenderer::CaseRenderer(const Case& run, RenderSettings settings)
    : run_(run), settings_(orientToGravity(std::move(settings), run.gravity().cast<float>())) {
    const fs::path dir = run_.path("constant/geometry");
    if (settings_.geometry.files.empty()) {
        if (fs::is_directory(dir)) {
            for (const auto& e : fs::directory_iterator(dir)) {
                if (e.is_regular_file() && isMeshFile(e.path())) {
                    geometryFiles_.push_back(e.path());
                }
            }
            std::sort(geometryFiles_.begin(), geometryFiles_.end());
        }
    } else {
        for (const auto& f : settings_.geometry.files) {
            geometryFiles_.push_back(dir / f);
        }
    }
    const fs::path walls = run_.path("constant/boundary");
    if (settings_.boundary.names.empty()) {
        if (fs::is_directory(walls)) {
            for (const auto& e : fs::directory_iterator(walls)) {
                if (e.is_regular_file() && e.path().extension() == ".ply") {
                    boundaryFiles_.push_back(e.path());
                }
            }
            std::sort(boundaryFiles_.begin(), boundaryFiles_.end());
        }
    } else {
        for (const auto& n : settings_.boundary.names) {
            boundaryFiles_.push_back(walls / (n + ".ply"));
        }
    }
    for (const auto& [name, material] : settings_.boundary.materials) {
        if (std::none_of(boundaryFiles_.begin(), boundaryFiles_.end(),
                         [&](const fs::path& f) { return f.stem() == name; })) {
            std::string found;
            for (const auto& f : boundaryFiles_) {
                found += (found.empty() ? "" : ", ") + f.stem().string();
            }
            throw Error(run_.path("system/renderDict").string() + ": boundary/materials/" + name +
                        ": expected the name of a boundary drawn, found '" + name +
                        "' (drawn: " + (found.empty() ? "none" : found) + ")");
        }
    }
}

std::vector<geometry::TriangleMesh> CaseRenderer::boundaryMeshes(const Instant& t) {
    if (boundary_.empty()) {
        const auto props = run_.findParticleProperties();
        for (const auto& f : boundaryFiles_) {
            boundary_.push_back(geometry::PlyReader::load(f));
            boundaryMotion_.push_back(props ? props->motion(f.stem().string()) : Motion());
        }
    }
    // Dynamic bodies are where sphSolve wrote them; before its first write, at the start.
    std::map<std::string, RigidBodyRecord> bodies;
    const fs::path record = run_.timePath(t) / "uniform" / "rigidBodies";
    if (std::any_of(boundaryMotion_.begin(), boundaryMotion_.end(),
                    [](const Motion& m) { return m.dynamic(); }) &&
        fs::is_regular_file(record)) {
        bodies = RigidBodyRecord::read(record);
    }
    std::vector<geometry::TriangleMesh> out = boundary_;
    for (std::size_t b = 0; b < out.size(); ++b) {
        if (!boundaryMotion_[b].moving()) {
            continue;
        }
        // sphSample stores walls in the body frame: x_world = pose(t) x_body.
        RigidPose pose;
        if (!boundaryMotion_[b].dynamic()) {
            pose = boundaryMotion_[b].pose(t.value);
        } else if (const auto it = bodies.find(boundaryFiles_[b].stem().string());
                   it != bodies.end()) {
            pose = it->second.pose();
        }
        Eigen::Affine3d toWorld = Eigen::Affine3d::Identity();
        toWorld.translate(pose.position);
        toWorld.rotate(pose.orientation);
        out[b].transform(toWorld);
    }
    return out;
}

fs::path CaseRenderer::outputPath(const std::string& view, const std::string& timeName) const {
    const char* ext = settings_.format == RenderSettings::Format::exr ? ".exr" : ".png";
    return run_.path("postProcessing/sphRender") / view / (view + "_" + timeName + ext);
}

float CaseRenderer::particleRadius(float configured, const std::string& key) const {
    if (configured > 0.0f) {
        return configured;
    }
    if (const auto p = run_.findParticleProperties()) {
        return 0.5f * static_cast<float>(p->spacing());
    }
    throw Error(run_.path("system/renderDict").string() + ": " + key +
                ": no radius given and no constant/particleProperties to take half the spacing "
                "of; give the particle radius (m)");
}

std::vector<fs::path> CaseRenderer::surfaceMeshes(const Instant& t) const {
    const fs::path dir = run_.setPath(t, "surface");
    std::vector<fs::path> files;
    if (fs::is_directory(dir)) {
        for (const auto& e : fs::directory_iterator(dir)) {
            if (e.is_regular_file() &&
                matches(settings_.surface.pattern, e.path().filename().string())) {
                files.push_back(e.path());
            }
        }
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
        throw Error((dir / settings_.surface.pattern).string() +
                    ": no surface mesh (run sphSurface)");
    }
    return files;
}

void CaseRenderer::check(const Instant& t, const std::vector<const ViewSettings*>& views) const {
    const auto need = [&](Layer l) { return anyDraws(views, l); };
    if (need(Layer::surface)) {
        surfaceMeshes(t);
    }
    if (need(Layer::geometry)) {
        if (geometryFiles_.empty()) {
            throw Error(
                run_.path("constant/geometry").string() +
                ": no geometry files (put the tank's OBJ/STL/PLY there, as sphSample reads them)");
        }
        for (const auto& f : geometryFiles_) {
            if (!fs::exists(f)) {
                throw Error(f.string() +
                            ": no such geometry file (listed in renderDict geometry/files)");
            }
        }
    }
    if (need(Layer::boundary)) {
        if (boundaryFiles_.empty()) {
            throw Error(run_.path("constant/boundary").string() +
                        "/*.ply: no wall surface (run sphSample)");
        }
        for (const auto& f : boundaryFiles_) {
            if (!fs::exists(f)) {
                throw Error(f.string() +
                            ": no such wall surface (run sphSample, or check "
                            "renderDict boundary/names)");
            }
        }
    }
    for (Layer l : {Layer::volume, Layer::levelSet}) {
        if (need(l)) {
            const fs::path dir = run_.setPath(t, "surface");
            bool any = false;
            if (fs::is_directory(dir)) {
                for (const auto& e : fs::directory_iterator(dir)) {
                    any |= e.path().extension() == ".vdb";
                }
            }
            if (!any) {
                const std::string& grid =
                    l == Layer::volume ? settings_.volume.grid : settings_.levelSet.grid;
                throw Error((dir / (grid + ".vdb")).string() + ": no such file (run sphSurface)");
            }
        }
    }
    const auto needSet = [&](const std::string& set, const char* hint) {
        const fs::path p = run_.setPath(t, set) / "positions";
        if (!fs::exists(p)) {
            throw Error(p.string() + ": no such file (" + hint + ")");
        }
    };
    if (need(Layer::particles)) {
        needSet(settings_.particles.set,
                settings_.particles.set == "whitewater" ? "run sphFoam" : "run sphSolve");
        if (settings_.particles.field != "none") {
            const fs::path f = run_.setPath(t, settings_.particles.set) / settings_.particles.field;
            if (!fs::exists(f)) {
                throw Error(f.string() + ": no such field (renderDict particles/field)");
            }
        }
    }
    if (need(Layer::screenSpace)) {
        needSet(settings_.screenSpace.set, "run sphSolve");
    }
    if (need(Layer::whitewater)) {
        needSet(settings_.whitewater.set, "run sphFoam");
        const fs::path f = run_.setPath(t, settings_.whitewater.set) / "type";
        if (!fs::exists(f)) {
            throw Error(f.string() + ": no such file (run sphFoam)");
        }
    }
}

/// What the views of one time draw, read once for all of them.
struct CaseRenderer::Inputs {
    std::vector<geometry::TriangleMesh> surfaces;
    std::vector<geometry::TriangleMesh> walls;  ///< at the frame's time
    std::unique_ptr<DensityVolume> volume;
    std::unique_ptr<LevelSetSurface> levelSet;
    std::vector<Vec3f> fluid;
    std::vector<float> fluidValues;  ///< the scalar the fluid particles are coloured by
    std::vector<Vec3f> previewPositions;
    std::vector<Vec3f> foam;
    std::vector<Index> foamType;
};

/// How the particles of one time look: colours (and the fluid's colour range) and radii.
struct CaseRenderer::ParticleLook {
    explicit ParticleLook(ColorMap map) : cmap(std::move(map)) {}

    ColorMap cmap;
    std::pair<float, float> range{0.0f, 1.0f};
    std::vector<Vec3f> fluidColours;
    float fluidRadius = 0.0f;
    std::vector<Vec3f> foamColours;
    float foamRadius = 0.0f;
};

std::vector<ViewResult> CaseRenderer::render(const Instant& t,
                                             const std::vector<const ViewSettings*>& views,
                                             std::uint32_t frame) {
    check(t, views);
    StageTimes shared;
    auto t0 = Clock::now();
    Inputs in = readInputs(t, views);  // the volume is prepared below
    shared.load = secondsSince(t0);

    const Environment env(settings_.sky, settings_.sun, settings_.background);
    // The volume's per-frame cache is built while the scene below is (Embree's BVH build is
    // mostly serial here: 0.43 s on two threads against 0.49 s on one for a 2M-triangle
    // surface); joined before the first view renders.
    std::future<void> volumeReady;
    if (in.volume) {
        const int threads = threadCount();
        volumeReady = std::async(std::launch::async, [&, threads] {
            setThreadCount(threads);  // OpenMP's thread count is per thread
            in.volume->prepare(settings_.volume.settings, env);
        });
    }

    t0 = Clock::now();
    const ParticleLook look = particleLook(views, in);
    shared.particles = secondsSince(t0);

    std::map<unsigned, std::unique_ptr<Scene>> scenes;
    std::vector<ViewResult> results;
    bool volumeCharged = false;
    for (const ViewSettings* view : views) {
        ViewResult r;
        r.view = view->name;
        auto& scene = scenes[sceneMask(*view)];
        if (!scene) {
            scene = buildScene(*view, in, look, r.times);
        }
        countPrimitives(*view, in, r);
        if (volumeReady.valid()) {
            volumeReady.get();  // rethrows what the preparation threw
            shared.volume = in.volume->prepareSeconds();
        }
        RenderOutput out = renderView(*view, *scene, env, in, frame, r);
        writeView(*view, t, in, look, out.image, r);
        if (results.empty()) {
            // Reading inputs and particle colours serve every view: charged to the first.
            r.times.load += shared.load;
            r.times.particles += shared.particles;
        }
        if (!volumeCharged && view->draws(Layer::volume)) {
            r.times.volume += shared.volume;  // the shadow cache, built once for the frame
            volumeCharged = true;
        }
        results.push_back(std::move(r));
    }
    return results;
}

CaseRenderer::Inputs CaseRenderer::readInputs(const Instant& t,
                                              const std::vector<const ViewSettings*>& views) {
    Inputs in;
    if (anyDraws(views, Layer::geometry) && !geometryLoaded_) {
        for (const auto& f : geometryFiles_) {
            geometry_.push_back(geometry::PlyReader::load(f));
        }
        geometryLoaded_ = true;
    }
    if (anyDraws(views, Layer::surface)) {
        for (const auto& f : surfaceMeshes(t)) {
            in.surfaces.push_back(geometry::PlyReader::load(f));
        }
    }
    if (anyDraws(views, Layer::boundary)) {
        in.walls = boundaryMeshes(t);
    }
    if (anyDraws(views, Layer::volume)) {
        in.volume = DensityVolume::read(run_.setPath(t, "surface"), settings_.volume.grid);
    }
    if (anyDraws(views, Layer::levelSet)) {
        in.levelSet = LevelSetSurface::read(run_.setPath(t, "surface"), settings_.levelSet.grid);
    }
    readParticleSets(t, views, in);
    return in;
}

void CaseRenderer::readParticleSets(const Instant& t,
                                    const std::vector<const ViewSettings*>& views,
                                    Inputs& in) const {
    if (anyDraws(views, Layer::particles)) {
        const ParticleLayer& p = settings_.particles;
        in.fluid = readVectorField<float>(run_.setPath(t, p.set) / "positions");
        if (p.field != "none") {
            in.fluidValues = scalarOf(readField(run_.setPath(t, p.set) / p.field));
            if (in.fluidValues.size() != in.fluid.size()) {
                throw Error((run_.setPath(t, p.set) / p.field).string() + ": expected " +
                            std::to_string(in.fluid.size()) + " values (as positions), found " +
                            std::to_string(in.fluidValues.size()));
            }
        }
    }
    if (anyDraws(views, Layer::screenSpace)) {
        in.previewPositions =
            readVectorField<float>(run_.setPath(t, settings_.screenSpace.set) / "positions");
    }
    if (anyDraws(views, Layer::whitewater)) {
        const fs::path dir = run_.setPath(t, settings_.whitewater.set);
        in.foam = readVectorField<float>(dir / "positions");
        in.foamType = readLabelField(dir / "type");
        if (in.foamType.size() != in.foam.size()) {
            throw Error((dir / "type").string() + ": expected " + std::to_string(in.foam.size()) +
                        " values (as positions), found " + std::to_string(in.foamType.size()));
        }
    }
}

CaseRenderer::ParticleLook CaseRenderer::particleLook(const std::vector<const ViewSettings*>& views,
                                                      const Inputs& in) const {
    ParticleLook look(ColorMap::byName(settings_.particles.colourMap));
    if (!in.fluid.empty() || anyDraws(views, Layer::particles)) {
        look.fluidRadius = particleRadius(settings_.particles.radius, "particles/radius");
        if (!in.fluidValues.empty()) {
            if (settings_.particles.range) {
                look.range = *settings_.particles.range;
            } else {
                const auto [lo, hi] =
                    std::minmax_element(in.fluidValues.begin(), in.fluidValues.end());
                look.range = {*lo, *hi > *lo ? *hi : *lo + 1.0f};
            }
            look.fluidColours.resize(in.fluid.size());
            for (std::size_t i = 0; i < in.fluid.size(); ++i) {
                look.fluidColours[i] =
                    look.cmap.map(in.fluidValues[i], look.range.first, look.range.second);
            }
        }
    }
    look.foamColours.resize(in.foam.size());
    if (!in.foam.empty() || anyDraws(views, Layer::whitewater)) {
        const WhitewaterLayer& w = settings_.whitewater;
        look.foamRadius = w.radius > 0.0f ? w.radius
                                          : 0.2f * particleRadius(settings_.particles.radius,
                                                                  "whitewater/radius");
        for (std::size_t i = 0; i < in.foam.size(); ++i) {
            look.foamColours[i] = in.foamType[i] == 0   ? w.spray
                                  : in.foamType[i] == 1 ? w.foam
                                                        : w.bubble;
        }
    }
    return look;
}

std::unique_ptr<Scene> CaseRenderer::buildScene(const ViewSettings& view,
                                                const Inputs& in,
                                                const ParticleLook& look,
                                                StageTimes& times) const {
    auto t0 = Clock::now();
    auto scene = std::make_unique<Scene>(settings_.bvhQuality);
    scene->addMaterial(settings_.levelSet.material);  // the first: levelSetMaterial
    if (view.draws(Layer::geometry)) {
        const int m = scene->addMaterial(settings_.geometry.material);
        for (const auto& g : geometry_) {
            scene->addMesh(g, m, settings_.geometry.culling, settings_.geometry.castShadows);
        }
    }
    if (view.draws(Layer::boundary)) {
        const int shared = scene->addMaterial(settings_.boundary.material);
        for (std::size_t b = 0; b < in.walls.size(); ++b) {
            const auto own = settings_.boundary.materials.find(boundaryFiles_[b].stem().string());
            const int m = own == settings_.boundary.materials.end()
                              ? shared
                              : scene->addMaterial(own->second);
            const bool body = b < boundaryMotion_.size() && boundaryMotion_[b].dynamic();
            scene->addMesh(in.walls[b], m, body ? Scene::Culling::none : settings_.boundary.culling,
                           settings_.boundary.castShadows);
        }
    }
    if (view.draws(Layer::surface)) {
        const int m = scene->addMaterial(settings_.surface.material);
        for (const auto& s : in.surfaces) {
            scene->addMesh(s, m);
        }
    }
    const double meshes = secondsSince(t0);
    t0 = Clock::now();
    if (view.draws(Layer::particles)) {
        scene->addPoints(settings_.particles.shape, in.fluid, look.fluidRadius, {},
                         look.fluidColours, scene->addMaterial(settings_.particles.material));
    }
    if (view.draws(Layer::whitewater)) {
        scene->addPoints(Scene::Kind::spheres, in.foam, look.foamRadius, {}, look.foamColours,
                         scene->addMaterial(Material::diffuse(Vec3f::Ones())));
    }
    times.particles += secondsSince(t0);
    t0 = Clock::now();
    scene->commit();
    times.bvh = meshes + secondsSince(t0);
    return scene;
}

void CaseRenderer::countPrimitives(const ViewSettings& view,
                                   const Inputs& in,
                                   ViewResult& r) const {
    for (const auto& s : in.surfaces) {
        r.triangles += view.draws(Layer::surface) ? s.triangleCount() : 0;
    }
    for (const auto& g : geometry_) {
        r.triangles += view.draws(Layer::geometry) ? g.triangleCount() : 0;
    }
    for (const auto& w : in.walls) {
        r.triangles += view.draws(Layer::boundary) ? w.triangleCount() : 0;
    }
    r.particles = (view.draws(Layer::particles) ? in.fluid.size() : 0) +
                  (view.draws(Layer::whitewater) ? in.foam.size() : 0) +
                  (view.draws(Layer::screenSpace) ? in.previewPositions.size() : 0);
}

RenderOutput CaseRenderer::renderView(const ViewSettings& view,
                                      const Scene& scene,
                                      const Environment& env,
                                      const Inputs& in,
                                      std::uint32_t frame,
                                      ViewResult& r) const {
    RenderOptions options = settings_.options;
    if (view.samples > 0) {
        options.samples = view.samples;
    }
    options.seed = frame * 7919u + 1u;
    Renderer renderer(scene, env, options);
    if (view.draws(Layer::volume)) {
        renderer.setVolume(in.volume.get());
    }
    if (view.draws(Layer::levelSet)) {
        renderer.setLevelSet(in.levelSet.get(), levelSetMaterial);
    }
    const Camera camera = view.camera.camera();
    RenderOutput out = renderer.render(camera);
    r.stats = out.stats;
    r.times.volume += out.stats.volumeSeconds;
    r.times.surface = std::max(0.0, out.stats.seconds - out.stats.volumeSeconds);

    if (view.draws(Layer::screenSpace)) {
        const auto t0 = Clock::now();
        ScreenSpaceSettings ss = settings_.screenSpace.settings;
        ss.radius = particleRadius(ss.radius, "screenSpace/radius");
        ScreenSpaceFluid preview(camera, ss);
        preview.splat(in.previewPositions);
        preview.smooth();
        preview.shade(out.image, out.depth, env);
        r.times.particles += secondsSince(t0);
    }
    return out;
}

void CaseRenderer::writeView(const ViewSettings& view,
                             const Instant& t,
                             const Inputs& in,
                             const ParticleLook& look,
                             Image& image,
                             ViewResult& r) const {
    const auto t0 = Clock::now();
    if (view.draws(Layer::particles) && settings_.particles.legend && !in.fluidValues.empty()) {
        const std::string& field = settings_.particles.field;
        const std::string title = field == "U" ? "|U| (m/s)" : field;
        ColorLegend{title, look.range.first, look.range.second}.draw(image, look.cmap,
                                                                     settings_.toneMap);
    }
    r.file = outputPath(view.name, t.name);
    if (settings_.format == RenderSettings::Format::exr) {
        image.writeExr(r.file, settings_.toneMap.exposure);
    } else {
        image.writePng(r.file, settings_.toneMap, settings_.alpha);
    }
    r.times.write = secondsSince(t0);
}

void CaseRenderer::writeSequence(const std::string& view) const {
    const fs::path dir = run_.path("postProcessing/sphRender") / view;
    if (!fs::is_directory(dir)) {
        return;
    }
    std::vector<std::pair<double, std::string>> frames;
    const std::string prefix = view + "_";
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        const std::string ext =
            settings_.format == RenderSettings::Format::exr ? std::string(".exr") : ".png";
        if (e.path().extension() != ext || name.rfind(prefix, 0) != 0) {
            continue;
        }
        const std::string time = name.substr(prefix.size(), name.size() - prefix.size() - 4);
        char* end = nullptr;
        const double value = std::strtod(time.c_str(), &end);
        if (end && *end == '\0' && !time.empty()) {
            frames.emplace_back(value, name);
        }
    }
    std::sort(frames.begin(), frames.end());
    const fs::path file = dir / (view + ".ffconcat");
    AtomicFile atomic(file);
    {
        std::ofstream out(atomic.path());
        out << "ffconcat version 1.0\n";
        for (std::size_t i = 0; i < frames.size(); ++i) {
            out << "file '" << frames[i].second << "'\n";
            if (i + 1 < frames.size()) {
                out << "duration " << frames[i + 1].first - frames[i].first << "\n";
            }
        }
        if (!out) {
            throw Error(file.string() + ": cannot write the frame list");
        }
    }
    atomic.commit();
}

}  // namespace spindrift::render
