#include "whitewater/WhitewaterSimulation.h"

#include "core/Args.h"
#include "core/Error.h"
#include "core/FieldIO.h"
#include "core/Log.h"
#include "core/Parallel.h"
#include "core/Stopwatch.h"
#include "whitewater/DiffuseAdvection.h"
#include "whitewater/DiffuseGenerator.h"
#include "whitewater/DiffuseRemoval.h"
#include "whitewater/FluidFrame.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace spindrift::whitewater {

namespace fs = std::filesystem;

namespace {

std::vector<Real> interleaved(const sph::VectorField& v) {
    std::vector<Real> xyz(3 * v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        xyz[3 * i] = v.x()[i];
        xyz[3 * i + 1] = v.y()[i];
        xyz[3 * i + 2] = v.z()[i];
    }
    return xyz;
}

sph::VectorField toField(const std::vector<Vec3>& v) {
    sph::VectorField f(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        f.set(i, v[i]);
    }
    return f;
}

/// Reads `<t>/fluid/{positions,U,id}` into `frame`.
void loadFrame(const Case& run, const Instant& t, FluidFrame& frame) {
    const fs::path dir = run.setPath(t, "fluid");
    std::vector<Vec3> x = readVectorField<Real>(dir / "positions");
    if (!fs::exists(dir / "U")) {
        throw Error((dir / "U").string() +
                    ": cannot open: the whitewater needs the fluid's "
                    "velocities (U), found positions only");
    }
    std::vector<Vec3> u = readVectorField<Real>(dir / "U");
    if (u.size() != x.size()) {
        throw Error((dir / "U").string() + ": expected " + std::to_string(x.size()) +
                    " values (as positions), found " + std::to_string(u.size()));
    }
    std::vector<Index> ids;
    if (fs::exists(dir / "id")) {
        ids = readLabelField(dir / "id");
        if (ids.size() != x.size()) {
            throw Error((dir / "id").string() + ": expected " + std::to_string(x.size()) +
                        " values (as positions), found " + std::to_string(ids.size()));
        }
    }
    frame.assign(t.value, toField(x), toField(u), std::move(ids));
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
}

}  // namespace

WhitewaterSimulation::WhitewaterSimulation(const Case& run, Log& log, std::vector<Instant> times)
    : case_(run), log_(log) {
    for (const Instant& t : times) {
        if (fs::exists(run.setPath(t, "fluid") / "positions")) {
            times_.push_back(t);
        } else if (fs::is_directory(run.setPath(t, "fluid")) || !fs::exists(run.timePath(t))) {
            ++vanished_;  // listed, then removed (a running sphSolve's purgeWrite)
        }
    }
    readInputs();
}

WhitewaterSimulation::WhitewaterSimulation(const Case& run, Log& log, const Args& args)
    : WhitewaterSimulation(run, log, run.selectedTimes(args)) {}

const char* WhitewaterSimulation::infoHeader() {
    return "# Time spray foam bubbles total generated removed expired outside budget clockTime\n"
           "# [s]  []    []   []      []    []        []      []      []      []     [s]\n";
}

void WhitewaterSimulation::readInputs() {
    const Dictionary& foamDict = case_.appDict("system/foamDict");
    settings_ = FoamSettings::read(foamDict);
    foamDict.reportUnused();

    gravity_ = case_.gravity(&log_).cast<Real>();

    // foamDict's particleSpacing (the volume its cube), else sphSample's record.
    double volume = 0;
    if (settings_.particleSpacing > 0) {
        spacing_ = settings_.particleSpacing;
        volume = double(spacing_) * spacing_ * spacing_;
    } else if (const auto particles = case_.findParticleProperties()) {
        spacing_ = static_cast<Real>(particles->spacing());
        volume = particles->volume();
    } else {
        throw Error(case_.path("system/foamDict").string() +
                    ": particleSpacing: expected it in foamDict or in "
                    "constant/particleProperties, found neither");
    }

    // foamDict's restDensity, else the one fluid of constant/fluidProperties.
    const double rho0 =
        settings_.restDensity > 0 ? settings_.restDensity : case_.fluidProperties().restDensity();
    mass_ = static_cast<Real>(rho0 * volume);

    // The solver's kernel and search (sphSchemes), else the cubic spline on two spacings;
    // foamDict's support, when given, resizes that kernel.
    sph::Kernel kernel = sph::CubicSplineKernel(2 * spacing_);
    if (const Dictionary* schemes = case_.findDict("system/sphSchemes")) {
        kernel = sph::makeKernel(*schemes, spacing_);
        if (const Dictionary* ns = schemes->findDict("neighbourSearch")) {
            searchSettings_ = sph::NeighbourSearchSettings::read(*ns);
        }
    }
    if (settings_.support > 0) {
        Dictionary kd;
        kd.set("type", sph::kernelName(kernel));
        kernel = *sph::kernels().create(kd, settings_.support);
    }
    kernel_ = kernel;

    if (times_.size() < 2 && times_.size() + vanished_ >= 2) {
        // There were two: the times vanished under us, as they may while a solver runs.
        log_.warning("only ", times_.size(), " of the ", times_.size() + vanished_,
                     " fluid times listed are still there (removed since): nothing to do");
    } else if (times_.size() < 2) {
        throw Error(case_.root().string() +
                    ": expected at least two fluid time folders "
                    "(<t>/fluid/positions) among the selected times, found " +
                    std::to_string(times_.size()));
    }
}

WhitewaterStats WhitewaterSimulation::run() {
    using Clock = std::chrono::steady_clock;
    const FoamSettings& s = settings_;
    WhitewaterStats stats;
    stats.threads = threadCount();
    if (times_.size() < 2) {
        return stats;  // the times vanished (see readInputs)
    }

    log_.info("Gravity  : (", gravity_.x(), " ", gravity_.y(), " ", gravity_.z(), ") m/s^2");
    log_.info("Particle : spacing ", spacing_, " m, mass ", mass_, " kg, support ",
              sph::support(*kernel_), " m (", sph::kernelName(*kernel_), ")");
    log_.info("Times    : ", times_.size(), " fluid times from ", times_.front().name, " to ",
              times_.back().name, ", ", s.subSteps, " sub-step(s) each");

    const fs::path infoDir = case_.path("postProcessing/sphFoam");
    fs::create_directories(infoDir);
    std::ofstream info(infoDir / "foamInfo.dat");
    if (!info) {
        throw Error((infoDir / "foamInfo.dat").string() + ": cannot open for writing");
    }
    info << infoHeader();

    DiffuseGenerator generator(s, Real(0.5) * spacing_, mass_);
    DiffuseAdvection advection(s, gravity_);
    DiffuseRemoval removal(s);
    DiffuseParticles diffuse;

    FluidFrame frameA(*kernel_, searchSettings_), frameB(*kernel_, searchSettings_);
    FluidFrame* a = &frameA;  // the fluid at times_[last]
    FluidFrame* b = &frameB;  // the fluid at times_[next]
    FluidFrame start(*kernel_, searchSettings_), end(*kernel_, searchSettings_);
    // A running sphSolve's purgeWrite may remove fluid times under this run: a time that
    // vanishes is skipped with a warning (Case::unlessVanished), the interval then spanning
    // from the last time read to the next, and no whitewater is written into it.
    const auto load = [&](std::size_t n, FluidFrame& frame) {
        auto t = log_.timer("read");
        return case_.unlessVanished(times_[n], log_, [&] { loadFrame(case_, times_[n], frame); });
    };
    std::size_t last = 0;  // the time of *a
    while (!load(last, *a)) {
        if (++last == times_.size()) {
            throw Error(case_.root().string() +
                        ": every selected fluid time was removed meanwhile");
        }
    }

    const auto write = [&](std::size_t n, std::int64_t made, const RemovalCounts& removed) {
        auto timer = log_.timer("write");
        const Instant& t = times_[n];
        case_.unlessVanished(t, log_, [&] {
            TimeWriter w = case_.writeTime(t.value, TimeWriter::Existing::addSets);
            std::vector<Real> life(diffuse.lifetime);
            w.writeFields(
                "whitewater",
                {Field::vectors("positions", interleaved(diffuse.positions)),
                 Field::vectors("U", interleaved(diffuse.U)), Field::labels("type", diffuse.type),
                 Field::scalars("lifetime", std::move(life)), Field::labels("id", diffuse.id)});
            w.commit();
            const auto c = diffuse.countByType();
            stats.last = c;
            log_.info("Time = ", t.name, "  spray = ", c[0], "  foam = ", c[1],
                      "  bubbles = ", c[2], "  total = ", diffuse.size(), "  new = ", made,
                      "  removed = ", removed.total(), "  clock = ", fixed(log_.elapsed(), 3),
                      " s");
            info << t.name << ' ' << c[0] << ' ' << c[1] << ' ' << c[2] << ' ' << diffuse.size()
                 << ' ' << made << ' ' << removed.total() << ' ' << removed.expired << ' '
                 << removed.outside << ' ' << removed.budget << ' ' << fixed(log_.elapsed(), 6)
                 << '\n'
                 << std::flush;
        });
    };
    write(last, 0, {});

    std::uint64_t step = 0;
    for (std::size_t next = last + 1; next < times_.size(); ++next) {
        if (!load(next, *b)) {
            continue;
        }
        const double t0 = times_[last].value;
        const double interval = times_[next].value - t0;
        const Real dt = static_cast<Real>(interval / s.subSteps);
        std::int64_t made = 0;
        RemovalCounts removed;
        for (int k = 0; k < s.subSteps; ++k) {
            const FluidFrame* from = a;
            const FluidFrame* to = b;
            {
                auto t = log_.timer("interpolate");
                if (k > 0) {
                    FluidFrame::interpolate(*a, *b, t0 + interval * k / s.subSteps, start);
                    from = &start;
                }
                if (k + 1 < s.subSteps) {
                    FluidFrame::interpolate(*a, *b, t0 + interval * (k + 1) / s.subSteps, end);
                    to = &end;
                }
            }
            {
                auto t = log_.timer("generate");
                made += generator.generate(*from, dt, step, diffuse);
            }
            {
                auto t = log_.timer("advect");
                const auto c0 = Clock::now();
                const std::clock_t cpu0 = std::clock();
                advection.advance(*to, dt, diffuse);
                stats.advectCpuSeconds += double(std::clock() - cpu0) / CLOCKS_PER_SEC;
                stats.advectSeconds += secondsSince(c0);
                stats.advected += static_cast<std::int64_t>(diffuse.size());
            }
            {
                auto t = log_.timer("remove");
                const RemovalCounts r = removal.apply(diffuse);
                removed.expired += r.expired;
                removed.outside += r.outside;
                removed.budget += r.budget;
            }
            ++step;
        }
        stats.generated += made;
        stats.removed += removed.total();
        write(next, made, removed);
        std::swap(a, b);  // the pointers
        last = next;
    }
    return stats;
}

}  // namespace spindrift::whitewater
