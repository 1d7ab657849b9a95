#include "core/FluidProperties.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace spindrift {

namespace {

Phase readPhase(const Dictionary& d, const std::string& name) {
    Phase p;
    p.name = name;
    // From a thin gas to twenty times osmium: outside it the particle masses and pressures
    // leave single precision (1e-300 and 1e300 gave NaN positions in the first step).
    p.rho0 = d.getCheck<double>(
        "rho0", [](double v) { return v >= 1e-3 && v <= 1e6; }, "a density in [0.001, 1e6] kg/m^3");
    p.nu = d.getCheckOrDefault<double>(
        "nu", 0.0, [](double v) { return v >= 0 && std::isfinite(v); }, "a viscosity >= 0 (m^2/s)");
    p.rho0At = d.location("rho0");
    p.nuAt = d.location("nu");
    return p;
}

std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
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
    const Phase& first = phases_.front();
    for (const Phase& p : phases_) {
        if (p.rho0 != first.rho0) {
            throw Error::at(p.rho0At, p.name + "/rho0",
                            "phases '" + first.name + "' and '" + p.name + "' differ in rho0 (" +
                                number(first.rho0) + " and " + number(p.rho0) +
                                "), and this needs the one rest density of the fluid: expected " +
                                number(first.rho0) + ", found " + number(p.rho0));
        }
    }
    return first.rho0;
}

}  // namespace spindrift
