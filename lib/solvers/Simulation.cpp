#include "solvers/Simulation.h"

#include "core/AtomicDirectory.h"
#include "core/Error.h"
#include "core/FieldIO.h"
#include "core/FormatNumber.h"
#include "core/MemoryBudget.h"
#include "core/Parallel.h"
#include "core/Progress.h"
#include "core/Stopwatch.h"
#include "core/TimeFolders.h"
#include "core/TimeName.h"
#include "sph/ParticleSetIO.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace spindrift::solvers {

namespace {

volatile std::sig_atomic_t stopFlag = 0;

extern "C" void onStopSignal(int) {
    stopFlag = 1;
}

// The time a start folder stands for, its step index and the step size in use there, from
// `<time>/uniform/time` when this solver wrote it (exact), else from the folder name.
struct StartState {
    double value = 0;
    long index = 0;
    double deltaT = 0;   ///< 0: unknown (a fresh start)
    int iterations = 0;  ///< the pressure solver's iterations of the step before; 0: unknown
};

StartState readStartState(const std::filesystem::path& timeDir, double folderValue) {
    StartState s;
    s.value = folderValue;
    const auto file = timeDir / "uniform" / "time";
    if (!std::filesystem::is_regular_file(file)) {
        return s;
    }
    const Dictionary d = Dictionary::read(file);
    s.value = d.get<double>("value");
    s.index = d.getOrDefault<long>("index", 0L);
    s.deltaT = d.getOrDefault<double>("deltaT", 0.0);
    s.iterations = d.getOrDefault<int>("iterations", 0);
    d.markUsed();
    return s;
}

}  // namespace

void Simulation::installSignalHandlers() {
    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
}

bool Simulation::stopSignalled() {
    return stopFlag != 0;
}

void Simulation::requestStop() {
    stopFlag = 1;
}

Simulation::Simulation(Case run, Log& log, const models::FluidModelRegistry* models)
    : case_(std::move(run)), log_(log), control_(case_) {
    readCase(models);
    logSetup();
}

Simulation::~Simulation() = default;

namespace {

// The walls of the case: every folder of constant/boundary, merged into one set whose label
// `body` numbers them in name order (their names into `names`), each with its motion from
// particleProperties' boundaries/<name>/motion (static when absent).
struct Walls {
    sph::ParticleSet particles{"boundary", sph::ParticleSet::Kind::boundary};
    std::vector<Motion> motions;
};
Walls readWalls(const Case& c,
                const ParticleProperties& particles,
                std::vector<std::string>& names) {
    const auto boundaryDir = c.path("constant/boundary");
    std::vector<std::filesystem::path> dirs;
    if (std::filesystem::is_directory(boundaryDir)) {
        for (const auto& e : std::filesystem::directory_iterator(boundaryDir)) {
            if (e.is_directory() && e.path().filename().string()[0] != '.') {
                dirs.push_back(e.path());
            }
        }
    }
    std::sort(dirs.begin(), dirs.end());
    Walls walls;
    walls.particles.addScalar("volume");
    walls.particles.addVector("normals");
    walls.particles.addLabel("body", 0, false);
    for (const auto& dir : dirs) {
        const std::string name = dir.filename().string();
        sph::ParticleSet w = sph::readParticleSet(dir, name, sph::ParticleSet::Kind::boundary);
        for (const char* required : {"volume", "normals"}) {
            if (!w.has(required)) {
                throw Error((dir / required).string() + ": missing (run sphSample)");
            }
        }
        sph::ParticleSet part("boundary", sph::ParticleSet::Kind::boundary);
        part.addScalar("volume") = w.scalar("volume");
        part.addVector("normals") = w.vector("normals");
        part.positions() = w.positions();
        part.addLabel("body", static_cast<Index>(names.size()), false);
        part.resize(w.size());
        walls.particles.append(part);
        walls.motions.push_back(particles.motion(name));
        names.push_back(name);
    }
    return walls;
}

// The phases the fluid particles carry, sorted (a handful at most: a linear search per
// particle); errors about them then name the later phase's key.
std::vector<Index> phasesUsed(const sph::ParticleSet& fluid) {
    std::vector<Index> used;
    if (fluid.has("phase")) {
        for (const Index p : fluid.label("phase")) {
            if (std::find(used.begin(), used.end(), p) == used.end()) {
                used.push_back(p);
            }
        }
    }
    std::sort(used.begin(), used.end());
    return used;
}

// The blow-up limit: far above any speed the case can reach by falling across itself
// (20 times the free-fall speed over the diagonal of fluid and walls), or `maxSpeed`.
double blowUpSpeed(const FluidSystem& system,
                   const Dictionary& solution,
                   double spacing,
                   const Vec3d& g) {
    Vec3d lo = Vec3d::Constant(1e30), hi = Vec3d::Constant(-1e30);
    for (const sph::ParticleSet* set : {&system.fluid(), &system.boundary()}) {
        const auto& x = set->positions();
        for (std::size_t i = 0; i < set->size(); ++i) {
            lo = lo.cwiseMin(x[i].cast<double>());
            hi = hi.cwiseMax(x[i].cast<double>());
        }
    }
    const double size = std::max((hi - lo).norm(), spacing);
    const double fallSpeed = std::sqrt(2 * std::max(g.norm(), 1.0) * size);
    return solution.getCheckOrDefault<double>(
        "maxSpeed", 20 * fallSpeed, [](double v) { return v > 0; }, "a speed > 0 (m/s)");
}

// The start folder controlDict chooses among the times with fluid particles (its name into
// `name`) and the restart state written there.
/// The neighbour pairs the solvers sum over each step and cache (DFSPH and IISPH keep
/// m grad W_ij, ISPH a matrix entry, per pair): a support far above the spacing makes
/// every particle a neighbour of every other, quadratic in memory and time.
void requireNeighbourMemory(const Dictionary& schemes,
                            double support,
                            double volume,
                            std::size_t fluid,
                            std::size_t boundary) {
    const double ball = 4.0 / 3.0 * std::numbers::pi * support * support * support / volume;
    const double perParticle = std::min(ball, double(fluid + boundary));
    const double pairs = double(fluid) * perParticle;
    const char* key = schemes.found("support") ? "support" : schemes.found("h") ? "h" : "";
    requireMemory({"neighbour pairs (" + formatNumber("%.3g", perParticle) +
                       " per fluid particle at support " + formatNumber("%g", support) + " m)",
                   pairs, pairs * 16.0},
                  *key ? schemes.location(key) : schemes.location(),
                  *key ? schemes.scopedKey(key) : "",
                  "a support of 2 to 3 particle spacings gives the 30 to 100 neighbours SPH "
                  "needs (by default 2 spacings)");
}

StartState selectStart(const Case& c, RunControl& control, std::string& name) {
    std::vector<std::string> names;
    std::vector<double> values;
    for (const Instant& t : c.times()) {
        if (std::filesystem::is_directory(c.setPath(t, "fluid"))) {
            names.push_back(t.name);
            values.push_back(t.value);
        }
    }
    if (names.empty()) {
        throw Error(c.path("0/fluid").string() +
                    ": no time folder with fluid particles (run sphSample first)");
    }
    name = control.selectStartTime(names, values);
    const double folderValue = values[static_cast<std::size_t>(
        std::find(names.begin(), names.end(), name) - names.begin())];
    return readStartState(c.path(name), folderValue);
}

}  // namespace

void Simulation::readCase(const models::FluidModelRegistry* models) {
    const StartState start = selectStart(case_, control_, startName_);

    // Constants of the case.
    const ParticleProperties particles = case_.particleProperties();
    const double spacing = particles.spacing();
    const double volume = particles.volume();
    fluidProperties_ = case_.fluidProperties();
    const Vec3d g = case_.gravity(&log_);
    const Dictionary& schemes = case_.dict("system/sphSchemes");
    const Dictionary& solution = case_.appDict("system/sphSolution");
    sph::NeighbourSearchSettings searchSettings;
    if (const Dictionary* ns = schemes.findDict("neighbourSearch")) {
        searchSettings = sph::NeighbourSearchSettings::read(*ns);
    }
    FluidSettings fs;
    fs.readSchemes(schemes);
    fs.spacing = spacing;
    fs.gravity = g;

    Walls walls = readWalls(case_, particles, bodyNames_);

    sph::ParticleSet fluid = sph::readParticleSet(case_.path(startName_ + "/fluid"), "fluid",
                                                  sph::ParticleSet::Kind::fluid);
    if (!fluid.has("U")) {
        fluid.addVector("U");
    }
    // Models first: one may make a phase dispersed (bubbles), which changes what the
    // phases' densities mean to the system.
    std::vector<std::unique_ptr<models::FluidModel>> fluidModels = createModels(schemes, models);
    std::vector<bool> dispersed(fluidProperties_.phases().size(), false);
    for (const auto& m : fluidModels) {
        const std::string name = m->dispersedPhase();
        for (std::size_t p = 0; p < dispersed.size() && !name.empty(); ++p) {
            dispersed[p] = dispersed[p] || fluidProperties_.phases()[p].name == name;
        }
    }
    // Emitters and sinks, whose phases count as used from the start.
    sources_ = ParticleSources(solution, spacing, fluidProperties_);
    sources_.restore(case_.path(startName_), start.value,
                     fluid.has("id") ? fluid.label("id") : std::vector<Index>());
    // Phases: the first carrier (not dispersed) the particles carry is the reference
    // density and mass; when the phases used differ in rho0 or nu, each particle's phase
    // gives its own (FluidSystem::multiphase).
    std::vector<Index> used = phasesUsed(fluid);
    for (const Index p : sources_.phases()) {
        if (std::find(used.begin(), used.end(), p) == used.end()) {
            used.push_back(p);
        }
    }
    std::sort(used.begin(), used.end());
    Index reference = used.empty() ? 0 : used.front();
    for (const Index p : used) {
        if (!dispersed[static_cast<std::size_t>(p)]) {
            reference = p;
            break;
        }
    }
    const Phase& first = fluidProperties_.phase(reference);
    const Phase* otherDensity = nullptr;
    bool differ = false;
    for (const Index p : used) {
        const Phase& phase = fluidProperties_.phase(p);
        differ = differ || phase.rho0 != first.rho0 || phase.nu != first.nu;
        if (phase.rho0 != first.rho0 && !otherDensity) {
            otherDensity = &phase;
        }
    }
    fs.restDensity = first.rho0;
    fs.mass = first.rho0 * volume;
    fs.nu = first.nu;
    if (differ) {
        for (std::size_t p = 0; p < dispersed.size(); ++p) {
            const Phase& phase = fluidProperties_.phases()[p];
            fs.phases.push_back({phase.rho0, phase.nu, dispersed[p]});
        }
    }
    sph::Kernel kernel = sph::makeKernel(schemes, Real(spacing));
    requireNeighbourMemory(schemes, double(sph::support(kernel)), volume, fluid.size(),
                           walls.particles.size());
    system_ = std::make_unique<FluidSystem>(std::move(fluid), std::move(walls.particles),
                                            std::move(kernel), searchSettings, fs,
                                            std::move(walls.motions));
    for (auto& m : fluidModels) {
        system_->addModel(std::move(m));
    }
    {
        std::vector<std::optional<SolidProperties>> solids;
        for (const std::string& name : bodyNames_) {
            solids.push_back(particles.solid(name));
        }
        rigid_ = std::make_unique<RigidBodies>(case_.path("constant/boundary"), bodyNames_,
                                               system_->bodyMotions(), solids, g, 0.1 * spacing);
        if (!rigid_->empty()) {
            if (!system_->boundaryCoupled()) {
                // The penalty walls' push is not a pressure the body could take back.
                const Dictionary* b = schemes.findDict("boundary");
                throw Error::at(b ? b->location("type") : schemes.location(), "boundary/type",
                                "expected akinci2012 for rigid bodies (the fluid's pressure on "
                                "their particles moves them), found penalty");
            }
            rigid_->restore(case_.path(startName_), control_.value(), *system_);
        }
    }
    if (!sources_.empty()) {
        system_->setParticleChangeHook([this](FluidSystem& s) {
            auto timer = log_.timer("sources");
            stepChange_ = sources_.apply(stepEnd_, s);
        });
    }
    solver_ = pressureSolvers().create(solution.subDict("pressureSolver"), *system_);
    if (otherDensity && !solver_->carriesDensityRatios()) {
        throw Error::at(otherDensity->rho0At, otherDensity->name + "/rho0",
                        "phases '" + first.name + "' and '" + otherDensity->name +
                            "' differ in rho0 (" + formatNumber("%g", first.rho0) + " and " +
                            formatNumber("%g", otherDensity->rho0) + " kg/m^3), which " +
                            solver_->type() +
                            " cannot carry: it solves its pressure for one density; SESPH "
                            "carries density ratios (docs/sphSolve.md, Phases)");
    }
    const Dictionary* ts = solution.findDict("timeStep");
    timeStep_ = ts ? TimeStepControl(*ts, control_.settings().deltaT)
                   : TimeStepControl(Dictionary(), control_.settings().deltaT);
    speedLimit_ = blowUpSpeed(*system_, solution, spacing, g);
    // A start already past the blow-up limit is bad input, not a blow-up of this run.
    if (const BlowUp fast = system_->findBlowUp(static_cast<Real>(speedLimit_)); fast.index >= 0) {
        throw Error(case_.path(startName_ + "/fluid").string() + ": fluid particle " +
                    std::to_string(fast.index) + " (id " + std::to_string(fast.id) +
                    ") at the start: " + fast.what + " (sphSolution maxSpeed " +
                    formatNumber("%.3g", speedLimit_) + " m/s)");
    }
    // A few particles slip through a corner or a thin wall in a violent run and stay there;
    // a twentieth of the fluid behind the walls is no longer fluid in its tank.
    leakLimit_ = solution.getCheckOrDefault<double>(
        "maxLeakedFraction", 0.05, [](double f) { return f >= 0 && f <= 1; },
        "a fraction in [0, 1]");

    schemes.reportUnused();
    solution.reportUnused();

    control_.start(start.value, start.index);
    proposedDeltaT_ = start.deltaT > 0 ? start.deltaT : control_.settings().deltaT;
    timeStep_.recordIterations(start.iterations);  // iterationFeedback continues on a restart
    system_->placeBoundaries(control_.value());
}

std::vector<std::unique_ptr<models::FluidModel>> Simulation::createModels(
    const Dictionary& schemes, const models::FluidModelRegistry* models) const {
    std::vector<std::unique_ptr<models::FluidModel>> created;
    const Dictionary* list = schemes.findDict("models");
    if (!list) {
        return created;
    }
    std::vector<std::string> phaseNames;
    for (const Phase& p : fluidProperties_.phases()) {
        phaseNames.push_back(p.name);
    }
    for (const std::string& name : list->keys()) {
        const Dictionary& md = list->subDict(name);
        if (!models) {
            throw Error::at(md.location(), md.scope(),
                            "this program has no fluid models (lib/models); use sphSolve");
        }
        created.push_back(models->create(md));
        created.back()->setPhases(phaseNames);
    }
    return created;
}

void Simulation::logSetup() {
    const FluidSystem& s = *system_;
    log_.info("Case     : ", case_.root().string());
    log_.info("Start    : time ", startName_, " (", formatNumber("%.17g", control_.value()),
              " s), step ", control_.index());
    log_.info("Fluid    : ", s.size(), " particles, spacing ", s.spacing(), " m, mass ", s.mass(),
              " kg, rho0 ", s.restDensity(), " kg/m^3, nu ", s.settings().nu, " m^2/s");
    if (s.multiphase()) {
        for (std::size_t p = 0; p < s.settings().phases.size(); ++p) {
            const Phase& phase = fluidProperties_.phase(static_cast<Index>(p));
            if (s.settings().phases[p].dispersed) {
                log_.info("Phase    : ", phase.name, " rho0 ", phase.rho0, " kg/m^3, nu ", phase.nu,
                          " m^2/s (dispersed: the carrier's inertia, its own weight)");
                continue;
            }
            log_.info("Phase    : ", phase.name, " rho0 ", phase.rho0, " kg/m^3, nu ", phase.nu,
                      " m^2/s (",
                      s.settings().phaseFormulation == PhaseFormulation::plain ? "plain"
                                                                               : "number-density",
                      " formulation, masses rho0 V)");
        }
    }
    log_.info("Walls    : ", s.boundary().size(), " particles in ", bodyNames_.size(),
              " boundaries (",
              s.settings().boundary == BoundaryHandling::akinci2012 ? "akinci2012" : "penalty",
              s.hasMovingBoundaries() ? ", moving" : "", ")");
    log_.info("Kernel   : ", sph::kernelName(s.kernel()), ", support ", sph::support(s.kernel()),
              " m");
    log_.info("Solver   : ", solver_->describe());
    for (const auto& m : s.fluidModels()) {
        log_.info("Model    : ", m->describe());
    }
    for (const std::string& line : sources_.describe()) {
        log_.info("Source   : ", line);
    }
    for (const std::string& line : rigid_->describe()) {
        log_.info("Body     : ", line);
    }
    log_.info("Gravity  : (", s.gravity().x(), " ", s.gravity().y(), " ", s.gravity().z(),
              ") m/s^2");
    log_.info("End      : ", control_.settings().endTime, " s; blow-up speed limit ", speedLimit_,
              " m/s");
}

double Simulation::chooseDeltaT() {
    const FluidSystem& s = *system_;
    // An emitter's jet limits the step before its first particle exists.
    const Real speed =
        std::max(s.maxSpeed(), static_cast<Real>(sources_.maxSpeed(control_.value())));
    const auto choice =
        timeStep_.next(proposedDeltaT_, speed, s.spacing(), s.settings().nu, solver_->maxDeltaT(s));
    if (choice.deltaT < timeStep_.minDeltaT()) {
        throw Error("step " + std::to_string(control_.index() + 1) +
                    " (t = " + formatNumber("%.6g", control_.value()) + " s): the time step " +
                    formatNumber("%.3g", choice.deltaT) + " s (limited by " + choice.limitedBy +
                    ") fell below minDeltaT " + formatNumber("%.3g", timeStep_.minDeltaT()) +
                    " s; the run is blowing up. The last written time is intact.");
    }
    proposedDeltaT_ = choice.deltaT;
    limitedBy_ = choice.limitedBy;
    return control_.adjustDeltaT(choice.deltaT);
}

void Simulation::writeTime(const std::string& name) {
    FieldWriteOptions options = control_.settings().fieldWriteOptions();
    TimeWriter dir = case_.writeTime(name, TimeWriter::Existing::replaceFolder);
    options.location = name + "/fluid";
    // Multiphase: the solvers' rho is measured in the reference density; each particle's
    // own is written (the next step computes rho afresh).
    system_->scaleByPhaseDensity(system_->fluid().scalar("rho"));
    sph::writeParticleSet(system_->fluid(), dir.setPath("fluid"), options);
    if (system_->hasMovingBoundaries()) {
        const sph::ParticleSet& walls = system_->boundary();
        const auto& body = walls.label("body");
        for (std::size_t k = 0; k < bodyNames_.size(); ++k) {
            if (!system_->bodyMotions()[k].moving()) {
                continue;  // a static wall stays as constant/boundary has it
            }
            sph::ParticleSet one(bodyNames_[k], sph::ParticleSet::Kind::boundary);
            auto& u = one.addVector("U");
            std::vector<Vec3> xs, us;
            for (std::size_t b = 0; b < walls.size(); ++b) {
                if (body[b] == static_cast<Index>(k)) {
                    xs.push_back(walls.positions()[b]);
                    us.push_back(walls.vector("U")[b]);
                }
            }
            one.resize(xs.size());
            for (std::size_t i = 0; i < xs.size(); ++i) {
                one.positions().set(i, xs[i]);
                u.set(i, us[i]);
            }
            options.location = name + "/" + bodyNames_[k];
            sph::writeParticleSet(one, dir.setPath(bodyNames_[k]), options);
        }
    }
    Dictionary time;
    time.set("value", control_.value());
    time.set("name", name);
    time.set("index", control_.index());
    time.set("deltaT", proposedDeltaT_);
    time.set("iterations", timeStep_.lastIterations());
    time.write(dir.setPath("uniform") / "time");
    if (!rigid_->empty()) {
        rigid_->write(dir.setPath("uniform") / "rigidBodies");
    }
    if (sources_.worthWriting()) {
        sources_.write(dir.setPath("uniform") / "particles");
    }
    dir.commit();
    for (const std::string& old : control_.recordWrite(name)) {
        removeDirectoryAtomically(case_.path(old));
    }
}

int Simulation::run() {
    FluidSystem& s = *system_;
    info_ = std::make_unique<SolverInfo>(case_.root(), startName_);
    const double startValue = control_.value();
    const double span = std::max(control_.settings().endTime - startValue, 1e-12);
    // Progress in microseconds of simulated time.
    Progress progress("sphSolve", static_cast<std::int64_t>(std::ceil(span * 1e6)));
    const auto runStart = std::chrono::steady_clock::now();
    std::int64_t reported = 0;
    long writes = 0;
    long leakedBefore = s.leakedEver();
    double searchSeconds = 0, pressureSeconds = 0;
    while (control_.running()) {
        try {
            if (control_.reReadIfModified()) {
                timeStep_ = timeStep_.type() == TimeStepControl::Type::fixed
                                ? [&] {
                                      TimeStepControl t = timeStep_;
                                      t.setFixed(control_.settings().deltaT);
                                      return t;
                                  }()
                                : timeStep_;
                log_.info("controlDict re-read: endTime ", control_.settings().endTime,
                          ", writeInterval ", control_.settings().writeInterval);
            }
        } catch (const Error& e) {
            log_.warning("controlDict not re-read: ", e.what(), "; the run keeps its settings");
        }
        const auto stepStart = std::chrono::steady_clock::now();
        const double dt = chooseDeltaT();
        s.setStep(control_.index());
        stepChange_ = {};
        // The emitters' clock (advance() may snap the time to a write time by a rounding,
        // which their rounding to whole particles absorbs).
        stepEnd_ = control_.value() + dt;
        auto solveTimer = log_.timer("solve");
        const PressureStats ps = solver_->step(s, static_cast<Real>(dt));
        solveTimer.stop();
        timeStep_.recordIterations(ps.iterations);
        searchSeconds += ps.neighbourSearchTime;
        pressureSeconds += ps.pressureTime;
        auto checkTimer = log_.timer("checks");
        if (stopSignalled() && !control_.stopRequested()) {
            stopFlag = 0;  // consumed: this run stops; a later run in the process starts clean
            control_.requestStop(true);
            log_.info("Stop requested by a signal: writing time ",
                      control_.timeName(control_.value() + dt), " and ending");
        }
        control_.advance(dt);
        if (!rigid_->empty()) {
            auto bodiesTimer = log_.timer("rigidBodies");
            rigid_->step(s, control_.value(), dt);
        }
        s.placeBoundaries(control_.value());

        const Real maxSpeed = s.maxSpeed();
        const BlowUp blow = s.findBlowUp(static_cast<Real>(speedLimit_));
        if (blow.index >= 0) {
            throw Error("step " + std::to_string(control_.index()) +
                        " (t = " + formatNumber("%.6g", control_.value()) + " s): fluid particle " +
                        std::to_string(blow.index) + " (id " + std::to_string(blow.id) + "): " +
                        blow.what + " (sphSolution maxSpeed " + formatNumber("%.3g", speedLimit_) +
                        " m/s); the run has blown up. Nothing was written for this step; " +
                        "the last written time is intact.");
        }
        StepStats st;
        st.time = control_.value();
        st.deltaT = dt;
        st.particles = s.size();
        st.avgDensityError = ps.avgDensityError;
        st.maxDensityError = ps.maxDensityError;
        st.iterations = ps.iterations;
        st.neighbourSearchTime = ps.neighbourSearchTime;
        st.pressureTime = ps.pressureTime;
        st.leaked = s.countLeaks();
        if (static_cast<double>(st.leaked) > leakLimit_ * static_cast<double>(s.size())) {
            throw Error("step " + std::to_string(control_.index()) +
                        " (t = " + formatNumber("%.6g", control_.value()) +
                        " s): " + std::to_string(st.leaked) + " of " + std::to_string(s.size()) +
                        " fluid particles are behind a wall, more than sphSolution "
                        "maxLeakedFraction " +
                        formatNumber("%.3g", leakLimit_) +
                        "; the run has blown up (walls too thin for the speeds: more "
                        "boundaryLayers in sampleDict, or a smaller time step). Nothing was "
                        "written for this step; the last written time is intact.");
        }
        // Particles that leave (bubbles bursting at the surface), after the checks that
        // use this step's neighbour lists; the count written is what remains.
        if (const std::size_t left = s.removeLeavingParticles(); left > 0) {
            log_.info(left, " particles left the fluid at t = ", control_.timeName(), " (",
                      s.size(), " remain)");
            sources_.recordRemoved(left);
            st.removed += static_cast<long>(left);
        }
        // Then the sinks and emitters, unless the solver ran them at its step's end: the
        // count written is what the next step starts with.
        s.applyParticleChanges();
        st.created = static_cast<long>(stepChange_.created);
        st.removed += static_cast<long>(stepChange_.removed);
        st.particles = s.size();
        checkTimer.stop();
        st.maxSpeed = maxSpeed;
        st.wallTime = secondsSince(stepStart);
        st.clockTime = secondsSince(runStart);
        if (const std::string why = info_->write(st); !why.empty()) {
            log_.warning(info_->path().string(), ": cannot write (", why, "): its rows from time ",
                         control_.timeName(), " on are missing");
        }
        log_.info("Time = ", control_.timeName(), "  dt = ", formatNumber("%.3e", dt), " (",
                  limitedBy_, ")  particles = ", st.particles, "  iters = ", st.iterations,
                  "  densityErr = ", formatNumber("%.3f", st.avgDensityError), "% (max ",
                  formatNumber("%.3f", st.maxDensityError),
                  "%)  maxU = ", formatNumber("%.3g", maxSpeed), "  leaked = ", st.leaked,
                  sources_.empty() ? std::string()
                                   : "  created = " + std::to_string(st.created) +
                                         "  removed = " + std::to_string(st.removed),
                  "  clock = ", formatNumber("%.2f", st.clockTime), " s");
        if (s.leakedEver() > leakedBefore) {
            log_.warning(s.leakedEver() - leakedBefore,
                         " more fluid particles went behind a wall at t = ", control_.timeName(),
                         " (", s.leakedEver(), " so far)");
            leakedBefore = s.leakedEver();
        }
        if (control_.writeTime()) {
            std::string widened;
            const std::string name = control_.writeName(widened);
            if (!widened.empty()) {
                log_.warning(widened);
            }
            auto writeTimer = log_.timer("write");
            writeTime(name);
            ++writes;
            log_.info("Written time ", name);
        }
        const auto done = static_cast<std::int64_t>((control_.value() - startValue) * 1e6);
        if (done > reported) {
            progress.advance(done - reported);
            reported = done;
        }
    }
    progress.finish();
    for (const std::string& line : sources_.summary()) {
        log_.info("Source   : ", line);
    }
    log_.info("End of run at t = ", control_.timeName(), " after ", control_.index(), " steps; ",
              writes, " times written; ", s.leakedEver(), " particles ever behind a wall");
    return 0;
}

}  // namespace spindrift::solvers
