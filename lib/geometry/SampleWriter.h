#pragma once

#include "core/Case.h"
#include "core/Log.h"
#include "geometry/SampleScene.h"

namespace spindrift::geometry {

/// Writes what sphSample sampled into the case: `<startTime>/fluid/{positions,U,id,phase}`
/// (startTime from controlDict, 0 without it), `constant/boundary/<name>/{positions,volume,
/// normals}` with `<name>.vdb` and `<name>.ply` (its distance grid and surface), and
/// `constant/particleProperties`, in the case's writeFormat. The time folder and
/// constant/boundary each appear whole or not at all. Logs one line of counts.
void writeSample(const Case& run, const SampleResult& result, Log& log);

}  // namespace spindrift::geometry
