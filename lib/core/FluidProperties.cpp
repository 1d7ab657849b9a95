#include "solvers/FluidProperties.h"

#include <cmath>

namespace spindrift::solvers {

namespace {

Phase readPhase(const Dictionary& d, const std::string& name) {
    Phase p;
    p.name = name;
    p.rho0 = d.getCheck<double>(
        "rho0", [](double v) { return v > 0 && std::isfinite(v); }, "a positive density (kg/m^3)");
    p.nu = d.getCheckOrDefault<double>(
        "nu", 0.0, [](double v) { return v >= 0 && std::isfinite(v); }, "a viscosity >= 0 (m^2/s)");
    return p;
}

}  // namespace

FluidProperties::FluidProperties(const Dictionary& dict) {
    if (!dict.found("phases")) {
        phases_.push_back(readPhase(dict, "fluid"));
        return;
    }
    const auto names = dict.get<std::vector<std::string>>("phases");
    if (names.empty()) {
        throw Error::at(dict.location("phases"), dict.scopedKey("phases"),
                        "expected at least one phase name, found ()");
    }
    for (const std::string& name : names) {
        if (!dict.isDict(name)) {
            throw Error::at(dict.location("phases"), dict.scopedKey(name),
                            "phase '" + name + "' is listed but has no dictionary");
        }
        phases_.push_back(readPhase(dict.subDict(name), name));
    }
}

FluidProperties FluidProperties::read(const std::filesystem::path& file) {
    const Dictionary d = Dictionary::read(file);
    FluidProperties p(d);
    d.reportUnused();
    return p;
}

const Phase& FluidProperties::phase(Index i) const {
    if (i < 0 || static_cast<std::size_t>(i) >= phases_.size()) {
        throw Error("fluidProperties: phase " + std::to_string(i) + " is not defined; there " +
                    (phases_.size() == 1 ? "is 1 phase"
                                         : "are " + std::to_string(phases_.size()) + " phases"));
    }
    return phases_[static_cast<std::size_t>(i)];
}

double FluidProperties::restDensity() const {
    if (phases_.empty()) {
        throw Error("fluidProperties: no phase defined");
    }
    const double rho0 = phases_.front().rho0;
    for (const Phase& p : phases_) {
        if (p.rho0 != rho0) {
            throw Error("fluidProperties: phases '" + phases_.front().name + "' and '" + p.name +
                        "' have different rho0; density ratios are not supported yet");
        }
    }
    return rho0;
}

}  // namespace spindrift::solvers
