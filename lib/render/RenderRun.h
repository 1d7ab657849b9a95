#pragma once

#include "core/Case.h"
#include "core/Log.h"
#include "render/RenderSettings.h"

#include <string>
#include <vector>

namespace spindrift::render {

/// The views of `settings` named in `names` (all, in renderDict's order, when empty). An
/// unknown name is an Error with the registry's message (the valid names, did you mean).
std::vector<const ViewSettings*> selectViews(const RenderSettings& settings,
                                             const std::vector<std::string>& names);

/// sphRender's work on a case: every input of every frame checked before the first image
/// is written, then each time x view rendered (CaseRenderer) with one log line of stage
/// times and ray rate, each view's ffconcat sequence written, and the stage totals logged.
/// Throws Error when `times` is empty or an input is missing. A time folder that vanishes
/// meanwhile (a running sphSolve's purgeWrite) is skipped with a warning.
void renderCase(const Case& run,
                const RenderSettings& settings,
                const std::vector<const ViewSettings*>& views,
                const std::vector<Instant>& times,
                Log& log);

}  // namespace spindrift::render
