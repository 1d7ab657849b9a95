#include "core/Dictionary.h"
#include "surface/AnisotropicField.h"
#include "surface/ColourField.h"
#include "surface/MetaballsField.h"
#include "surface/ScalarField.h"
#include "surface/SolenthalerField.h"
#include "surface/ZhuBridsonField.h"

#include <cmath>
#include <memory>
#include <sstream>

namespace spindrift::surface {

namespace {

auto positive = [](double v) { return v > 0; };
auto fraction = [](double v) { return v >= 0 && v <= 1; };

// The level of a field that is about 1 inside the fluid and 0 outside: at 0 or 1 and beyond
// the surface is empty or swallows everything.
double normalisedIsoValue(const Dictionary& d, double fallback) {
    return d.getCheckOrDefault<double>(
        "isoValue", fallback, [](double v) { return v > 0 && v < 1; },
        "a level in (0, 1) of the normalised field");
}

// The level of a signed distance to the particles (m): the field is only defined within the
// kernel support of a particle, so a level beyond it either side is an empty surface.
double distanceIsoValue(const Dictionary& d, const FieldSettings& s) {
    const double h = s.kernelRadius();
    std::ostringstream range;
    range << "an offset in [-" << h << ", " << h << "] m (the kernel support)";
    return d.getCheckOrDefault<double>(
        "isoValue", 0.0, [h](double v) { return std::abs(v) <= h; }, range.str());
}

}  // namespace

void registerScalarFields(Registry<ScalarField, const FieldSettings&>& r) {
    r.add("colourField", [](const Dictionary& d, const FieldSettings& s) {
        return std::make_unique<ColourField>(s, normalisedIsoValue(d, 0.6));
    });
    r.add("metaballs", [](const Dictionary& d, const FieldSettings& s) {
        return std::make_unique<MetaballsField>(
            s, d.getCheckOrDefault<double>("isoValue", 1.0, positive, "a positive level"),
            d.getCheckOrDefault<double>("blobRadius", 1.1, positive, "a positive number"),
            d.getCheckOrDefault<double>("blobbiness", 1.0, positive, "a positive number"));
    });
    r.add("zhuBridson", [](const Dictionary& d, const FieldSettings& s) {
        return std::make_unique<ZhuBridsonField>(
            s, distanceIsoValue(d, s),
            d.getCheckOrDefault<double>("radius", 4.0, positive, "a positive number"),
            d.getCheckOrDefault<double>("particleRadiusFactor", 1.0, positive,
                                        "a positive number"));
    });
    r.add("solenthaler", [](const Dictionary& d, const FieldSettings& s) {
        const double tLow = d.getOrDefault<double>("tLow", 0.4);
        const double tHigh = d.getCheckOrDefault<double>(
            "tHigh", 3.5, [tLow](double v) { return v > tLow; }, "a number above tLow");
        return std::make_unique<SolenthalerField>(
            s, distanceIsoValue(d, s),
            d.getCheckOrDefault<double>("radius", 4.0, positive, "a positive number"),
            d.getCheckOrDefault<double>("particleRadiusFactor", 1.0, positive, "a positive number"),
            tLow, tHigh);
    });
    r.add("anisotropic", [](const Dictionary& d, const FieldSettings& s) {
        AnisotropicField::Parameters p;
        p.neighbourhoodRadius = d.getCheckOrDefault<double>(
            "neighbourhoodRadius", p.neighbourhoodRadius, positive, "a positive number");
        p.smoothingRadius = d.getCheckOrDefault<double>("smoothingRadius", p.smoothingRadius,
                                                        positive, "a positive number");
        p.smoothing =
            d.getCheckOrDefault<double>("smoothing", p.smoothing, fraction, "a number in [0, 1]");
        p.minNeighbours = d.getCheckOrDefault<int>(
            "minNeighbours", p.minNeighbours, [](int v) { return v >= 0; }, "a count >= 0");
        p.kr = d.getCheckOrDefault<double>(
            "kr", p.kr, [](double v) { return v >= 1; }, "a number >= 1");
        p.kn = d.getCheckOrDefault<double>("kn", p.kn, positive, "a positive number");
        p.maxStretch = d.getCheckOrDefault<double>(
            "maxStretch", p.maxStretch, [](double v) { return v >= 1; }, "a number >= 1");
        return std::make_unique<AnisotropicField>(s, normalisedIsoValue(d, 0.6), p);
    });
}

}  // namespace spindrift::surface
