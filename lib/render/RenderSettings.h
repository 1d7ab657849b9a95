#pragma once

#include "render/DensityVolume.h"
#include "render/Environment.h"
#include "render/Image.h"
#include "render/Material.h"
#include "render/Renderer.h"
#include "render/Scene.h"
#include "render/ScreenSpaceFluid.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace spindrift {
class Dictionary;
}

namespace spindrift::render {

/// One camera of renderDict's `views`.
struct CameraSettings {
    Camera::Projection projection = Camera::Projection::perspective;
    Vec3f position = Vec3f(3.0f, -4.0f, 2.5f);
    Vec3f lookAt = Vec3f::Zero();
    Vec3f up = Vec3f::UnitZ();
    float fov = 40.0f;        ///< perspective: vertical field of view, degrees
    float viewHeight = 1.0f;  ///< orthographic: image height, m
    int width = 1280;
    int height = 720;

    Camera camera() const;
};

/// What a view draws, by renderDict's `draw` words.
enum class Layer {
    surface,
    geometry,
    boundary,
    volume,
    levelSet,
    particles,
    whitewater,
    screenSpace
};

/// One view: a camera and the layers it draws; sampling overrides per view.
struct ViewSettings {
    std::string name;
    CameraSettings camera;
    std::vector<Layer> draw;
    int samples = 0;  ///< 0: the global `samples`

    bool draws(Layer l) const;
};

/// The fluid surface meshes `<time>/surface/*.ply`.
struct SurfaceLayer {
    Material material = Material::water(1.333f, Vec3f(1.2f, 0.35f, 0.25f));
    std::string pattern = "*.ply";  ///< file names in <time>/surface to draw
};

/// The scene's own geometry, `constant/geometry/*`.
struct GeometryLayer {
    Material material = Material::glossy(Vec3f(0.72f, 0.72f, 0.74f), 0.04f, 60.0f);
    std::vector<std::string> files;                 ///< empty: every file in constant/geometry
    Scene::Culling culling = Scene::Culling::none;  ///< front: a cutaway of a closed tank
    bool castShadows = true;
};

/// The walls sphSample sampled, `constant/boundary/<name>.ply` (written in the body frame),
/// placed at each frame's time by the body's motion from constant/particleProperties'
/// `boundaries/<name>/motion`. sphSample's tank surface is a closed box whose faces point out
/// of the box (it is the zero level of the wall's distance grid), so culling `front` (faces
/// turned toward the ray) opens its near walls and keeps the floor and the far walls.
///
/// `materials { <name> { type ...; colour ...; } }` gives single boundaries their own (the
/// crates of floatingBox). Dynamic bodies (motion rigidBody) are closed bodies seen from
/// outside: they are never culled.
struct BoundaryLayer {
    Material material = Material::glossy(Vec3f(0.72f, 0.72f, 0.74f), 0.04f, 60.0f);
    std::map<std::string, Material> materials;       ///< by boundary name, over `material`
    std::vector<std::string> names;                  ///< empty: every <name>.ply there
    Scene::Culling culling = Scene::Culling::front;  ///< front: a cutaway of sphSample's tank
    bool castShadows = true;
};

/// The density volume: grid `grid` of the .vdb files in <time>/surface.
struct VolumeLayer {
    std::string grid = "density";
    VolumeSettings settings;
};

/// The level set, sphere traced: grid `grid` of the .vdb files in <time>/surface.
struct LevelSetLayer {
    std::string grid = "surface";
    Material material = Material::water(1.333f, Vec3f(1.2f, 0.35f, 0.25f));
};

/// Particles of set `set` as spheres or discs coloured by `field` through a colour map.
struct ParticleLayer {
    std::string set = "fluid";
    std::string field = "U";  ///< scalar, or the magnitude of a vector field; "none": uniform
    float radius = 0.0f;      ///< m; 0: half of constant/particleProperties' particleSpacing
    Scene::Kind shape = Scene::Kind::spheres;
    std::string colourMap = "viridis";
    std::optional<std::pair<float, float>> range;  ///< none: the field's range in each frame
    bool legend = true;
    Material material = Material::diffuse(Vec3f(0.2f, 0.4f, 0.8f));
};

/// Whitewater particles of set `set` by their `type` field (0 spray, 1 foam, 2 bubble).
struct WhitewaterLayer {
    std::string set = "whitewater";
    float radius = 0.0f;  ///< m; 0: a fifth of the fluid particle radius
    Vec3f spray = Vec3f(0.95f, 0.95f, 0.95f);
    Vec3f foam = Vec3f(0.85f, 0.87f, 0.9f);
    Vec3f bubble = Vec3f(0.55f, 0.7f, 0.8f);
};

/// The screen-space preview of particle set `set`.
struct ScreenSpaceLayer {
    std::string set = "fluid";
    ScreenSpaceSettings settings;  ///< radius 0: as for ParticleLayer
};

/// Everything system/renderDict says. See etc/renderDict for the annotated keys.
struct RenderSettings {
    RenderOptions options;
    ToneMap toneMap;
    bool alpha = false;  ///< RGBA PNGs with coverage
    /// png: 8-bit, tone mapped; exr: half-float linear RGBA (exposure applied, no gamma).
    enum class Format { png, exr } format = Format::png;
    Scene::BuildQuality bvhQuality = Scene::BuildQuality::low;
    Environment::Sky sky;
    Environment::Sun sun;
    Environment::Background background;
    /// Whether renderDict gave sky/up and sun/direction; when not, CaseRenderer takes up
    /// against constant/g's gravity and turns the default sun with it.
    bool skyUpGiven = false;
    bool sunDirectionGiven = false;
    SurfaceLayer surface;
    GeometryLayer geometry;
    BoundaryLayer boundary;
    VolumeLayer volume;
    LevelSetLayer levelSet;
    ParticleLayer particles;
    WhitewaterLayer whitewater;
    ScreenSpaceLayer screenSpace;
    std::vector<ViewSettings> views;

    /// Reads renderDict. Every error names file:line, the key, what was expected and what
    /// was found; unknown keys are errors (with a did-you-mean).
    static RenderSettings read(const Dictionary& dict);
};

/// `settings` with up taken against `gravity` where renderDict gave no sky/up, and the default
/// sun (given for z up) turned by the rotation that takes z to that up where it gave no
/// sun/direction. A zero gravity changes nothing.
RenderSettings orientToGravity(RenderSettings settings, const Vec3f& gravity);

/// The renderDict name of a layer ("surface", "levelSet", ...).
const char* layerName(Layer l);

}  // namespace spindrift::render
