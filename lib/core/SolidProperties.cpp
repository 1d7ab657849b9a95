#include "core/SolidProperties.h"

#include "core/Dictionary.h"
#include "core/Error.h"

#include <cmath>

namespace spindrift {

SolidProperties SolidProperties::ofSurface(const std::vector<Vec3f>& vertices,
                                           const std::vector<std::array<int, 3>>& triangles) {
    // Per tetrahedron (0, a, b, c) of signed volume v = a . (b x c) / 6: the first moment
    // v (a + b + c) / 4 and the second moment (the covariance integral of x x^T)
    // v / 20 (a a^T + b b^T + c c^T + s s^T), s = a + b + c.
    double volume = 0;
    Vec3d first = Vec3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (const auto& t : triangles) {
        const Vec3d a = vertices[t[0]].cast<double>(), b = vertices[t[1]].cast<double>(),
                    c = vertices[t[2]].cast<double>();
        const double v = a.dot(b.cross(c)) / 6;
        const Vec3d s = a + b + c;
        volume += v;
        first += v * s / 4;
        second += v / 20 *
                  (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
    if (!(std::abs(volume) > 0)) {
        throw Error("a rigid body's surface encloses no volume (is it closed?)");
    }
    SolidProperties m;
    m.volume = std::abs(volume);
    m.centre = first / volume;
    // The covariance about the centre, then the inertia tensor tr(C) I - C.
    const Eigen::Matrix3d central =
        (volume < 0 ? -second : second) - m.volume * m.centre * m.centre.transpose();
    m.inertia = central.trace() * Eigen::Matrix3d::Identity() - central;
    return m;
}

void SolidProperties::write(Dictionary& d) const {
    d.set("volume", volume);
    d.set("centreOfMass", centre);
    d.set("inertia", inertia);
}

SolidProperties SolidProperties::read(const Dictionary& d) {
    SolidProperties s;
    s.volume = d.getCheck<double>(
        "volume", [](double v) { return v > 0 && std::isfinite(v); }, "a volume > 0 (m^3)");
    s.centre = d.get<Vec3d>("centreOfMass");
    s.inertia = d.get<Eigen::Matrix3d>("inertia");
    return s;
}

}  // namespace spindrift
