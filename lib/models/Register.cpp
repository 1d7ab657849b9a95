#include "models/AkinciSurfaceTension.h"
#include "models/DispersedBubbles.h"
#include "models/FluidModel.h"
#include "models/PairwiseSurfaceTension.h"
#include "models/XsphFilter.h"

#include <memory>

namespace spindrift::models {

FluidModelRegistry& fluidModels() {
    static FluidModelRegistry registry = [] {
        FluidModelRegistry r;
        registerFluidModels(r);
        return r;
    }();
    return registry;
}

void registerFluidModels(FluidModelRegistry& r) {
    r.add("xsph", [](const Dictionary& d) { return std::make_unique<XsphFilter>(d); });
    r.add("akinci2013",
          [](const Dictionary& d) { return std::make_unique<AkinciSurfaceTension>(d); });
    r.add("bubbles", [](const Dictionary& d) { return std::make_unique<DispersedBubbles>(d); });
    r.add("pairwise",
          [](const Dictionary& d) { return std::make_unique<PairwiseSurfaceTension>(d); });
}

}  // namespace spindrift::models
