#include "models/ParticleEmitter.h"

#include "core/Error.h"
#include "core/FormatNumber.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace spindrift::models {

namespace {

bool finitePositive(double v) {
    return v > 0 && std::isfinite(v);
}

// The world axis least aligned with `d` (y first, then z, then x on a tie): the default
// `up` of a box opening, so that a horizontal jet's box stands upright.
Vec3d leastAlignedAxis(const Vec3d& d) {
    const Vec3d axes[] = {Vec3d::UnitY(), Vec3d::UnitZ(), Vec3d::UnitX()};
    Vec3d best = axes[0];
    for (const Vec3d& axis : axes) {
        if (std::abs(axis.dot(d)) < std::abs(best.dot(d)) - 1e-12) {
            best = axis;
        }
    }
    return best;
}

// A step through 0 .. n-1 by a stride near n / golden ratio that shares no factor with n:
// neighbouring particles of a layer leave at times far apart, so no row of the lattice
// leaves as a staircase.
std::vector<std::size_t> scrambledOrder(std::size_t n) {
    std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(0.618034 * double(n)));
    while (std::gcd(stride, n) != 1) {
        ++stride;
    }
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) {
        order[k] = (k * stride) % n;
    }
    return order;
}

}  // namespace

ParticleEmitter::ParticleEmitter(std::string name, const Dictionary& d, double spacing)
    : name_(std::move(name))
    , opening_(emitterOpenings().create(d))
    , centre_(d.get<Vec3d>("centre"))
    , spacing_(spacing) {
    direction_ = d.getCheck<Vec3d>(
        "direction", [](const Vec3d& v) { return v.allFinite() && v.norm() > 0; },
        "a non-zero vector");
    direction_.normalize();
    const Vec3d up = d.getCheckOrDefault<Vec3d>(
        "up", leastAlignedAxis(direction_),
        [&](const Vec3d& v) {
            return v.allFinite() && v.cross(direction_).norm() > 1e-6 * v.norm();
        },
        "a vector not along direction");
    axisV_ = (up - up.dot(direction_) * direction_).normalized();
    axisU_ = axisV_.cross(direction_);
    columns_ = opening_->lattice(spacing);
    order_ = scrambledOrder(columns_.size());

    const double area = double(columns_.size()) * spacing * spacing;
    const bool hasSpeed = d.found("speed"), hasRate = d.found("rate");
    if (hasSpeed == hasRate) {
        throw Error::at(d.location(), d.scope(),
                        std::string("expected one of speed (m/s) or rate (m^3/s), found ") +
                            (hasSpeed ? "both" : "neither"));
    }
    speed_ = hasSpeed
                 ? d.getCheck<double>("speed", finitePositive, "a speed > 0 (m/s)")
                 : d.getCheck<double>("rate", finitePositive, "a volume rate > 0 (m^3/s)") / area;
    rate_ = double(columns_.size()) * speed_ / spacing;
    start_ = d.getCheckOrDefault<double>(
        "start", 0.0, [](double v) { return std::isfinite(v); }, "a time (s)");
    end_ = d.getCheckOrDefault<double>(
        "end", std::numeric_limits<double>::infinity(), [&](double v) { return v > start_; },
        "a time after start " + formatNumber("%g", start_) + " s");
    maxParticles_ = d.getCheckOrDefault<std::int64_t>(
        "maxParticles", std::numeric_limits<std::int64_t>::max(),
        [](std::int64_t v) { return v > 0; }, "a count > 0");
    if (d.found("phase")) {
        phaseName_ = d.get<std::string>("phase");
        phaseAt_ = d.location("phase");
    }
}

bool ParticleEmitter::activeAfter(double t) const {
    return created_ < maxParticles_ && t < end_;
}

std::int64_t ParticleEmitter::dueBy(double t) const {
    // Particles k with t_k = start + (k + 1/2) / R <= min(t, end).
    return t < start_
               ? 0
               : static_cast<std::int64_t>(std::floor((std::min(t, end_) - start_) * rate_ + 0.5));
}

void ParticleEmitter::takeDue(double t, std::vector<Particle>& out) {
    if (created_ >= maxParticles_) {
        return;
    }
    const std::int64_t due = dueBy(t);
    const auto perLayer = static_cast<std::int64_t>(columns_.size());
    const Vec3d u = speed_ * direction_;
    for (std::int64_t k = taken_; k < due; ++k) {
        const double leftAt = start_ + (double(k) + 0.5) / rate_;
        const auto& [cu, cv] = columns_[order_[static_cast<std::size_t>(k % perLayer)]];
        out.push_back({centre_ + cu * axisU_ + cv * axisV_ + (t - leftAt) * u, u});
    }
    taken_ = std::max(taken_, due);
}

void ParticleEmitter::restore(std::int64_t taken, std::int64_t created, std::int64_t blocked) {
    taken_ = taken;
    created_ = created;
    blocked_ = blocked;
}

void ParticleEmitter::skipUntil(double t) {
    taken_ = std::max(taken_, dueBy(t));
}

std::string ParticleEmitter::describe() const {
    std::string s = name_ + ": " + opening_->describe() + " at " + formatVector("%g", centre_) +
                    ", " + std::to_string(columns_.size()) + " columns, " +
                    formatNumber("%g", speed_) + " m/s, " + formatNumber("%.4g", rate_) +
                    " particles/s (" +
                    formatNumber("%.4g", rate_ * spacing_ * spacing_ * spacing_) + " m^3/s) from " +
                    formatNumber("%g", start_) + " s";
    if (std::isfinite(end_)) {
        s += " to " + formatNumber("%g", end_) + " s";
    }
    if (maxParticles_ < std::numeric_limits<std::int64_t>::max()) {
        s += ", at most " + std::to_string(maxParticles_) + " particles";
    }
    return s;
}

}  // namespace spindrift::models
