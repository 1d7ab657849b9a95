#include "surface/SurfaceReconstruction.h"

#include "core/Dictionary.h"
#include "core/Error.h"
#include "core/FormatNumber.h"
#include "core/Log.h"
#include "core/MemoryBudget.h"
#include "core/Stopwatch.h"
#include "surface/MarchingCubes.h"

#include <chrono>
#include <cmath>
#include <limits>

namespace spindrift::surface {

namespace {

// The largest block grid we lay out: 2^26 blocks hold about 1 GB of per-block bookkeeping
// (cell starts, coarse values, band indices, the dilation's masks).
constexpr std::int64_t maxBlocks = std::int64_t{1} << 26;
constexpr double bytesPerBlock = 16;

auto positive = [](double v) { return v > 0; };

class Stage {
public:
    Stage(Log* log, const char* name, double& seconds)
        : seconds_(seconds), start_(std::chrono::steady_clock::now()) {
        if (log) {
            timer_.emplace(log->timer(name));
        }
    }
    ~Stage() { seconds_ += secondsSince(start_); }
    Stage(const Stage&) = delete;
    Stage& operator=(const Stage&) = delete;

private:
    double& seconds_;
    std::chrono::steady_clock::time_point start_;
    std::optional<Log::Timer> timer_;
};

}  // namespace

SurfaceSettings SurfaceSettings::read(const Dictionary& d) {
    SurfaceSettings s;
    s.field.particleRadius =
        d.getCheck<double>("particleRadius", positive, "a positive length (m)");
    s.field.smoothingLength = d.getCheckOrDefault<double>("smoothingLength", 2.0, positive,
                                                          "a positive number of particle radii");
    s.field.cubeSize = d.getCheckOrDefault<double>("cubeSize", 0.5, positive,
                                                   "a positive number of particle radii");
    s.cubeSizeWhere = d.found("cubeSize") ? d.location("cubeSize") : d.location();
    s.cubeSizeKey = d.scopedKey("cubeSize");
    s.blockCells = d.getCheckOrDefault<int>(
        "blockCells", 4, [](int v) { return v >= 1 && v <= 16; },
        "a whole number of cells in 1..16");
    if (d.found("bounds")) {
        const auto corners = d.get<std::vector<Vec3d>>("bounds");
        if (corners.size() != 2 || (corners[0].array() >= corners[1].array()).any()) {
            throw Error::at(d.location("bounds"), d.scopedKey("bounds"),
                            "expected ((x0 y0 z0) (x1 y1 z1)) with x0 < x1, y0 < y1, z0 < z1");
        }
        s.bounds = geometry::BoundingBox(corners[0], corners[1]);
    }
    if (const Dictionary* mesh = d.findDict("mesh")) {
        if (const Dictionary* sm = mesh->findDict("smoothing")) {
            s.smoothing = MeshSmoothing::read(*sm);
        }
        if (const Dictionary* dec = mesh->findDict("decimation")) {
            s.decimation = MeshDecimation::read(*dec);
        }
        s.normals = mesh->getOrDefault<bool>("normals", true);
        if (mesh->found("attributes")) {
            s.attributes = mesh->get<std::vector<std::string>>("attributes");
            s.defaultAttributes = false;
        }
    }
    if (const Dictionary* w = d.findDict("write")) {
        s.writePly = w->getOrDefault<bool>("ply", true);
        s.writeObj = w->getOrDefault<bool>("obj", false);
        s.writeVdb = w->getOrDefault<bool>("vdb", true);
    }
    return s;
}

SurfaceReconstruction::SurfaceReconstruction(const Dictionary& d)
    : settings_(SurfaceSettings::read(d)) {
    if (const Dictionary* f = d.findDict("field")) {
        field_ = scalarFields().create(*f, settings_.field);
    } else {
        Dictionary defaults;
        defaults.set("type", std::string("colourField"));
        field_ = scalarFields().create(defaults, settings_.field);
    }
}

SurfaceReconstruction::SurfaceReconstruction(const SurfaceSettings& settings,
                                             std::unique_ptr<ScalarField> field)
    : settings_(settings), field_(std::move(field)) {
    if (!field_) {
        throw Error("SurfaceReconstruction: no scalar field");
    }
}

SurfaceReconstruction::~SurfaceReconstruction() = default;
SurfaceReconstruction::SurfaceReconstruction(SurfaceReconstruction&&) noexcept = default;
SurfaceReconstruction& SurfaceReconstruction::operator=(SurfaceReconstruction&&) noexcept = default;

const NarrowBandGrid& SurfaceReconstruction::band() const {
    if (!band_) {
        throw Error("SurfaceReconstruction: no band (run() not called, or no particles)");
    }
    return *band_;
}

const ParticleGrid& SurfaceReconstruction::grid() const {
    if (!grid_) {
        throw Error("SurfaceReconstruction: no particle grid (run() not called, or no particles)");
    }
    return *grid_;
}

void SurfaceReconstruction::run(const Real* x,
                                const Real* y,
                                const Real* z,
                                std::size_t n,
                                const std::vector<ParticleAttribute>& attributes,
                                Log* log) {
    timings_ = {};
    const auto start = std::chrono::steady_clock::now();
    mesh_ = {};
    band_.reset();
    grid_.reset();

    // Bounds first: the clip box, non-finite positions, and the box of what is left.
    std::vector<Real> cx, cy, cz;
    std::vector<std::size_t> kept;
    const bool clip = settings_.bounds.has_value();
    geometry::BoundingBox box;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3d p(x[i], y[i], z[i]);
        if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
            throw Error("particle " + std::to_string(i) + ": position is not finite");
        }
        if (clip) {
            if (!settings_.bounds->contains(p)) {
                continue;
            }
            kept.push_back(i);
        }
        box.extend(p);
    }
    if (clip) {
        cx.resize(kept.size());
        cy.resize(kept.size());
        cz.resize(kept.size());
        for (std::size_t k = 0; k < kept.size(); ++k) {
            cx[k] = x[kept[k]];
            cy[k] = y[kept[k]];
            cz[k] = z[kept[k]];
        }
        x = cx.data();
        y = cy.data();
        z = cz.data();
        n = kept.size();
    }
    particles_ = n;
    if (n == 0) {
        timings_.total = secondsSince(start);
        return;
    }

    const int K = settings_.blockCells;
    const double blockSize = K * settings_.field.cellSize();
    const double margin = field_->reach() + 2.0 * blockSize;
    Vec3d origin;
    std::array<int, 3> dims{};
    std::int64_t blocks = 1;
    for (int a = 0; a < 3; ++a) {
        origin[a] = std::floor((box.lo[a] - margin) / blockSize) * blockSize;
        const double cells = std::ceil((box.hi[a] + margin - origin[a]) / blockSize);
        if (cells * K > double(std::numeric_limits<int>::max() / 2)) {
            blocks = maxBlocks + 1;
            break;
        }
        dims[a] = static_cast<int>(cells);
        blocks *= dims[a];
    }
    {
        // Every block's bookkeeping, and (K+1)^3 floats in each block the band refines: about
        // two layers of blocks over the faces of the particles' box for a body of fluid (a
        // spray of droplets refines more, a few blocks per droplet).
        const Vec3d e = box.size() + Vec3d::Constant(2 * margin);
        const double faces = 2 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
        const double allBlocks = (e / blockSize).array().ceil().prod();
        const double refined = std::min(allBlocks, 2 * faces / (blockSize * blockSize));
        requireMemory(
            {"grid blocks of " + formatNumber("%g", blockSize) + " m (cubeSize " +
                 formatNumber("%g", settings_.field.cubeSize) + " particle radii)",
             allBlocks, allBlocks * bytesPerBlock + refined * std::pow(K + 1, 3) * sizeof(float)},
            settings_.cubeSizeWhere, settings_.cubeSizeKey,
            "raise cubeSize or blockCells, or clip with `bounds`");
    }
    if (blocks > maxBlocks) {
        throw Error("the particles span " + std::to_string(box.size().x()) + " x " +
                    std::to_string(box.size().y()) + " x " + std::to_string(box.size().z()) +
                    " m, more than 2^26 blocks of " + std::to_string(blockSize) +
                    " m: raise cubeSize or blockCells, or clip with `bounds`");
    }

    std::vector<ParticleAttribute> kept_attributes;
    const std::vector<ParticleAttribute>* attrs = &attributes;
    if (clip && !attributes.empty()) {
        for (const auto& a : attributes) {
            ParticleAttribute k{a.name, a.components, {}};
            k.values.reserve(kept.size() * a.components);
            for (const std::size_t i : kept) {
                for (int c = 0; c < a.components; ++c) {
                    k.values.push_back(a.values[i * a.components + c]);
                }
            }
            kept_attributes.push_back(std::move(k));
        }
        attrs = &kept_attributes;
    }

    {
        Stage s(log, "sort", timings_.sort);
        grid_ = std::make_unique<ParticleGrid>(x, y, z, n, origin, blockSize, dims);
    }
    {
        Stage s(log, "field", timings_.prepare);
        field_->prepare(*grid_);
    }
    {
        Stage s(log, "band", timings_.band);
        band_ = std::make_unique<NarrowBandGrid>(*grid_, *field_, K);
    }
    {
        Stage s(log, "marchingCubes", timings_.mesh);
        mesh_ = MarchingCubes::extract(*band_);
    }
    {
        Stage s(log, "postProcessing", timings_.post);
        MeshDecimation::apply(mesh_, settings_.decimation, settings_.field.cellSize());
        MeshSmoothing::apply(mesh_, settings_.smoothing);
        if (settings_.normals) {
            mesh_.computeVertexNormals();
        }
        AttributeInterpolation::apply(mesh_, *grid_, *attrs, settings_.field.kernelRadius(),
                                      field_->reach() + 2.0 * settings_.field.cellSize());
    }
    timings_.total = secondsSince(start);
}

}  // namespace spindrift::surface
