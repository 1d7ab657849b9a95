#include "geometry/SampleScene.h"

#include "core/Error.h"
#include "core/FormatNumber.h"
#include "core/MemoryBudget.h"
#include "geometry/MeshShape.h"
#include "geometry/ShapeFactory.h"
#include "geometry/ShapeSolid.h"
#include "geometry/TransformedShape.h"

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

namespace spindrift::geometry {

namespace {

bool positiveFinite(double v) {
    return v > 0 && std::isfinite(v);
}

std::function<Vec3d(const Vec3d&)> readVelocityField(const Dictionary& d) {
    enum class Type { solidBodyRotation, linear };
    const Type type = d.getChoice<Type>(
        "type", {{"solidBodyRotation", Type::solidBodyRotation}, {"linear", Type::linear}});
    if (type == Type::solidBodyRotation) {
        const Vec3d origin = d.get<Vec3d>("origin");
        const Vec3d axis =
            d.getCheck<Vec3d>(
                 "axis", [](const Vec3d& a) { return a.norm() > 0; }, "a non-zero axis")
                .normalized();
        const double omega = d.get<double>("omega");
        d.reportUnused();
        return [=](const Vec3d& x) { return Vec3d(omega * axis.cross(x - origin)); };
    }
    const Vec3d origin = d.getOrDefault<Vec3d>("origin", Vec3d::Zero());
    const Eigen::Matrix3d gradient = d.get<Eigen::Matrix3d>("gradient");
    d.reportUnused();
    return [=](const Vec3d& x) { return Vec3d(gradient * (x - origin)); };
}

std::shared_ptr<const OceanWaves> readOcean(const Dictionary& d,
                                            const Shape& region,
                                            const Vec3d& gravity,
                                            double spacing) {
    OceanSettings s;
    int up = 0;
    gravity.cwiseAbs().maxCoeff(&up);
    if (!(gravity.norm() > 0) ||
        gravity.cwiseAbs().sum() - std::abs(gravity[up]) > 1e-9 * gravity.norm()) {
        throw Error::at(d.location(), d.scope(),
                        "an ocean needs gravity along a coordinate axis (constant/g), found " +
                            formatVector("%g", gravity));
    }
    s.upAxis = up;
    s.upSign = gravity[up] < 0 ? 1.0 : -1.0;
    s.gravity = gravity.norm();
    using Spectrum = OceanSettings::Spectrum;
    s.spectrum = d.getChoiceOrDefault<Spectrum>("spectrum", Spectrum::jonswap,
                                                {{"jonswap", Spectrum::jonswap},
                                                 {"phillips", Spectrum::phillips},
                                                 {"regular", Spectrum::regular}});
    const BoundingBox b = region.bounds();
    const int h1 = (up + 1) % 3, h2 = (up + 2) % 3;
    if (!std::isfinite(b.lo[h1]) || !std::isfinite(b.hi[h1]) || !std::isfinite(b.lo[h2]) ||
        !std::isfinite(b.hi[h2])) {
        throw Error::at(d.location(), d.scope(),
                        "the region of an ocean must be bounded horizontally");
    }
    s.level = d.get<double>("level");
    const double bottom = s.upSign > 0 ? b.lo[up] : -b.hi[up];
    const double defaultDepth = s.level - bottom;
    s.depth =
        d.getCheckOrDefault<double>("depth", defaultDepth, positiveFinite, "a positive depth (m)");
    if (!(s.depth > 0)) {
        throw Error::at(
            d.location("level"), d.scopedKey("level"),
            "expected a level above the region's bottom, found " + std::to_string(s.level));
    }
    const Vec3d wind = d.getOrDefault<Vec3d>("windDirection", Vec3d::Unit(h1));
    s.windDirection = Eigen::Vector2d(wind[h1], wind[h2]);
    if (!(s.windDirection.norm() > 0)) {
        throw Error::at(
            d.location("windDirection"), d.scopedKey("windDirection"),
            "expected a direction with a horizontal component, found " + formatVector("%g", wind));
    }
    s.seed = static_cast<std::uint64_t>(d.getOrDefault<long>("seed", 1));
    switch (s.spectrum) {
        case OceanSettings::Spectrum::jonswap:
            s.windSpeed = d.getCheck<double>("windSpeed", positiveFinite, "a positive speed (m/s)");
            s.fetch = d.getCheck<double>("fetch", positiveFinite, "a positive length (m)");
            s.gamma = d.getCheckOrDefault<double>(
                "gamma", 3.3, [](double g) { return g >= 1; }, "a factor >= 1");
            s.spreading = d.getCheckOrDefault<double>("spreading", 10.0, positiveFinite,
                                                      "a positive exponent");
            break;
        case OceanSettings::Spectrum::phillips:
            s.windSpeed = d.getCheck<double>("windSpeed", positiveFinite, "a positive speed (m/s)");
            s.amplitude = d.getCheck<double>("amplitude", positiveFinite, "a positive amplitude");
            break;
        case OceanSettings::Spectrum::regular:
            s.waveHeight = d.getCheck<double>(
                "waveHeight", [](double h) { return h >= 0; }, "a height >= 0 (m)");
            s.wavePeriod =
                d.getCheck<double>("wavePeriod", positiveFinite, "a positive period (s)");
            break;
    }
    s.tileOrigin = Eigen::Vector2d(b.lo[h1], b.lo[h2]);
    const std::vector<double> tile =
        d.getOrDefault<std::vector<double>>("tileSize", {b.hi[h1] - b.lo[h1], b.hi[h2] - b.lo[h2]});
    if (tile.size() != 2 || !(tile[0] > 0) || !(tile[1] > 0)) {
        throw Error::at(d.location("tileSize"), d.scopedKey("tileSize"),
                        "expected two positive lengths (m)");
    }
    s.tileSize = Eigen::Vector2d(tile[0], tile[1]);
    // A grid point per particle spacing, as a power of two between 16 and 512.
    int n = 16;
    while (n < 512 && n * spacing < std::max(tile[0], tile[1])) {
        n *= 2;
    }
    s.resolution = d.getCheckOrDefault<int>(
        "resolution", n, [](int r) { return r >= 4 && r % 2 == 0; }, "an even number >= 4");
    // The spectrum, the height and the two displacements and slopes as complex grids.
    const double cells = double(s.resolution) * double(s.resolution);
    requireMemory({"cells in each of the ocean's grids", cells, cells * 8 * 16},
                  d.location("resolution"), d.scopedKey("resolution"), "use a smaller resolution");
    d.reportUnused();
    return std::make_shared<OceanWaves>(s);
}

}  // namespace

SampleScene::SampleScene(const Dictionary& d,
                         const FluidProperties& fluidProperties,
                         const Vec3d& gravity,
                         const std::filesystem::path& caseDir) {
    const double s = d.getCheck<double>("particleSpacing", positiveFinite, "a positive length (m)");
    const Lattice::Type type = d.getChoiceOrDefault<Lattice::Type>(
        "lattice", Lattice::Type::cubic,
        {{"cubic", Lattice::Type::cubic}, {"hcp", Lattice::Type::hcp}});
    const Dictionary& dom = d.subDict("domain");
    domain_ = BoundingBox(dom.get<Vec3d>("min"), dom.get<Vec3d>("max"));
    if (!(domain_.hi.array() > domain_.lo.array()).all()) {
        throw Error::at(dom.location("max"), dom.scopedKey("max"),
                        "expected every component above min's, found " +
                            formatVector("%g", domain_.hi) + " and min " +
                            formatVector("%g", domain_.lo));
    }
    // Without a shared origin each region is anchored at its own box (SampleScene.h).
    sharedLattice_ = d.found("latticeOrigin");
    lattice_ = Lattice(type, s,
                       sharedLattice_ ? d.get<Vec3d>("latticeOrigin")
                                      : Vec3d(domain_.lo + Vec3d::Constant(0.5 * s)));
    jitter_ = d.getCheckOrDefault<double>(
        "jitter", 0.0, [](double j) { return j >= 0 && j < 0.5; },
        "a fraction of the spacing in [0, 0.5)");
    seed_ = static_cast<std::uint64_t>(d.getOrDefault<long>("seed", 1));
    gap_ = d.getCheckOrDefault<double>(
        "gap", wallClearance(s), [](double g) { return g >= 0 && std::isfinite(g); },
        "a length >= 0 (m)");
    support_ = d.getCheckOrDefault<double>("kernelSupport", 2 * s, positiveFinite,
                                           "a positive length (m)");
    const int defaultLayers =
        std::max(1, static_cast<int>(std::ceil((support_ - gap_) / s - 1e-9)));
    const int layers = d.getCheckOrDefault<int>(
        "boundaryLayers", defaultLayers, [](int l) { return l >= 1; }, "at least 1");
    const double meshVoxel = d.getCheckOrDefault<double>("meshVoxelSize", 0.5 * s, positiveFinite,
                                                         "a positive length (m)");
    distanceVoxel_ = d.getCheckOrDefault<double>("distanceVoxelSize", s, positiveFinite,
                                                 "a positive length (m)");
    phases_ = fluidProperties.phases();

    if (const Dictionary* list = d.findDict("boundaries")) {
        int deepest = layers;
        for (const std::string& name : list->keys()) {
            if (list->isDict(name)) {
                deepest =
                    std::max(deepest, list->subDict(name).getOrDefault<int>("layers", layers));
            }
        }
        ShapeContext ctx{caseDir, meshVoxel, (deepest + 2) * s, seed_};
        ctx.wall = true;
        ctx.warnings = &readWarnings_;
        for (const std::string& name : list->keys()) {
            if (!list->isDict(name)) {
                throw Error::at(list->location(name), list->scopedKey(name),
                                "expected a boundary dictionary { type ...; }");
            }
            const Dictionary& b = list->subDict(name);
            Boundary boundary;
            boundary.name = name;
            boundary.layers = b.getCheckOrDefault<int>(
                "layers", layers, [](int l) { return l >= 1; }, "at least 1");
            if (const Dictionary* m = b.findDict("motion")) {
                boundary.motion = Motion::fromDict(*m);
                m->reportUnused();
                boundary.motionDict = *m;
            } else {
                boundary.motionDict.set("type", "none");
            }
            boundary.shape = makeShape(b, ctx);
            boundaries_.push_back(std::move(boundary));
        }
    }

    const ShapeContext fluidCtx{caseDir, meshVoxel, 3 * s, seed_};
    const Dictionary& fluid = d.subDict("fluid");
    if (fluid.keys().empty()) {
        throw Error::at(fluid.location(), fluid.scope(),
                        "expected at least one fluid region, found none");
    }
    const BoundingBox inside = domain_.padded(1e-9 * (1.0 + domain_.size().maxCoeff()));
    for (const std::string& name : fluid.keys()) {
        if (!fluid.isDict(name)) {
            throw Error::at(fluid.location(name), fluid.scopedKey(name),
                            "expected a region dictionary { type ...; }");
        }
        const Dictionary& r = fluid.subDict(name);
        FluidRegion region;
        region.key = r.scope();
        region.where = r.location();
        region.phaseName = r.getOrDefault<std::string>("phase", phases_.front().name);
        region.phase = -1;
        for (std::size_t p = 0; p < phases_.size(); ++p) {
            if (phases_[p].name == region.phaseName) {
                region.phase = static_cast<int>(p);
            }
        }
        if (region.phase < 0) {
            std::string valid;
            for (const auto& p : phases_) {
                valid += (valid.empty() ? "" : ", ") + p.name;
            }
            throw Error::at(r.location("phase"), r.scopedKey("phase"),
                            "unknown phase '" + region.phaseName +
                                "'; valid (constant/fluidProperties): " + valid);
        }
        // Faster than sound in water the fluid is not a liquid, and past the solver's
        // blow-up limit the first step stops the run: a unit or exponent typo.
        region.velocity = r.getCheckOrDefault<Vec3d>(
            "U", Vec3d::Zero(), [](const Vec3d& u) { return u.norm() <= 1500; },
            "a velocity of at most 1500 m/s");
        if (const Dictionary* v = r.findDict("velocityField")) {
            region.velocityField = readVelocityField(*v);
        }
        region.fraction = r.getCheckOrDefault<double>(
            "fraction", 1.0, [](double f) { return f > 0 && f <= 1; }, "a fraction in (0, 1]");
        if (region.fraction < 1 && !sharedLattice_) {
            // Regions that share their space must share their lattice points too.
            throw Error::at(r.location("fraction"), r.scopedKey("fraction"),
                            "a region that takes a fraction of its points shares them with the "
                            "regions after it, which needs one lattice for all regions: give "
                            "latticeOrigin (e.g. the tank's corner)");
        }
        region.pickSeed = seed_ ^ std::hash<std::string>{}(region.key);
        const Dictionary* ocean = r.findDict("ocean");
        region.shape = makeShape(r, fluidCtx, false);
        if (ocean) {
            region.ocean = readOcean(*ocean, *region.shape, gravity, s);
        }
        r.reportUnused();
        const BoundingBox b = region.shape->bounds();
        if (b.empty() || (region.shape->bounded() && !inside.contains(b)) ||
            !b.intersects(domain_)) {
            throw Error::at(r.location(), region.key,
                            "the region " +
                                (b.empty() ? std::string("is empty")
                                           : "spans " + formatVector("%g", b.lo) + " to " +
                                                 formatVector("%g", b.hi)) +
                                ", which is not inside the domain " +
                                formatVector("%g", domain_.lo) + " to " +
                                formatVector("%g", domain_.hi));
        }
        regions_.push_back(std::move(region));
    }
    d.reportUnused();
    checkMemory(d);
}

namespace {

// Peak bytes per particle while sampling: a boundary particle's position, normal, volume and
// layer, its copy in the clearance test's grid and the writer's float copies; a fluid
// particle's lattice point, its per-layer copy, velocity, id, phase and region.
constexpr double bytesPerBoundaryParticle = 160;
constexpr double bytesPerFluidParticle = 128;
// An OpenVDB float voxel with its share of the leaf masks and the level set's build.
constexpr double bytesPerDistanceVoxel = 16;

BoundingBox overlap(const BoundingBox& a, const BoundingBox& b) {
    return BoundingBox(a.lo.cwiseMax(b.lo), a.hi.cwiseMin(b.hi));
}

double boxArea(const BoundingBox& b) {
    const Vec3d e = b.size();
    return 2 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
}

}  // namespace

void SampleScene::checkMemory(const Dictionary& d) const {
    const double s = lattice_.spacing();
    // Each term is checked alone first, the fluid first, so that the message names the key
    // behind it; then their sum, which sample() holds at once.
    MemoryEstimate total{"particles and distance-grid voxels", 0, 0};
    double fluid = 0;
    for (const FluidRegion& r : regions_) {
        const BoundingBox box = overlap(r.shape->bounds(), domain_);
        fluid += box.empty() ? 0.0 : box.volume() / lattice_.particleVolume();
    }
    requireMemory({"fluid particles at spacing " + formatNumber("%g", s) + " m", fluid,
                   fluid * bytesPerFluidParticle},
                  d.location("particleSpacing"), "particleSpacing",
                  "use a larger particleSpacing or smaller regions");
    total.count = fluid;
    total.bytes = fluid * bytesPerFluidParticle;
    for (const Boundary& b : boundaries_) {
        // The walls' layers over the faces of the shape's box within the sampled clip: exact
        // for a box tank, within a factor of two for curved walls.
        const BoundingBox box = overlap(b.shape->bounds(), domain_.padded((b.layers + 1) * s));
        const double area = box.empty() ? 0.0 : boxArea(box);
        const double particles = area * b.layers / (s * s);
        const double voxels = area * 2 * (b.layers + 2) * s / std::pow(distanceVoxel_, 3);
        const std::string key = d.subDict("boundaries").subDict(b.name).scope();
        requireMemory({"boundary particles in " + std::to_string(b.layers) + " layers", particles,
                       particles * bytesPerBoundaryParticle},
                      d.subDict("boundaries").location(b.name), key,
                      "use fewer layers (boundaryLayers) or a larger particleSpacing");
        requireMemory(
            {"voxels in the distance grid of voxel " + formatNumber("%g", distanceVoxel_) + " m",
             voxels, voxels * bytesPerDistanceVoxel},
            d.found("distanceVoxelSize") ? d.location("distanceVoxelSize")
                                         : d.location("particleSpacing"),
            d.found("distanceVoxelSize") ? "distanceVoxelSize" : "particleSpacing",
            "use a larger distanceVoxelSize (by default the particleSpacing)");
        total.count += particles + voxels;
        total.bytes += particles * bytesPerBoundaryParticle + voxels * bytesPerDistanceVoxel;
    }
    requireMemory(total, d.location("particleSpacing"), "particleSpacing",
                  "use a larger particleSpacing, fewer boundary layers or smaller regions");
}

SampleScene::~SampleScene() = default;

SampleResult SampleScene::sample(Log& log) const {
    SampleResult out;
    for (const std::string& w : readWarnings_) {
        log.warning(w);
    }
    const double s = lattice_.spacing();
    std::vector<Vec3d> allBoundary;
    std::vector<const Shape*> solids;
    {
        auto timer = log.timer("boundaries");
        for (const Boundary& b : boundaries_) {
            BoundarySamplingOptions o;
            o.spacing = s;
            o.layers = b.layers;
            o.support = support_;
            o.clip = domain_.padded((b.layers + 1) * s);
            SampledBoundary sb;
            sb.name = b.name;
            sb.layers = b.layers;
            sb.motion = b.motion;
            sb.motionDict = b.motionDict;
            // A rigid body's particles half a spacing inside its surface: on its faces the
            // water, standing off them, left it a layer too many to displace (a box of half
            // the water's density floated with half its draught).
            const std::unique_ptr<Shape> inset =
                b.motion.dynamic() ? b.shape->offset(-0.5 * s) : nullptr;
            sb.particles = sampleBoundary(inset ? *inset : *b.shape, o);
            if (sb.particles.size() == 0) {
                throw Error(
                    "boundaries/" + b.name + ": no boundary particle lies inside the domain " +
                    formatVector("%g", domain_.lo) + " to " + formatVector("%g", domain_.hi));
            }
            allBoundary.insert(allBoundary.end(), sb.particles.positions.begin(),
                               sb.particles.positions.end());
            solids.push_back(b.shape.get());
            double volume = 0;
            for (double v : sb.particles.volumes) {
                volume += v;
            }
            log.info("boundaries/", b.name, " (", b.shape->kind(), "): ", sb.particles.size(),
                     " particles in ", b.layers, b.layers == 1 ? " layer" : " layers",
                     ", volume sum ", volume, " m^3, motion ", b.motion.typeName());

            // Body frame, x_body = pose(0)^-1 x_world, and its distance grid and surface.
            const RigidPose pose = b.motion.pose(0.0);
            const Eigen::Matrix3d toBody = pose.orientation.conjugate().toRotationMatrix();
            for (std::size_t i = 0; i < sb.particles.size(); ++i) {
                sb.particles.positions[i] = pose.toBody(sb.particles.positions[i]);
                sb.particles.normals[i] = toBody * sb.particles.normals[i];
            }
            const TransformedShape bodyShape(b.shape->clone(), toBody, -(toBody * pose.position));
            if (b.motion.dynamic()) {
                // Its mass and inertia for sphSolve, from the shape itself (the meshed
                // surface rounds its edges off), on cells of an eighth of the spacing.
                sb.solid = solidOfShape(bodyShape, s / 8);
                log.info("boundaries/", b.name, ": rigid body of volume ", sb.solid->volume,
                         " m^3, centre of mass ", formatVector("%g", sb.solid->centre));
            }
            BoundingBox region;
            for (int c = 0; c < 8; ++c) {
                const Vec3d corner((c & 1) ? o.clip.hi.x() : o.clip.lo.x(),
                                   (c & 2) ? o.clip.hi.y() : o.clip.lo.y(),
                                   (c & 4) ? o.clip.hi.z() : o.clip.lo.z());
                region.extend(pose.toBody(corner));
            }
            // A body thinner than a voxel can fall between the voxel centres: no voxel inside,
            // so no surface to render and an empty distance grid. Halve the voxel until the
            // body shows (three times at most), and say so.
            double voxel = distanceVoxel_;
            for (int halvings = 0;; ++halvings) {
                sb.distance =
                    SignedDistanceGrid::fromShape(bodyShape, voxel, (b.layers + 2) * s, region);
                sb.surface = sb.distance.isoSurface(0.0);
                if (!sb.surface.triangles.empty()) {
                    break;
                }
                if (halvings == 3) {
                    throw Error("boundaries/" + b.name +
                                ": no surface in its distance grid even at a voxel of " +
                                std::to_string(voxel) +
                                " m: is the body thinner than that? Set distanceVoxelSize "
                                "in system/sampleDict below its thickness");
                }
                voxel /= 2;
            }
            if (voxel != distanceVoxel_) {
                log.warning("boundaries/", b.name, ": thinner than distanceVoxelSize ",
                            distanceVoxel_, " m, so its distance grid and surface mesh use ", voxel,
                            " m voxels (set distanceVoxelSize to choose)");
            }
            out.boundaries.push_back(std::move(sb));
        }
    }
    // Resting: one spacing above a flat wall, offset by up to half a spacing along it.
    const WallClearanceTest walls(allBoundary, solids, gap_, 1.3 * s);
    {
        auto timer = log.timer("fluid");
        FluidSamplingOptions o;
        o.lattice = lattice_;
        o.jitter = jitter_;
        o.seed = seed_;
        o.domain = domain_;
        o.anchorPerRegion = !sharedLattice_;
        o.wallFit = [&walls](const Vec3d& p) { return walls.fit(p); };
        out.fluid = sampleFluid(regions_, o);
    }
    const std::size_t sampled = out.fluid.size();
    out.removedNearBoundaries = removeNearBoundaries(out.fluid, walls);
    log.info("fluid: ", sampled, " lattice points inside the regions, ", out.removedNearBoundaries,
             " removed closer than gap ", gap_, " m to a boundary particle or inside a wall");
    if (gap_ < wallClearance(s)) {
        const std::size_t crowded = countCloserThan(out.fluid, allBoundary, wallClearance(s));
        if (crowded > 0) {
            log.warning("fluid: ", crowded, " particles start closer than ", wallClearance(s),
                        " m (0.9 spacing) to a wall particle, allowed by gap ", gap_,
                        " m: they start over-dense and the pressure solver may blow up on the "
                        "first steps (leave gap out for the default)");
        }
    }

    std::vector<std::size_t> perRegion(regions_.size(), 0);
    std::vector<std::size_t> perPhase(phases_.size(), 0);
    for (std::size_t i = 0; i < out.fluid.size(); ++i) {
        ++perRegion[static_cast<std::size_t>(out.fluid.region[i])];
        ++perPhase[static_cast<std::size_t>(out.fluid.phase[i])];
    }
    const double vp = lattice_.particleVolume();
    for (std::size_t r = 0; r < regions_.size(); ++r) {
        const FluidRegion& region = regions_[r];
        if (perRegion[r] == 0) {
            throw Error::at(region.where, region.key,
                            "every particle of this region lies within gap " +
                                std::to_string(gap_) + " m of a boundary or inside a wall");
        }
        RegionReport rep;
        rep.name = region.key;
        rep.kind = region.ocean ? "ocean" : region.shape->kind();
        rep.count = perRegion[r];
        rep.sampledVolume = static_cast<double>(rep.count) * vp;
        rep.referenceVolume = region.shape->volume();
        if (region.ocean) {
            // Over whole periods the surface averages to the still level: a box holds its
            // horizontal area times the depth.
            const OceanSettings& os = region.ocean->settings();
            const Vec3d size = region.shape->bounds().size();
            rep.referenceVolume =
                region.shape->kind() == "box"
                    ? size[(os.upAxis + 1) % 3] * size[(os.upAxis + 2) % 3] * os.depth
                    : std::numeric_limits<double>::quiet_NaN();
        }
        std::ostringstream line;
        line << region.key << " (" << rep.kind << ", phase " << region.phaseName
             << "): " << rep.count << " particles, sampled volume " << rep.sampledVolume << " m^3";
        if (std::isfinite(rep.referenceVolume)) {
            line << ", "
                 << (rep.kind == "mesh"    ? "mesh"
                     : rep.kind == "ocean" ? "still-water"
                                           : "analytic")
                 << " volume " << rep.referenceVolume << " m^3 ("
                 << 100.0 * (rep.sampledVolume / rep.referenceVolume - 1.0) << "%)";
        } else {
            line << " (no closed-form volume to compare)";
        }
        log.info(line.str());
        out.regions.push_back(rep);
    }

    Dictionary& pp = out.particleProperties;
    pp.set("particleSpacing", s);
    pp.set("particleVolume", vp);
    pp.set("lattice", std::string(Lattice::typeName(lattice_.type())));
    pp.set("kernelSupport", support_);
    pp.set("gap", gap_);
    Dictionary& fluid = pp.subDictOrAdd("fluid");
    fluid.set("count", static_cast<long>(out.fluid.size()));
    fluid.set("removedNearBoundaries", static_cast<long>(out.removedNearBoundaries));
    for (std::size_t p = 0; p < phases_.size(); ++p) {
        Dictionary& ph = fluid.subDictOrAdd("phases/" + phases_[p].name);
        ph.set("index", static_cast<long>(p));
        ph.set("rho0", phases_[p].rho0);
        ph.set("mass", phases_[p].rho0 * vp);
        ph.set("count", static_cast<long>(perPhase[p]));
    }
    for (const RegionReport& rep : out.regions) {
        Dictionary& r = fluid.subDictOrAdd("regions/" + rep.name.substr(rep.name.find('/') + 1));
        r.set("count", static_cast<long>(rep.count));
        r.set("sampledVolume", rep.sampledVolume);
        if (std::isfinite(rep.referenceVolume)) {
            r.set("referenceVolume", rep.referenceVolume);
        }
    }
    Dictionary& bd = pp.subDictOrAdd("boundaries");
    for (const SampledBoundary& b : out.boundaries) {
        Dictionary& e = bd.subDictOrAdd(b.name);
        e.set("count", static_cast<long>(b.particles.size()));
        e.set("layers", static_cast<long>(b.layers));
        e.set("frame", std::string(b.motion.moving() ? "body" : "world"));
        e.set("motion", b.motionDict);
        if (b.solid) {
            b.solid->write(e.subDictOrAdd("solid"));
        }
    }
    return out;
}

}  // namespace spindrift::geometry
