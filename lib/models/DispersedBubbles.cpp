#include "models/DispersedBubbles.h"

#include "core/Error.h"
#include "core/Parallel.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace spindrift::models {

namespace {

// Standard gravity: the rate |g| / riseSpeed in a case without gravity.
constexpr Real kStandardGravity = 9.80665f;

}  // namespace

DispersedBubbles::DispersedBubbles(const Dictionary& dict)
    : phaseName_(dict.get<std::string>("phase"))
    , phaseAt_(dict.location("phase"))
    , riseSpeed_(static_cast<Real>(dict.getCheckOrDefault<double>(
          "riseSpeed",
          0.25,
          [](double v) { return v > 0 && std::isfinite(v); },
          "a speed > 0 (m/s)")))
    , burst_(dict.getOrDefault<bool>("burst", true))
    , burstCover_(static_cast<Real>(dict.getCheckOrDefault<double>(
          "burstCover", 0.3, [](double v) { return v > 0 && v < 1; }, "a fraction in (0, 1)"))) {}

void DispersedBubbles::setPhases(const std::vector<std::string>& names) {
    std::string known;
    for (std::size_t p = 0; p < names.size(); ++p) {
        if (names[p] == phaseName_ && p == 0) {
            // The first phase is the carrier the others are measured against.
            throw Error::at(phaseAt_, "phase",
                            "expected the air's phase, found '" + phaseName_ +
                                "', the first of constant/fluidProperties' phases, which is "
                                "the water the bubbles rise through: list the air after it");
        }
        if (names[p] == phaseName_) {
            phase_ = static_cast<Index>(p);
            return;
        }
        known += (known.empty() ? "" : " ") + names[p];
    }
    throw Error::at(
        phaseAt_, "phase",
        "expected a phase of constant/fluidProperties (" + known + "), found '" + phaseName_ + "'");
}

template <class K>
void DispersedBubbles::drag(const K& k, const FluidView& view, sph::VectorField& a) const {
    const auto n = static_cast<std::int64_t>(view.fluid.size());
    const Index* phase = view.fluid.label("phase").data();
    const auto& x = view.fluid.positions();
    const auto& u = view.fluid.vector("U");
    const Real *X = x.x(), *Y = x.y(), *Z = x.z();
    const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
    const auto& lists = view.search.fluidNeighbours();
    const std::int64_t* off = lists.offsets().data();
    const Index* idx = lists.indices().data();
    const Real g = view.gravity.norm() > 0 ? view.gravity.norm() : kStandardGravity;
    const Real rate = g / riseSpeed_;
    const Index air = phase_;
    const auto weight = [&](std::int64_t i, Index j) {
        const Real dx = X[i] - X[j], dy = Y[i] - Y[j], dz = Z[i] - Z[j];
        return k.W(std::sqrt(dx * dx + dy * dy + dz * dz));
    };

    // Each bubble's water neighbours' total weight, so that w_ij averages their velocity,
    // but never less than a full neighbourhood's: a bubble with little water around it (at
    // the surface, or among other bubbles) is dragged in proportion to the water there,
    // instead of handing its whole buoyancy to the few water particles beside it.
    const Real interior = view.restDensity / view.mass - k.W0();
    inverseWaterWeight_.resize(view.fluid.size());
    Real* inverse = inverseWaterWeight_.data();
    parallelFor(0, n, [&](std::int64_t i) {
        inverse[i] = 0;
        if (phase[i] != air) {
            return;
        }
        Real sum = 0;
        for (std::int64_t t = off[i]; t < off[i + 1]; ++t) {
            if (phase[idx[t]] != air) {
                sum += weight(i, idx[t]);
            }
        }
        inverse[i] = 1 / std::max(sum, interior);
    });
    // A bubble is pulled towards its water's velocity; each water particle receives the
    // opposite of every pull it takes part in (w_ij of the bubble's sum), which keeps the
    // momentum of the pair.
    Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
    parallelFor(0, n, [&](std::int64_t i) {
        const bool bubble = phase[i] == air;
        Real sx = 0, sy = 0, sz = 0;
        for (std::int64_t t = off[i]; t < off[i + 1]; ++t) {
            const Index j = idx[t];
            if ((phase[j] == air) == bubble) {
                continue;
            }
            // w of the pair from the bubble's side: its own sum when i is the bubble.
            const Real w = weight(i, j) * (bubble ? inverse[i] : inverse[j]);
            sx += w * (UX[i] - UX[j]);
            sy += w * (UY[i] - UY[j]);
            sz += w * (UZ[i] - UZ[j]);
        }
        AX[i] -= rate * sx;
        AY[i] -= rate * sy;
        AZ[i] -= rate * sz;
    });
}

void DispersedBubbles::addAccelerations(const FluidView& view,
                                        std::span<const Real> rho,
                                        sph::VectorField& a) const {
    (void)rho;
    if (phase_ < 0) {
        throw Error("bubbles: the phases were not set (FluidModel::setPhases)");
    }
    std::visit([&](const auto& k) { drag(k, view, a); }, view.kernel);
}

template <class K>
std::size_t DispersedBubbles::markSurfaced(const K& k,
                                           const FluidView& view,
                                           std::vector<unsigned char>& remove) const {
    const auto n = static_cast<std::int64_t>(view.fluid.size());
    const Index* phase = view.fluid.label("phase").data();
    const auto& x = view.fluid.positions();
    const Real *X = x.x(), *Y = x.y(), *Z = x.z();
    const auto& lists = view.search.fluidNeighbours();
    const std::int64_t* off = lists.offsets().data();
    const Index* idx = lists.indices().data();
    // Up is against gravity; without gravity every neighbour counts, against the whole
    // neighbourhood's rest weight.
    const Real g = view.gravity.norm();
    const Vec3 up = g > 0 ? Vec3(-view.gravity / g) : Vec3::Zero();
    const Real interior = view.restDensity / view.mass - k.W0();
    const Real limit = burstCover_ * (g > 0 ? interior / 2 : interior);
    const Index air = phase_;
    parallelFor(0, n, [&](std::int64_t i) {
        if (phase[i] != air) {
            return;
        }
        Real above = 0;
        for (std::int64_t t = off[i]; t < off[i + 1]; ++t) {
            const Index j = idx[t];
            const Real dx = X[j] - X[i], dy = Y[j] - Y[i], dz = Z[j] - Z[i];
            if (g > 0 ? dx * up.x() + dy * up.y() + dz * up.z() > 0 : j != i) {
                above += k.W(std::sqrt(dx * dx + dy * dy + dz * dz));
            }
        }
        if (above < limit) {
            remove[static_cast<std::size_t>(i)] = 1;
        }
    });
    std::size_t marked = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        marked += phase[i] == air && remove[static_cast<std::size_t>(i)] ? 1 : 0;
    }
    return marked;
}

std::size_t DispersedBubbles::markRemovals(const FluidView& view,
                                           std::span<const Real> rho,
                                           std::vector<unsigned char>& remove) const {
    (void)rho;
    if (!burst_) {
        return 0;
    }
    return std::visit([&](const auto& k) { return markSurfaced(k, view, remove); }, view.kernel);
}

std::string DispersedBubbles::describe() const {
    std::ostringstream s;
    s << "bubbles (phase " << phaseName_ << ", rise speed " << riseSpeed_ << " m/s, "
      << (burst_ ? "bursting with less than " + std::to_string(burstCover_).substr(0, 4) +
                       " of the fluid above"
                 : "not bursting")
      << ")";
    return s.str();
}

}  // namespace spindrift::models
