#pragma once

#include "core/Case.h"
#include "core/Log.h"

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace spindrift::geometry {

/// sphToVTK's work, as OpenFOAM's foamToVTK: every particle set of the given times (each
/// folder `<time>/<set>/` with a positions field) and of constant/boundary/ to `VTK/` as
/// XML .vtp and legacy binary .vtk files (core/VtkWriter), all fields as point arrays, with
/// a `VTK/<set>.pvd` series per set listing every `<set>_<time>.vtp` there (so converting
/// some times later keeps the others). Surface meshes `<time>/surface/<name>.ply` become
/// polygon sets `surface` (surface.ply) or `surface_<name>`, their vertex attributes point
/// arrays (`U.x`, `U.y`, `U.z` joined back into `U`). One log line per data set. A time
/// that vanishes meanwhile (a running sphSolve's purgeWrite) is skipped with a warning.
class VtkExport {
public:
    struct Options {
        bool vtp = true;  ///< XML files and the .pvd series
        bool vtk = true;  ///< legacy binary files
        /// Only these fields (positions always); all when absent.
        std::optional<std::set<std::string>> fields;
        bool boundary = true;  ///< constant/boundary/ too
    };

    VtkExport(const Case& run, Log& log, Options options);

    /// Converts `times` (and constant/boundary unless left out). Warns when nothing was
    /// converted or a field of `fields` was in no set. Throws Error on an unreadable set.
    void run(const std::vector<Instant>& times);

private:
    const Case& case_;
    Log& log_;
    Options options_;
};

/// The names of a `-fields` list, `(U rho)` or `U,rho`.
std::set<std::string> parseFieldList(const std::string& text);

}  // namespace spindrift::geometry
