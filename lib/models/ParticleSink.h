#pragma once

#include "core/Dictionary.h"
#include "core/Registry.h"
#include "core/Types.h"
#include "sph/VectorField.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spindrift::models {

/// A region that deletes the fluid particles entering it (survey section 4: outflow), or,
/// with `side outside`, those leaving it: a domain box past which the fluid is gone.
///
/// Usage (`system/sphSolution`):
///
/// | key    | meaning                                                  | default |
/// |--------|----------------------------------------------------------|---------|
/// | type   | box (min, max: corners, m) or sphere (centre, radius, m) |         |
/// | side   | inside (delete what enters) or outside (what leaves)     | inside  |
/// | start, end | when it deletes, s                                   | 0, ever |
///
/// ```
/// sinks
/// {
///     overflow { type box; min (0.25 0.08 -1); max (1 1 1); }
///     domain   { type box; min (-1 -1 -1); max (1 2 1); side outside; }
/// }
/// ```
class ParticleSink {
public:
    virtual ~ParticleSink() = default;
    virtual std::string type() const = 0;

    const std::string& name() const { return name_; }
    void setName(std::string name) { name_ = std::move(name); }
    /// Marks (remove[i] = 1) the particles at `x` the sink takes at time t and returns
    /// how many it marked that were not marked before. One call per step, a loop inside.
    std::size_t mark(double t, const sph::VectorField& x, std::vector<unsigned char>& remove) const;
    std::int64_t removed() const { return removed_; }
    void recordRemoved(std::int64_t n) { removed_ += n; }
    void restore(std::int64_t removed) { removed_ = removed; }
    std::string describe() const;

protected:
    explicit ParticleSink(const Dictionary& dict);
    /// Writes inside[i] = 1 for the positions inside the region, 0 elsewhere.
    virtual void inside(const sph::VectorField& x, std::vector<unsigned char>& in) const = 0;
    virtual std::string describeRegion() const = 0;

private:
    std::string name_;
    bool outside_ = false;
    double start_ = 0;
    double end_ = 0;
    std::int64_t removed_ = 0;
    mutable std::vector<unsigned char> inside_;
};

/// The sinks by region keyword; creators receive the sink's dictionary.
using ParticleSinkRegistry = Registry<ParticleSink>;
ParticleSinkRegistry& particleSinks();

}  // namespace spindrift::models
