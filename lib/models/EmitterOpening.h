#pragma once

#include "core/Dictionary.h"
#include "core/Registry.h"
#include "core/Types.h"

#include <memory>
#include <string>
#include <vector>

namespace spindrift::models {

/// The opening an emitter's particles come out of (`type` of an emitter in
/// system/sphSolution): a flat shape across the emitter's direction, filled with a square
/// lattice of the particle spacing. Each lattice point is a column the emitter feeds one
/// particle a spacing behind the other, so the jet leaves at the fluid's own spacing.
///
/// | type | keys                                                        |
/// |------|-------------------------------------------------------------|
/// | disc | radius (m)                                                  |
/// | box  | width, height (m): width along `up` x direction, height along `up` |
class EmitterOpening {
public:
    virtual ~EmitterOpening() = default;
    virtual std::string type() const = 0;
    /// The lattice points (u, v) of the opening at `spacing` (m), in the plane's two axes,
    /// centred on the emitter; at least one.
    virtual std::vector<std::pair<double, double>> lattice(double spacing) const = 0;
    /// The size for the log ("radius 0.02 m").
    virtual std::string describe() const = 0;
};

/// The openings by keyword; creators receive the emitter's dictionary.
using EmitterOpeningRegistry = Registry<EmitterOpening>;
EmitterOpeningRegistry& emitterOpenings();

}  // namespace spindrift::models
