#include "models/ParticleSink.h"

#include "core/FormatNumber.h"
#include "core/Parallel.h"

#include <cmath>
#include <limits>

namespace spindrift::models {

namespace {

class BoxSink final : public ParticleSink {
public:
    explicit BoxSink(const Dictionary& d)
        : ParticleSink(d)
        , min_(d.get<Vec3d>("min"))
        , max_(d.getCheck<Vec3d>(
              "max",
              [&](const Vec3d& v) { return (v.array() > min_.array()).all(); },
              "a corner above min in x, y and z")) {}
    std::string type() const override { return "box"; }

protected:
    void inside(const sph::VectorField& x, std::vector<unsigned char>& in) const override {
        const Real *X = x.x(), *Y = x.y(), *Z = x.z();
        const Vec3 lo = min_.cast<Real>(), hi = max_.cast<Real>();
        unsigned char* flag = in.data();
        parallelFor(0, static_cast<std::int64_t>(x.size()), [&](std::int64_t i) {
            flag[i] = X[i] >= lo.x() && X[i] <= hi.x() && Y[i] >= lo.y() && Y[i] <= hi.y() &&
                      Z[i] >= lo.z() && Z[i] <= hi.z();
        });
    }
    std::string describeRegion() const override {
        return "box " + formatVector("%g", min_) + " " + formatVector("%g", max_);
    }

private:
    Vec3d min_, max_;
};

class SphereSink final : public ParticleSink {
public:
    explicit SphereSink(const Dictionary& d)
        : ParticleSink(d)
        , centre_(d.get<Vec3d>("centre"))
        , radius_(d.getCheck<double>(
              "radius", [](double r) { return r > 0 && std::isfinite(r); }, "a length > 0 (m)")) {}
    std::string type() const override { return "sphere"; }

protected:
    void inside(const sph::VectorField& x, std::vector<unsigned char>& in) const override {
        const Real *X = x.x(), *Y = x.y(), *Z = x.z();
        const Vec3 c = centre_.cast<Real>();
        const auto r2 = static_cast<Real>(radius_ * radius_);
        unsigned char* flag = in.data();
        parallelFor(0, static_cast<std::int64_t>(x.size()), [&](std::int64_t i) {
            const Real dx = X[i] - c.x(), dy = Y[i] - c.y(), dz = Z[i] - c.z();
            flag[i] = dx * dx + dy * dy + dz * dz <= r2;
        });
    }
    std::string describeRegion() const override {
        return "sphere at " + formatVector("%g", centre_) + " of radius " +
               formatNumber("%g", radius_) + " m";
    }

private:
    Vec3d centre_;
    double radius_;
};

}  // namespace

ParticleSink::ParticleSink(const Dictionary& d)
    : outside_(d.getChoiceOrDefault<bool>("side", false, {{"inside", false}, {"outside", true}}))
    , start_(d.getCheckOrDefault<double>(
          "start", 0.0, [](double v) { return std::isfinite(v); }, "a time (s)")) {
    end_ = d.getCheckOrDefault<double>(
        "end", std::numeric_limits<double>::infinity(), [&](double v) { return v > start_; },
        "a time after start " + formatNumber("%g", start_) + " s");
}

std::size_t ParticleSink::mark(double t,
                               const sph::VectorField& x,
                               std::vector<unsigned char>& remove) const {
    if (t < start_ || t > end_) {
        return 0;
    }
    inside_.resize(x.size());
    inside(x, inside_);
    std::size_t marked = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if ((inside_[i] != 0) != outside_ && !remove[i]) {
            remove[i] = 1;
            ++marked;
        }
    }
    return marked;
}

std::string ParticleSink::describe() const {
    std::string s =
        name_ + ": deletes what " + (outside_ ? "leaves" : "enters") + " the " + describeRegion();
    if (start_ != 0 || std::isfinite(end_)) {
        s += " from " + formatNumber("%g", start_) + " s";
        if (std::isfinite(end_)) {
            s += " to " + formatNumber("%g", end_) + " s";
        }
    }
    return s;
}

ParticleSinkRegistry& particleSinks() {
    static ParticleSinkRegistry registry = [] {
        ParticleSinkRegistry r;
        r.add("box", [](const Dictionary& d) { return std::make_unique<BoxSink>(d); });
        r.add("sphere", [](const Dictionary& d) { return std::make_unique<SphereSink>(d); });
        return r;
    }();
    return registry;
}

}  // namespace spindrift::models
