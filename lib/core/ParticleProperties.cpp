#include "core/ParticleProperties.h"

#include <cmath>

namespace spindrift {

ParticleProperties::ParticleProperties(const Dictionary& d) {
    const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
    spacing_ = d.getCheck<double>("particleSpacing", positive, "a spacing > 0 (m)");
    volume_ = d.getCheckOrDefault<double>("particleVolume", spacing_ * spacing_ * spacing_,
                                          positive, "a volume > 0 (m^3)");
    if (const Dictionary* bodies = d.findDict("boundaries")) {
        for (const std::string& name : bodies->keys()) {
            const Dictionary* body = bodies->findDict(name);
            const Dictionary* m = body ? body->findDict("motion") : nullptr;
            if (m && m->found("type")) {
                motions_.emplace(name, Motion::fromDict(*m));
            }
            if (const Dictionary* solid = body ? body->findDict("solid") : nullptr) {
                solids_.emplace(name, SolidProperties::read(*solid));
            }
        }
    }
    // sphSample's record: the keys no application needs are fine.
    d.markUsed();
}

std::optional<SolidProperties> ParticleProperties::solid(const std::string& name) const {
    const auto it = solids_.find(name);
    return it == solids_.end() ? std::nullopt : std::optional<SolidProperties>(it->second);
}

Motion ParticleProperties::motion(const std::string& name) const {
    const auto it = motions_.find(name);
    return it == motions_.end() ? Motion() : it->second;
}

}  // namespace spindrift
