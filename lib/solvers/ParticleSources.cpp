#include "solvers/ParticleSources.h"

#include "core/Error.h"
#include "core/FormatNumber.h"
#include "solvers/FluidSystem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace spindrift::solvers {

namespace {

// Particles closer than this many spacings to an emitted one hold its place: 3/4 of the
// spacing for fluid (a particle of the jet that has not yet moved a whole spacing on), half
// for walls (the fluid's own distance from a wall surface at rest).
constexpr double kFluidClearance = 0.75;
constexpr double kWallClearance = 0.5;

// The positions near the particles an emitter is about to create, hashed by cells of one
// spacing, so that each new particle looks at the 27 cells around it only.
class Occupancy {
public:
    Occupancy(double spacing, const Vec3d& lo, const Vec3d& hi)
        : cell_(spacing), lo_(lo - Vec3d::Constant(spacing)), hi_(hi + Vec3d::Constant(spacing)) {}

    void addAll(const sph::VectorField& x, double clearance) {
        const Real *X = x.x(), *Y = x.y(), *Z = x.z();
        for (std::size_t i = 0; i < x.size(); ++i) {
            const Vec3d p(X[i], Y[i], Z[i]);
            if ((p.array() >= lo_.array()).all() && (p.array() <= hi_.array()).all()) {
                add(p, clearance);
            }
        }
    }
    void add(const Vec3d& p, double clearance) {
        cells_[key(cellOf(p))].push_back({p, clearance * clearance * cell_ * cell_});
    }
    bool held(const Vec3d& p) const {
        const Eigen::Vector3i c = cellOf(p);
        for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells_.end()) {
                        continue;
                    }
                    for (const Point& q : it->second) {
                        if ((q.x - p).squaredNorm() < q.clearance2) {
                            return true;
                        }
                    }
                }
            }
        }
        return false;
    }

private:
    struct Point {
        Vec3d x;
        double clearance2;
    };
    Eigen::Vector3i cellOf(const Vec3d& p) const {
        return ((p - lo_) / cell_).array().floor().cast<int>();
    }
    static std::uint64_t key(const Eigen::Vector3i& c) {
        return (std::uint64_t(std::uint32_t(c.x()) & 0x1fffff) << 42) |
               (std::uint64_t(std::uint32_t(c.y()) & 0x1fffff) << 21) |
               std::uint64_t(std::uint32_t(c.z()) & 0x1fffff);
    }
    double cell_;
    Vec3d lo_, hi_;
    std::unordered_map<std::uint64_t, std::vector<Point>> cells_;
};

std::int64_t count(const Dictionary& d, const char* key) {
    return d.getCheckOrDefault<std::int64_t>(
        key, 0, [](std::int64_t v) { return v >= 0; }, "a count >= 0");
}

}  // namespace

ParticleSources::ParticleSources(const Dictionary& solution,
                                 double spacing,
                                 const FluidProperties& phases)
    : spacing_(spacing) {
    if (const Dictionary* list = solution.findDict("emitters")) {
        for (const std::string& name : list->keys()) {
            const Dictionary& d = list->subDict(name);
            auto e = std::make_unique<models::ParticleEmitter>(name, d, spacing);
            if (!e->phaseName().empty()) {
                const auto& all = phases.phases();
                const auto it = std::find_if(all.begin(), all.end(), [&](const Phase& p) {
                    return p.name == e->phaseName();
                });
                if (it == all.end()) {
                    std::string known;
                    for (const Phase& p : all) {
                        known += (known.empty() ? "" : " ") + p.name;
                    }
                    throw Error::at(e->phaseAt(), d.scopedKey("phase"),
                                    "expected a phase of constant/fluidProperties (" + known +
                                        "), found '" + e->phaseName() + "'");
                }
                e->setPhase(static_cast<Index>(it - all.begin()));
            }
            emitters_.push_back(std::move(e));
        }
    }
    if (const Dictionary* list = solution.findDict("sinks")) {
        for (const std::string& name : list->keys()) {
            auto s = models::particleSinks().create(list->subDict(name));
            s->setName(name);
            sinks_.push_back(std::move(s));
        }
    }
}

ParticleSources::ParticleSources(ParticleSources&&) noexcept = default;
ParticleSources& ParticleSources::operator=(ParticleSources&&) noexcept = default;
ParticleSources::~ParticleSources() = default;

std::vector<Index> ParticleSources::phases() const {
    std::vector<Index> out;
    for (const auto& e : emitters_) {
        out.push_back(e->phase());
    }
    return out;
}

void ParticleSources::restore(const std::filesystem::path& timeDir,
                              double t,
                              const std::vector<Index>& ids) {
    Index largest = -1;
    for (const Index id : ids) {
        largest = std::max(largest, id);
    }
    nextId_ = largest + 1;
    const auto file = timeDir / "uniform" / "particles";
    Dictionary saved;
    if (std::filesystem::is_regular_file(file)) {
        saved = Dictionary::read(file);
        nextId_ =
            std::max<Index>(nextId_, saved.getCheck<Index>(
                                         "nextId", [](Index v) { return v >= 0; }, "an id >= 0"));
        removedOther_ = count(saved, "removedOtherwise");
    }
    const Dictionary* emitted = saved.findDict("emitters");
    for (const auto& e : emitters_) {
        if (const Dictionary* d = emitted ? emitted->findDict(e->name()) : nullptr) {
            e->restore(count(*d, "taken"), count(*d, "created"), count(*d, "blocked"));
        } else {
            // New to this run: it emits from now on, not all it would have since its start.
            e->skipUntil(t);
        }
    }
    const Dictionary* sunk = saved.findDict("sinks");
    for (const auto& s : sinks_) {
        if (const Dictionary* d = sunk ? sunk->findDict(s->name()) : nullptr) {
            s->restore(count(*d, "removed"));
        }
    }
    saved.markUsed();
}

double ParticleSources::maxSpeed(double t) const {
    double fastest = 0;
    for (const auto& e : emitters_) {
        if (e->activeAfter(t)) {
            fastest = std::max(fastest, e->speed());
        }
    }
    return fastest;
}

ParticleSources::Change ParticleSources::apply(double t, FluidSystem& system) {
    Change change;
    if (!sinks_.empty()) {
        std::vector<unsigned char> remove(system.fluid().size(), 0);
        for (const auto& s : sinks_) {
            s->recordRemoved(
                static_cast<std::int64_t>(s->mark(t, system.fluid().positions(), remove)));
        }
        change.removed = system.removeParticles(remove);
    }
    std::vector<Vec3> x, u;
    std::vector<Index> id, phase;
    std::vector<models::ParticleEmitter::Particle> due;
    for (const auto& e : emitters_) {
        due.clear();
        e->takeDue(t, due);
        if (due.empty()) {
            continue;
        }
        Vec3d lo = due.front().x, hi = due.front().x;
        for (const auto& p : due) {
            lo = lo.cwiseMin(p.x);
            hi = hi.cwiseMax(p.x);
        }
        Occupancy held(spacing_, lo, hi);
        held.addAll(system.fluid().positions(), kFluidClearance);
        held.addAll(system.boundary().positions(), kWallClearance);
        for (const Vec3& p : x) {  // other emitters' particles of this step
            held.add(p.cast<double>(), kFluidClearance);
        }
        std::int64_t created = 0, blocked = 0;
        for (const auto& p : due) {
            if (created >= e->budgetLeft()) {
                break;
            }
            if (held.held(p.x)) {
                ++blocked;
                continue;
            }
            if (nextId_ == std::numeric_limits<Index>::max()) {
                throw Error("sphSolve: emitter " + e->name() + ": the fluid's ids ran out (2^31)");
            }
            held.add(p.x, kFluidClearance);
            x.push_back(p.x.cast<Real>());
            u.push_back(p.u.cast<Real>());
            id.push_back(nextId_++);
            phase.push_back(e->phase());
            ++created;
        }
        e->recordCreated(created);
        e->recordBlocked(blocked);
        change.created += static_cast<std::size_t>(created);
        change.blocked += static_cast<std::size_t>(blocked);
    }
    system.addParticles(x, u, id, phase);
    return change;
}

bool ParticleSources::worthWriting() const {
    return !empty() || removedOther_ > 0;
}

void ParticleSources::write(const std::filesystem::path& file) const {
    Dictionary d;
    d.set("nextId", static_cast<long>(nextId_));
    d.set("created", static_cast<long>(createdTotal()));
    d.set("removed", static_cast<long>(removedTotal()));
    d.set("removedOtherwise", static_cast<long>(removedOther_));
    if (!emitters_.empty()) {
        Dictionary& list = d.subDictOrAdd("emitters");
        for (const auto& e : emitters_) {
            Dictionary& one = list.subDictOrAdd(e->name());
            one.set("taken", static_cast<long>(e->taken()));
            one.set("created", static_cast<long>(e->created()));
            one.set("blocked", static_cast<long>(e->blocked()));
        }
    }
    if (!sinks_.empty()) {
        Dictionary& list = d.subDictOrAdd("sinks");
        for (const auto& s : sinks_) {
            list.subDictOrAdd(s->name()).set("removed", static_cast<long>(s->removed()));
        }
    }
    d.write(file);
}

std::int64_t ParticleSources::createdTotal() const {
    std::int64_t n = 0;
    for (const auto& e : emitters_) {
        n += e->created();
    }
    return n;
}

std::int64_t ParticleSources::removedTotal() const {
    std::int64_t n = removedOther_;
    for (const auto& s : sinks_) {
        n += s->removed();
    }
    return n;
}

std::vector<std::string> ParticleSources::describe() const {
    std::vector<std::string> lines;
    for (const auto& e : emitters_) {
        lines.push_back("emitter " + e->describe());
    }
    for (const auto& s : sinks_) {
        lines.push_back("sink " + s->describe());
    }
    return lines;
}

std::vector<std::string> ParticleSources::summary() const {
    std::vector<std::string> lines;
    for (const auto& e : emitters_) {
        lines.push_back("emitter " + e->name() + ": " + std::to_string(e->created()) +
                        " particles created, " + std::to_string(e->blocked()) +
                        " blocked (their place held)");
    }
    for (const auto& s : sinks_) {
        lines.push_back("sink " + s->name() + ": " + std::to_string(s->removed()) +
                        " particles removed");
    }
    return lines;
}

}  // namespace spindrift::solvers
