#include "render/RenderSettings.h"

#include "core/Dictionary.h"
#include "core/EditDistance.h"
#include "core/Error.h"
#include "core/MemoryBudget.h"
#include "render/ColorMap.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace spindrift::render {

namespace {

const auto positive = [](auto v) { return v > 0; };
const auto nonNegative = [](auto v) { return v >= 0; };

[[noreturn]] void failKey(const Dictionary& d, std::string_view key, const std::string& message) {
    throw Error::at(d.location(key), d.scopedKey(key), message);
}

/// The word at `key`, one of `names` (the first is the default when the key is absent).
std::string choose(const Dictionary& d,
                   std::string_view key,
                   const std::vector<std::string>& names) {
    const std::string value = d.getOrDefault<std::string>(key, names.front());
    if (std::find(names.begin(), names.end(), value) == names.end()) {
        std::vector<std::string> unique = names;
        std::sort(unique.begin(), unique.end());
        unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
        failKey(d, key, unknownNameMessage(value, unique));
    }
    return value;
}

Vec3f colour(const Dictionary& d, std::string_view key, const Vec3f& fallback) {
    return d.getCheckOrDefault<Vec3f>(
        key, fallback, [](const Vec3f& c) { return (c.array() >= 0.0f).all(); },
        "a colour (r g b) with components >= 0");
}

Vec3f direction(const Dictionary& d, std::string_view key, const Vec3f& fallback) {
    return d.getCheckOrDefault<Vec3f>(
        key, fallback, [](const Vec3f& v) { return v.norm() > 0.0f; }, "a non-zero vector");
}

Material readMaterialEntries(const Dictionary* d, const Material& fallback);

Material readMaterial(const Dictionary* parent, const Material& fallback) {
    const Dictionary* d = parent ? parent->findDict("material") : nullptr;
    return d ? readMaterialEntries(d, fallback) : fallback;
}

/// A material dictionary's own entries (`type`, `colour`, ...) over `fallback`.
Material readMaterialEntries(const Dictionary* d, const Material& fallback) {
    const std::string type =
        choose(*d, "type", {Material::typeName(fallback.type), "diffuse", "glossy", "water"});
    Material m = fallback;
    if (type == "water") {
        if (fallback.type != Material::Type::water) {
            m = Material::water(1.333f, Vec3f(1.2f, 0.35f, 0.25f));
        }
        m.ior = d->getCheckOrDefault<float>(
            "ior", m.ior, [](float v) { return v >= 1.0f; }, "an index of refraction >= 1");
        m.absorption = colour(*d, "absorption", m.absorption);
        m.shininess =
            d->getCheckOrDefault<float>("shininess", m.shininess, positive, "a positive exponent");
        return m;
    }
    m.type = type == "glossy" ? Material::Type::glossy : Material::Type::diffuse;
    m.colour =
        colour(*d, "colour",
               fallback.type == Material::Type::water ? Vec3f(0.8f, 0.8f, 0.8f) : fallback.colour);
    if (m.type == Material::Type::glossy) {
        m.specular = d->getCheckOrDefault<float>(
            "specular", fallback.type == Material::Type::glossy ? fallback.specular : 0.04f,
            [](float v) { return v >= 0.0f && v <= 1.0f; }, "a reflectance in [0, 1]");
        m.shininess = d->getCheckOrDefault<float>(
            "shininess", fallback.type == Material::Type::glossy ? fallback.shininess : 60.0f,
            positive, "a positive exponent");
    }
    return m;
}

std::pair<int, int> resolution(const Dictionary& d,
                               std::string_view key,
                               std::pair<int, int> fallback) {
    if (!d.found(key)) {
        d.getOrDefault<std::vector<int>>(key, std::vector<int>{fallback.first, fallback.second});
        return fallback;
    }
    const auto r = d.get<std::vector<int>>(key);
    if (r.size() != 2 || r[0] < 1 || r[1] < 1 || r[0] > 32768 || r[1] > 32768) {
        failKey(d, key,
                "expected (width height) in pixels, 1 to 32768, found " + std::to_string(r.size()) +
                    " values");
    }
    // The image's colour and alpha, the depth and thickness buffers of the screen-space
    // layer, and the 16-bit PNG or EXR copy written out: about 40 bytes a pixel.
    const double pixels = double(r[0]) * double(r[1]);
    requireMemory({"pixels", pixels, pixels * 40.0}, d.location(key), d.scopedKey(key),
                  "render at a smaller resolution");
    return {r[0], r[1]};
}

float radius(const Dictionary& d, std::string_view key) {
    return d.getCheckOrDefault<float>(key, 0.0f, nonNegative,
                                      "a radius >= 0 (m; 0 takes it from the case)");
}

Layer layerByName(const Dictionary& d, std::string_view key, const std::string& name) {
    for (Layer l : {Layer::surface, Layer::geometry, Layer::boundary, Layer::volume,
                    Layer::levelSet, Layer::particles, Layer::whitewater, Layer::screenSpace}) {
        if (name == layerName(l)) {
            return l;
        }
    }
    std::vector<std::string> names;
    for (Layer l : {Layer::surface, Layer::geometry, Layer::boundary, Layer::volume,
                    Layer::levelSet, Layer::particles, Layer::whitewater, Layer::screenSpace}) {
        names.emplace_back(layerName(l));
    }
    failKey(d, key, unknownNameMessage(name, names));
}

Scene::Culling cullingByName(const std::string& name) {
    return name == "front"  ? Scene::Culling::front
           : name == "back" ? Scene::Culling::back
                            : Scene::Culling::none;
}

/// The top level's sampling, tone-mapping, output and BVH keys.
void readRendering(const Dictionary& dict, RenderSettings& s) {
    s.options.samples = dict.getCheckOrDefault<int>("samples", 4, positive, "a positive integer");
    s.options.maxBounces =
        dict.getCheckOrDefault<int>("maxBounces", 4, nonNegative, "an integer >= 0");
    s.options.minWeight = dict.getCheckOrDefault<float>(
        "minWeight", 0.05f, [](float v) { return v >= 0.0f && v < 1.0f; }, "a number in [0, 1)");
    s.options.packets = dict.getOrDefault<bool>("packets", true);
    s.options.tileSize = dict.getCheckOrDefault<int>(
        "tileSize", 16, [](int v) { return v >= 4 && v <= 256; }, "an integer in [4, 256]");
    // 2^30 either way: past it every pixel is black or white.
    s.toneMap.exposure = dict.getCheckOrDefault<float>(
        "exposure", 0.0f, [](float e) { return std::abs(e) <= 30; }, "stops in [-30, 30]");
    if (dict.found("gamma")) {
        const auto& t = dict.tokens("gamma");
        if (t.size() == 1 && t[0].isWord("srgb")) {
            s.toneMap.gamma = 0.0f;
        } else {
            s.toneMap.gamma = dict.getCheck<float>("gamma", positive, "srgb or a positive gamma");
        }
    } else {
        dict.getOrDefault<std::string>("gamma", "srgb");
    }
    s.alpha = dict.getOrDefault<bool>("alpha", false);
    s.format = choose(dict, "format", {"png", "exr"}) == "exr" ? RenderSettings::Format::exr
                                                               : RenderSettings::Format::png;
    const std::string quality = choose(dict, "bvhQuality", {"low", "medium", "high"});
    s.bvhQuality = quality == "low"      ? Scene::BuildQuality::low
                   : quality == "medium" ? Scene::BuildQuality::medium
                                         : Scene::BuildQuality::high;
}

void readBackground(const Dictionary& d, Environment::Background& b) {
    const std::string type = choose(d, "type", {"gradient", "uniform", "sky"});
    if (type == "sky") {
        b.type = Environment::Background::Type::sky;
    } else if (type == "uniform") {
        b.type = Environment::Background::Type::uniform;
        b.top = colour(d, "colour", b.top);
    } else {
        b.top = colour(d, "top", b.top);
        b.bottom = colour(d, "bottom", b.bottom);
    }
}

void readSky(const Dictionary& d, RenderSettings& s) {
    s.sky.zenith = colour(d, "zenith", s.sky.zenith);
    s.sky.horizon = colour(d, "horizon", s.sky.horizon);
    s.sky.ground = colour(d, "ground", s.sky.ground);
    s.skyUpGiven = d.found("up");
    s.sky.up = direction(d, "up", s.sky.up);
    s.sky.intensity =
        d.getCheckOrDefault<float>("intensity", s.sky.intensity, nonNegative, "an intensity >= 0");
}

void readSun(const Dictionary& d, RenderSettings& s) {
    s.sunDirectionGiven = d.found("direction");
    s.sun.direction = direction(d, "direction", s.sun.direction);
    s.sun.colour = colour(d, "colour", s.sun.colour);
    s.sun.intensity =
        d.getCheckOrDefault<float>("intensity", s.sun.intensity, nonNegative, "an intensity >= 0");
    s.sun.shadows = d.getOrDefault<bool>("shadows", s.sun.shadows);
}

void readVolume(const Dictionary& d, VolumeLayer& layer) {
    VolumeSettings& v = layer.settings;
    layer.grid = d.getOrDefault<std::string>("grid", layer.grid);
    v.absorption = colour(d, "absorption", v.absorption);
    v.scattering = colour(d, "scattering", v.scattering);
    v.emission = colour(d, "emission", v.emission);
    v.stepSize = d.getCheckOrDefault<float>("stepSize", 0.0f, nonNegative,
                                            "a step >= 0 (m; 0 is one voxel)");
    v.cutoff = d.getCheckOrDefault<float>(
        "cutoff", v.cutoff, [](float c) { return c >= 0.0f && c < 1.0f; },
        "a transmittance in [0, 1)");
    v.jitter = d.getOrDefault<bool>("jitter", v.jitter);
    v.shadows = d.getOrDefault<bool>("shadows", v.shadows);
    v.shadowCellVoxels = d.getCheckOrDefault<int>("shadowCellVoxels", 0, nonNegative,
                                                  "an integer >= 0 (0: automatic)");
    v.maxStepFactor = d.getCheckOrDefault<int>(
        "maxStepFactor", v.maxStepFactor, [](int f) { return f >= 1 && f <= 64; },
        "an integer in [1, 64] (1: every step stepSize)");
    v.thinStepDepth = d.getCheckOrDefault<float>(
        "thinStepDepth", v.thinStepDepth, [](float t) { return t > 0.0f; }, "an optical depth > 0");
}

void readParticles(const Dictionary& d, ParticleLayer& p) {
    p.set = d.getOrDefault<std::string>("set", p.set);
    p.field = d.getOrDefault<std::string>("field", p.field);
    p.radius = radius(d, "radius");
    p.shape = choose(d, "shape", {"sphere", "disc"}) == "disc" ? Scene::Kind::discs
                                                               : Scene::Kind::spheres;
    p.colourMap = d.getOrDefault<std::string>("colourMap", p.colourMap);
    try {
        ColorMap::byName(p.colourMap);
    } catch (const Error&) {
        failKey(d, "colourMap", unknownNameMessage(p.colourMap, ColorMap::names()));
    }
    if (d.found("range")) {
        const auto& t = d.tokens("range");
        if (!(t.size() == 1 && t[0].isWord("auto"))) {
            const auto r = d.get<std::vector<float>>("range");
            if (r.size() != 2 || !(r[1] > r[0])) {
                failKey(d, "range", "expected auto or (min max) with max > min");
            }
            p.range = std::make_pair(r[0], r[1]);
        }
    } else {
        d.getOrDefault<std::string>("range", "auto");
    }
    p.legend = d.getOrDefault<bool>("legend", p.legend);
    p.material = readMaterial(&d, p.material);
}

void readWhitewater(const Dictionary& d, WhitewaterLayer& w) {
    w.set = d.getOrDefault<std::string>("set", w.set);
    w.radius = radius(d, "radius");
    w.spray = colour(d, "spray", w.spray);
    w.foam = colour(d, "foam", w.foam);
    w.bubble = colour(d, "bubble", w.bubble);
}

void readScreenSpace(const Dictionary& d, ScreenSpaceLayer& l) {
    l.set = d.getOrDefault<std::string>("set", l.set);
    l.settings.radius = radius(d, "radius");
    const bool flow = choose(d, "smoothing", {"bilateral", "curvatureFlow"}) == "curvatureFlow";
    l.settings.smoothing = flow ? ScreenSpaceSettings::Smoothing::curvatureFlow
                                : ScreenSpaceSettings::Smoothing::bilateral;
    // Curvature flow moves the depth about a pixel per step: it needs tens of steps.
    l.settings.smoothingIterations = d.getCheckOrDefault<int>("smoothingIterations", flow ? 60 : 3,
                                                              nonNegative, "an integer >= 0");
    l.settings.filterRadius = d.getCheckOrDefault<float>("filterRadius", 0.0f, nonNegative,
                                                         "a radius >= 0 (pixels; 0: automatic)");
    Material m = readMaterial(&d, l.settings.water);
    if (m.type != Material::Type::water) {
        failKey(d, "material/type", "expected water (the preview shades water only)");
    }
    l.settings.water = m;
}

/// A view's `camera` dictionary `c`, `resolution` defaulting to the top level's.
CameraSettings readCamera(const Dictionary& c, std::pair<int, int> defaultResolution) {
    CameraSettings cam;
    cam.projection = choose(c, "type", {"perspective", "orthographic"}) == "orthographic"
                         ? Camera::Projection::orthographic
                         : Camera::Projection::perspective;
    cam.position = c.get<Vec3f>("position");
    cam.lookAt = c.get<Vec3f>("lookAt");
    cam.up = direction(c, "up", cam.up);
    if (cam.projection == Camera::Projection::perspective) {
        cam.fov = c.getCheckOrDefault<float>(
            "fov", cam.fov, [](float f) { return f > 0.0f && f < 180.0f; },
            "a vertical field of view in (0, 180) degrees");
    } else {
        cam.viewHeight = c.getCheck<float>("height", positive, "a positive image height (m)");
    }
    const auto res = resolution(c, "resolution", defaultResolution);
    cam.width = res.first;
    cam.height = res.second;
    if ((cam.lookAt - cam.position).norm() <= 0.0f) {
        failKey(c, "lookAt", "expected a point other than the camera position");
    }
    if ((cam.lookAt - cam.position).normalized().cross(cam.up.normalized()).norm() < 1e-4f) {
        failKey(c, "up", "expected a direction not parallel to the view direction");
    }
    return cam;
}

/// View `name` of the `views` dictionary.
ViewSettings readView(const Dictionary& views,
                      const std::string& name,
                      std::pair<int, int> defaultResolution) {
    if (!views.isDict(name)) {
        failKey(views, name, "expected a view dictionary { camera { ... } draw (...); }");
    }
    const Dictionary& v = views.subDict(name);
    ViewSettings view;
    view.name = name;
    view.camera = readCamera(v.subDict("camera"), defaultResolution);
    for (const std::string& l : v.get<std::vector<std::string>>("draw")) {
        const Layer layer = layerByName(v, "draw", l);
        if (!view.draws(layer)) {
            view.draw.push_back(layer);
        }
    }
    if (view.draw.empty()) {
        failKey(v, "draw", "expected at least one layer, e.g. (surface geometry)");
    }
    view.samples = v.getCheckOrDefault<int>("samples", 0, nonNegative,
                                            "an integer >= 0 (0: the global samples)");
    return view;
}

}  // namespace

RenderSettings orientToGravity(RenderSettings s, const Vec3f& gravity) {
    if (gravity.norm() <= 0.0f || s.skyUpGiven) {
        return s;
    }
    const Vec3f up = -gravity.normalized();
    if (!s.sunDirectionGiven) {
        // The rotation taking z to up (about z x up); the defaults are written for z up.
        const Eigen::Quaternionf q = Eigen::Quaternionf::FromTwoVectors(Vec3f::UnitZ(), up);
        s.sun.direction = q * s.sun.direction;
    }
    s.sky.up = up;
    return s;
}

const char* layerName(Layer l) {
    switch (l) {
        case Layer::surface:
            return "surface";
        case Layer::geometry:
            return "geometry";
        case Layer::boundary:
            return "boundary";
        case Layer::volume:
            return "volume";
        case Layer::levelSet:
            return "levelSet";
        case Layer::particles:
            return "particles";
        case Layer::whitewater:
            return "whitewater";
        case Layer::screenSpace:
            return "screenSpace";
    }
    return "?";
}

bool ViewSettings::draws(Layer l) const {
    return std::find(draw.begin(), draw.end(), l) != draw.end();
}

Camera CameraSettings::camera() const {
    if (projection == Camera::Projection::orthographic) {
        return Camera::orthographic({position, lookAt, up}, viewHeight, width, height);
    }
    return Camera::perspective({position, lookAt, up}, fov, width, height);
}

RenderSettings RenderSettings::read(const Dictionary& dict) {
    // The keys are read in this order, so that of several errors the first in it is reported.
    RenderSettings s;
    readRendering(dict, s);
    const auto defaultResolution = resolution(dict, "resolution", {1280, 720});
    if (const Dictionary* d = dict.findDict("background")) {
        readBackground(*d, s.background);
    }
    if (const Dictionary* d = dict.findDict("sky")) {
        readSky(*d, s);
    }
    if (const Dictionary* d = dict.findDict("sun")) {
        readSun(*d, s);
    }
    if (const Dictionary* d = dict.findDict("surface")) {
        s.surface.material = readMaterial(d, s.surface.material);
        s.surface.pattern = d->getOrDefault<std::string>("files", s.surface.pattern);
    }
    if (const Dictionary* d = dict.findDict("geometry")) {
        s.geometry.material = readMaterial(d, s.geometry.material);
        s.geometry.files = d->getOrDefault<std::vector<std::string>>("files", {});
        s.geometry.culling = cullingByName(choose(*d, "culling", {"none", "front", "back"}));
        s.geometry.castShadows = d->getOrDefault<bool>("castShadows", true);
    }
    if (const Dictionary* d = dict.findDict("boundary")) {
        s.boundary.material = readMaterial(d, s.boundary.material);
        s.boundary.names = d->getOrDefault<std::vector<std::string>>("names", {});
        s.boundary.culling = cullingByName(choose(*d, "culling", {"front", "back", "none"}));
        s.boundary.castShadows = d->getOrDefault<bool>("castShadows", true);
        if (const Dictionary* each = d->findDict("materials")) {
            for (const std::string& name : each->keys()) {
                if (!each->isDict(name)) {
                    throw Error::at(each->location(name), each->scopedKey(name),
                                    "expected a material { type ...; } for boundary '" + name +
                                        "', found a plain entry");
                }
                s.boundary.materials[name] =
                    readMaterialEntries(&each->subDict(name), s.boundary.material);
            }
        }
    }
    if (const Dictionary* d = dict.findDict("volume")) {
        readVolume(*d, s.volume);
    }
    if (const Dictionary* d = dict.findDict("levelSet")) {
        s.levelSet.grid = d->getOrDefault<std::string>("grid", s.levelSet.grid);
        s.levelSet.material = readMaterial(d, s.levelSet.material);
    }
    if (const Dictionary* d = dict.findDict("particles")) {
        readParticles(*d, s.particles);
    }
    if (const Dictionary* d = dict.findDict("whitewater")) {
        readWhitewater(*d, s.whitewater);
    }
    if (const Dictionary* d = dict.findDict("screenSpace")) {
        readScreenSpace(*d, s.screenSpace);
    } else {
        s.screenSpace.settings.radius = 0.0f;
    }
    const Dictionary& views = dict.subDict("views");
    for (const std::string& name : views.keys()) {
        s.views.push_back(readView(views, name, defaultResolution));
    }
    if (s.views.empty()) {
        failKey(dict, "views", "expected at least one view");
    }
    dict.reportUnused();
    return s;
}

}  // namespace spindrift::render
