#pragma once

#include "core/Case.h"
#include "core/Log.h"
#include "surface/SurfaceReconstruction.h"

#include <string>
#include <vector>

namespace spindrift::surface {

/// sphSurface's work on a case: the surface of a particle set at each of the given times,
/// written to `<time>/surface/` as the case's system/surfaceDict (or `-dict`) asks:
/// surface.ply (binary, normals and attributes), surface.obj, and surface.vdb with the
/// level set `surface` and the fog volume `density`. Each time's `surface/` appears whole
/// or not at all; one log line per time gives the counts and each stage's seconds. A time
/// that a running sphSolve's purgeWrite removes meanwhile is skipped with a warning, and
/// never comes back as a folder holding `surface/` alone (TimeWriter::Existing::addSets).
///
/// ```cpp
/// CaseReconstruction rec(run, log, "fluid");        // reads and checks surfaceDict
/// rec.run(run.selectedTimes(args, log, "fluid"));
/// ```
class CaseReconstruction {
public:
    /// Reads and checks every setting before any time is read. Throws Error on bad input.
    CaseReconstruction(const Case& run, Log& log, std::string set);

    /// Reconstructs and writes each time (each holds `<set>/positions`). Throws Error when
    /// there is none, or when a folder's name is not what controlDict's timeFormat and
    /// timePrecision spell for its time (the surface would land in another folder).
    void run(const std::vector<Instant>& times);

private:
    void runTime(const Instant& t);

    const Case& case_;
    Log& log_;
    std::string set_;
    SurfaceReconstruction rec_;
};

}  // namespace spindrift::surface
