#include "whitewater/FoamSettings.h"

#include "core/Error.h"
#include "core/MemoryBudget.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace spindrift::whitewater {

namespace {

std::string str(Real v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

bool finiteNonNegative(Real v) {
    return std::isfinite(v) && v >= 0;
}
bool finitePositive(Real v) {
    return std::isfinite(v) && v > 0;
}

PotentialLimits readLimits(const Dictionary& d,
                           const std::string& key,
                           PotentialLimits fallback,
                           bool withRate) {
    const Dictionary* sub = d.findDict(key);
    if (!sub) {
        if (d.found(key)) {
            throw Error::at(d.location(key), d.scopedKey(key),
                            "expected a dictionary { min ...; max ...; }, found a value");
        }
        return fallback;
    }
    PotentialLimits l;
    l.min = sub->getCheckOrDefault<Real>("min", fallback.min, finiteNonNegative, "a number >= 0");
    l.max = sub->getCheckOrDefault<Real>("max", fallback.max, finitePositive, "a number > 0");
    if (!(l.max > l.min)) {
        throw Error::at(sub->location("max"), sub->scopedKey("max"),
                        "expected a number > min (" + str(l.min) + "), found " + str(l.max));
    }
    if (withRate) {
        l.k = sub->getCheckOrDefault<Real>("k", fallback.k, finiteNonNegative, "a rate >= 0 (1/s)");
    }
    return l;
}

}  // namespace

FoamSettings FoamSettings::read(const Dictionary& d) {
    FoamSettings s;
    s.seed = static_cast<std::uint64_t>(d.getCheckOrDefault<long>(
        "seed", 1, [](long v) { return v >= 0; }, "an integer >= 0"));
    s.subSteps = d.getCheckOrDefault<int>(
        "subSteps", 1, [](int v) { return v >= 1 && v <= 10000; }, "an integer in [1, 10000]");
    s.foamScale = d.getCheckOrDefault<Real>("foamScale", 1, finiteNonNegative, "a number >= 0");
    s.trappedAir = readLimits(d, "trappedAir", s.trappedAir, true);
    if (const Dictionary* wc = d.findDict("waveCrest")) {
        s.minCosine = wc->getCheckOrDefault<Real>(
            "minCosine", s.minCosine, [](Real v) { return v >= -1 && v <= 1; },
            "a cosine in [-1, 1]");
    }
    s.waveCrest = readLimits(d, "waveCrest", s.waveCrest, true);
    s.kineticEnergy = readLimits(d, "kineticEnergy", s.kineticEnergy, false);

    if (d.found("lifetime")) {
        const auto lt = d.get<std::vector<double>>("lifetime");
        if (lt.size() != 2 || !(lt[0] > 0) || !(lt[1] >= lt[0]) || !std::isfinite(lt[1])) {
            throw Error::at(d.location("lifetime"), d.scopedKey("lifetime"),
                            "expected (min max) with 0 < min <= max (s), found " +
                                std::to_string(lt.size()) + " values");
        }
        s.lifetimeMin = static_cast<Real>(lt[0]);
        s.lifetimeMax = static_cast<Real>(lt[1]);
    } else {
        d.getOrDefault<std::vector<double>>("lifetime", {2.0, 5.0});
    }

    s.sprayNeighbours = d.getCheckOrDefault<int>(
        "sprayNeighbours", 6, [](int v) { return v >= 0; }, "an integer >= 0");
    s.bubbleNeighbours = d.getCheckOrDefault<int>(
        "bubbleNeighbours", 20, [&](int v) { return v >= s.sprayNeighbours; },
        "an integer >= sprayNeighbours (" + std::to_string(s.sprayNeighbours) + ")");

    if (const Dictionary* spray = d.findDict("spray")) {
        s.sprayDrag = spray->getCheckOrDefault<Real>("drag", 0, finiteNonNegative,
                                                     "a drag coefficient >= 0 (1/s)");
    }
    if (const Dictionary* bubble = d.findDict("bubble")) {
        s.buoyancy =
            bubble->getCheckOrDefault<Real>("buoyancy", s.buoyancy, finiteNonNegative, "k_b >= 0");
        s.bubbleDrag = bubble->getCheckOrDefault<Real>(
            "drag", s.bubbleDrag, [](Real v) { return v >= 0 && v <= 1; },
            "k_d in [0, 1] (the bubble velocity relaxes toward the fluid by k_d per step)");
    }

    if (const Dictionary* domain = d.findDict("domain")) {
        s.bounded = true;
        s.domainMin = domain->get<Vec3d>("min").cast<Real>();
        s.domainMax = domain->get<Vec3d>("max").cast<Real>();
        if (!(s.domainMax.array() > s.domainMin.array()).all()) {
            throw Error::at(domain->location("max"), domain->scopedKey("max"),
                            "expected every component greater than min's");
        }
        s.outside = domain->getChoiceOrDefault<OutsidePolicy>(
            "outside", OutsidePolicy::kill,
            {{"kill", OutsidePolicy::kill}, {"clamp", OutsidePolicy::clamp}});
    }

    s.maxParticles = d.getCheckOrDefault<long>(
        "maxParticles", 10'000'000, [](long v) { return v >= 0 && v < (1L << 31); },
        "an integer in [0, 2^31)");
    // The cap is what keeps a run within memory, so it must fit: a diffuse particle's 36
    // bytes of fields, twice over while its arrays grow, and the step's emission and
    // removal buffers beside them.
    requireMemory({"diffuse particles at most (maxParticles)", double(s.maxParticles),
                   double(s.maxParticles) * 96.0},
                  d.found("maxParticles") ? d.location("maxParticles") : d.location(),
                  d.scopedKey("maxParticles"), "lower maxParticles");
    s.budgetPolicy = d.getChoiceOrDefault<BudgetPolicy>(
        "budgetPolicy", BudgetPolicy::shortestLifetime,
        {{"shortestLifetime", BudgetPolicy::shortestLifetime}, {"oldest", BudgetPolicy::oldest}});

    if (d.found("particleSpacing")) {
        s.particleSpacing =
            d.getCheck<Real>("particleSpacing", finitePositive, "a spacing > 0 (m)");
    }
    if (d.found("support")) {
        s.support = d.getCheck<Real>("support", finitePositive, "a support radius > 0 (m)");
    }
    if (d.found("restDensity")) {
        s.restDensity = d.getCheck<Real>("restDensity", finitePositive, "a density > 0 (kg/m^3)");
    }
    return s;
}

}  // namespace spindrift::whitewater
