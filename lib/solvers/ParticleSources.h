#pragma once

#include "core/Dictionary.h"
#include "core/FluidProperties.h"
#include "core/Types.h"
#include "models/ParticleEmitter.h"
#include "models/ParticleSink.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace spindrift::solvers {

class FluidSystem;

/// Where fluid particles are born and where they leave besides the models (bubbles):
/// system/sphSolution's `emitters` and `sinks` (models::ParticleEmitter, ParticleSink),
/// applied after each step, sinks first. Keeps the fluid's ids unique and never reused
/// (the next id, and every emitter's and sink's count, are saved in
/// `<time>/uniform/particles`, so a restart continues them).
///
/// An emitted particle whose place is already held (a fluid particle within 3/4 of the
/// spacing, or a wall particle within half of it) is not created but counted as blocked:
/// a jet into a full basin backs up instead of exploding.
class ParticleSources {
public:
    ParticleSources() = default;
    /// Reads `emitters` and `sinks` of `solution` (either may be absent); `spacing`: the
    /// particles' (m); `phases`: constant/fluidProperties, whose names the emitters' phase
    /// keys must be.
    ParticleSources(const Dictionary& solution, double spacing, const FluidProperties& phases);
    ParticleSources(ParticleSources&&) noexcept;
    ParticleSources& operator=(ParticleSources&&) noexcept;
    ~ParticleSources();

    bool empty() const { return emitters_.empty() && sinks_.empty(); }
    /// The phases the emitters make.
    std::vector<Index> phases() const;
    /// Continues from the start folder `timeDir` of time t (s): its `uniform/particles`
    /// when there is one; the next id is at least one past the fluid's largest `ids`; an
    /// emitter the folder does not know emits from t on (not all it would have since its
    /// start).
    void restore(const std::filesystem::path& timeDir, double t, const std::vector<Index>& ids);

    /// The fastest emitter still emitting at time t (m/s; 0 for none): its jet enters the
    /// time step's speed limit before its first particle exists.
    double maxSpeed(double t) const;

    struct Change {
        std::size_t created = 0;
        std::size_t blocked = 0;
        std::size_t removed = 0;
    };
    /// The sinks' removals and the emitters' particles due at time t (s), the end of a step.
    Change apply(double t, FluidSystem& system);
    /// Counts particles that left otherwise (bubbles bursting), for the totals.
    void recordRemoved(std::size_t n) { removedOther_ += static_cast<std::int64_t>(n); }

    /// Whether a time folder needs `uniform/particles`: there are emitters or sinks, or
    /// particles were ever created or removed.
    bool worthWriting() const;
    void write(const std::filesystem::path& file) const;

    std::int64_t createdTotal() const;
    std::int64_t removedTotal() const;
    /// Log lines: one per emitter and sink.
    std::vector<std::string> describe() const;
    /// Log lines of what each did so far.
    std::vector<std::string> summary() const;

private:
    double spacing_ = 0;
    std::vector<std::unique_ptr<models::ParticleEmitter>> emitters_;
    std::vector<std::unique_ptr<models::ParticleSink>> sinks_;
    Index nextId_ = 0;
    std::int64_t removedOther_ = 0;
};

}  // namespace spindrift::solvers
