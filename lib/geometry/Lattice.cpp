#include "geometry/Lattice.h"

#include "core/Error.h"

namespace spindrift::geometry {

Lattice::Lattice(Type type, double spacing, const Vec3d& origin)
    : type_(type), spacing_(spacing), origin_(origin) {
    if (!(spacing > 0)) {
        throw Error("lattice: spacing must be positive, found " + std::to_string(spacing));
    }
}

const char* Lattice::typeName(Type type) {
    return type == Type::cubic ? "cubic" : "hcp";
}

double Lattice::particleVolume() const {
    const double s3 = spacing_ * spacing_ * spacing_;
    // hcp: each point owns a rhombic-dodecahedron-like cell of s^3 / sqrt(2).
    return type_ == Type::cubic ? s3 : s3 / std::sqrt(2.0);
}

void Lattice::layerRange(const BoundingBox& box, long& k0, long& k1) const {
    const double dz = type_ == Type::cubic ? spacing_ : spacing_ * layerStep;
    k0 = static_cast<long>(std::ceil((box.lo.z() - origin_.z()) / dz - 1e-9));
    k1 = static_cast<long>(std::floor((box.hi.z() - origin_.z()) / dz + 1e-9));
}

}  // namespace spindrift::geometry
