#pragma once

#include "core/Dictionary.h"
#include "core/Types.h"
#include "models/EmitterOpening.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spindrift::models {

/// A source of fluid particles (survey section 4: inflow): an opening across `direction`
/// that feeds a lattice of columns at `speed`, each column a particle a spacing behind the
/// other, so that the jet leaves at the fluid's own spacing and rest density.
///
/// Usage (`system/sphSolution`):
///
/// | key          | meaning                                                      | default |
/// |--------------|--------------------------------------------------------------|---------|
/// | type         | the opening: disc (radius) or box (width, height, up)        |         |
/// | centre       | the opening's centre, m                                      |         |
/// | direction    | the jet's direction (normalised here)                        |         |
/// | speed        | the jet's speed, m/s; or                                     |         |
/// | rate         | the volume it emits, m^3/s (speed = rate / lattice area)     |         |
/// | phase        | the emitted particles' phase (constant/fluidProperties)      | first   |
/// | start, end   | when it emits, s                                             | 0, ever |
/// | maxParticles | at most this many particles, over the whole run              | no cap  |
/// | up           | box: the height's direction                                  | an axis |
///
/// ```
/// emitters
/// {
///     nozzle { type disc; centre (0 0.05 0); direction (0 1 0); radius 0.01; speed 1.5; }
/// }
/// ```
/// The k-th particle (k = 0, 1, ...) leaves at t_k = start + (k + 1/2) / R, where R =
/// columns x speed / spacing particles a second, so the count emitted by time t is
/// R (t - start) rounded: within half a particle of the rate times the time. Its column is
/// a fixed scrambled order of the lattice (so one layer is not a staircase), and at a later
/// time t it stands speed (t - t_k) downstream of the opening. All of it follows from t
/// and k, so a run restarted from a written time (k is saved) emits the same particles.
class ParticleEmitter {
public:
    /// `name`: the emitter's key; `dict`: its dictionary; `spacing`: the particles'
    /// spacing (m).
    ParticleEmitter(std::string name, const Dictionary& dict, double spacing);

    /// A particle due: where it is and how fast it moves at the time asked for.
    struct Particle {
        Vec3d x;
        Vec3d u;
    };

    const std::string& name() const { return name_; }
    /// The phase's name as given ("" when not given: the first phase).
    const std::string& phaseName() const { return phaseName_; }
    const SourceLocation& phaseAt() const { return phaseAt_; }
    void setPhase(Index phase) { phase_ = phase; }
    Index phase() const { return phase_; }

    double speed() const { return speed_; }
    /// Particles a second while it emits.
    double rate() const { return rate_; }
    std::size_t columns() const { return columns_.size(); }
    /// Whether it may still emit at or after time t (before its end and under its budget).
    bool activeAfter(double t) const;

    /// Appends the particles due by time t (s) that were not due before, in the order they
    /// left, and counts them as used: the caller creates them or reports them blocked.
    void takeDue(double t, std::vector<Particle>& out);
    /// How many more particles the budget allows.
    std::int64_t budgetLeft() const { return maxParticles_ - created_; }
    void recordCreated(std::int64_t n) { created_ += n; }
    void recordBlocked(std::int64_t n) { blocked_ += n; }

    /// Particles due so far (created or blocked), created, and blocked (their place
    /// already held by fluid or a wall): the state a restart continues from.
    std::int64_t taken() const { return taken_; }
    std::int64_t created() const { return created_; }
    std::int64_t blocked() const { return blocked_; }
    void restore(std::int64_t taken, std::int64_t created, std::int64_t blocked);
    /// Counts the particles due by time t as taken without emitting them: an emitter new
    /// to a restarted run starts at its restart time.
    void skipUntil(double t);

    /// One line for the log.
    std::string describe() const;

private:
    std::int64_t dueBy(double t) const;

    std::string name_;
    std::unique_ptr<EmitterOpening> opening_;
    Vec3d centre_;
    Vec3d direction_, axisU_, axisV_;
    std::vector<std::pair<double, double>> columns_;
    std::vector<std::size_t> order_;  ///< the column of the k-th particle of a layer
    double spacing_;
    double speed_ = 0;
    double rate_ = 0;
    double start_ = 0;
    double end_ = 0;
    std::int64_t maxParticles_ = 0;
    std::string phaseName_;
    SourceLocation phaseAt_;
    Index phase_ = 0;
    std::int64_t taken_ = 0;
    std::int64_t created_ = 0;
    std::int64_t blocked_ = 0;
};

}  // namespace spindrift::models
