#pragma once

#include "core/Case.h"
#include "core/Log.h"
#include "sph/SurgeFront.h"

#include <string>
#include <vector>

namespace spindrift::sph {

/// sphFront's work: the surge front of set `set` at each of `times` (each holds
/// `<set>/positions`), one `time front` row per time in `postProcessing/sphFront/front.dat`
/// (written atomically, with a header naming the direction, origin and neighbourhood), and
/// one log line per time. A time where no particle has enough neighbours is a warning and
/// no row. Throws Error when `times` is empty.
void writeFrontHistory(const Case& run,
                       const SurgeFront& front,
                       const std::string& set,
                       const std::vector<Instant>& times,
                       Log& log);

}  // namespace spindrift::sph
