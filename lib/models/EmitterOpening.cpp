#include "models/EmitterOpening.h"

#include "core/FormatNumber.h"

#include <cmath>

namespace spindrift::models {

namespace {

bool positiveLength(double v) {
    return v > 0 && std::isfinite(v);
}

// Lattice points of a disc: every point of the square lattice through the centre within
// the radius (the centre itself always).
class DiscOpening final : public EmitterOpening {
public:
    explicit DiscOpening(const Dictionary& d)
        : radius_(d.getCheck<double>("radius", positiveLength, "a length > 0 (m)")) {}
    std::string type() const override { return "disc"; }
    std::vector<std::pair<double, double>> lattice(double spacing) const override {
        std::vector<std::pair<double, double>> points;
        const int n = static_cast<int>(std::floor(radius_ / spacing + 1e-6));
        const double r2 = radius_ * radius_ * (1 + 1e-9);
        for (int j = -n; j <= n; ++j) {
            for (int i = -n; i <= n; ++i) {
                const double u = i * spacing, v = j * spacing;
                if (u * u + v * v <= r2) {
                    points.emplace_back(u, v);
                }
            }
        }
        return points;
    }
    std::string describe() const override {
        return "disc of radius " + formatNumber("%g", radius_) + " m";
    }

private:
    double radius_;
};

// Lattice points of a rectangle: as many columns as the width holds spacings (one at
// least), centred.
class BoxOpening final : public EmitterOpening {
public:
    explicit BoxOpening(const Dictionary& d)
        : width_(d.getCheck<double>("width", positiveLength, "a length > 0 (m)"))
        , height_(d.getCheck<double>("height", positiveLength, "a length > 0 (m)")) {}
    std::string type() const override { return "box"; }
    std::vector<std::pair<double, double>> lattice(double spacing) const override {
        const auto count = [&](double size) {
            return std::max(1, static_cast<int>(std::lround(size / spacing)));
        };
        const int nu = count(width_), nv = count(height_);
        std::vector<std::pair<double, double>> points;
        for (int j = 0; j < nv; ++j) {
            for (int i = 0; i < nu; ++i) {
                points.emplace_back((i - 0.5 * (nu - 1)) * spacing, (j - 0.5 * (nv - 1)) * spacing);
            }
        }
        return points;
    }
    std::string describe() const override {
        return "box of " + formatNumber("%g", width_) + " x " + formatNumber("%g", height_) + " m";
    }

private:
    double width_, height_;
};

}  // namespace

EmitterOpeningRegistry& emitterOpenings() {
    static EmitterOpeningRegistry registry = [] {
        EmitterOpeningRegistry r;
        r.add("disc", [](const Dictionary& d) { return std::make_unique<DiscOpening>(d); });
        r.add("box", [](const Dictionary& d) { return std::make_unique<BoxOpening>(d); });
        return r;
    }();
    return registry;
}

}  // namespace spindrift::models
