#include "core/Motion.h"

#include "core/Error.h"

#include <cmath>
#include <numbers>
#include <sstream>

namespace spindrift {

namespace {

// Roll about x, pitch about y, yaw about z, in degrees, applied in that order (sphSample's
// `rotate` convention).
Eigen::Quaterniond rollPitchYaw(const Vec3d& degrees) {
    const Vec3d r = degrees * (std::numbers::pi / 180.0);
    return Eigen::Quaterniond(Eigen::AngleAxisd(r.z(), Vec3d::UnitZ()) *
                              Eigen::AngleAxisd(r.y(), Vec3d::UnitY()) *
                              Eigen::AngleAxisd(r.x(), Vec3d::UnitX()));
}

Vec3d readVector(ValueReader& in) {
    in.expect('(');
    Vec3d v;
    for (int c = 0; c < 3; ++c) {
        v[c] = in.number();
    }
    in.expect(')');
    return v;
}

}  // namespace

Motion Motion::fromDict(const Dictionary& d) {
    Motion m;
    m.type_ = d.getChoice<Type>("type", {{"none", Type::none},
                                         {"static", Type::none},
                                         {"constantVelocity", Type::constantVelocity},
                                         {"rotation", Type::rotation},
                                         {"table", Type::table},
                                         {"rigidBody", Type::rigidBody}});
    if (m.type_ == Type::constantVelocity) {
        m.velocity_ = d.get<Vec3d>("velocity");
        m.origin_ = d.getOrDefault<Vec3d>("origin", Vec3d::Zero());
    } else if (m.type_ == Type::rotation) {
        m.origin_ = d.get<Vec3d>("origin");
        m.axis_ = d.getCheck<Vec3d>(
                       "axis", [](const Vec3d& a) { return a.norm() > 0; }, "a non-zero axis")
                      .normalized();
        if (d.found("omega") == d.found("rpm")) {
            throw Error::at(d.location(), d.scopedKey("omega"),
                            "expected one of 'omega' (rad/s) or 'rpm'");
        }
        m.omega_ = d.found("omega") ? d.get<double>("omega")
                                    : d.get<double>("rpm") * 2 * std::numbers::pi / 60;
    } else if (m.type_ == Type::rigidBody) {
        if (d.found("density") == d.found("mass")) {
            throw Error::at(d.location(), d.scope(),
                            std::string("expected one of density (kg/m^3) or mass (kg), found ") +
                                (d.found("density") ? "both" : "neither"));
        }
        const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
        if (d.found("density")) {
            m.density_ = d.getCheck<double>("density", positive, "a density > 0 (kg/m^3)");
        } else {
            m.mass_ = d.getCheck<double>("mass", positive, "a mass > 0 (kg)");
        }
        m.velocity_ = d.getOrDefault<Vec3d>("velocity", Vec3d::Zero());
        m.angularVelocity_ = d.getOrDefault<Vec3d>("angularVelocity", Vec3d::Zero());
        if (d.found("planeNormal")) {
            // Bullet holds motion per world axis: a coordinate axis only.
            const Vec3d n = d.getCheck<Vec3d>(
                "planeNormal",
                [](const Vec3d& v) {
                    return (v.array() != 0).count() == 1 && v.allFinite();
                },
                "a coordinate axis, e.g. (0 0 1)");
            m.planeNormal_ = n.cwiseAbs().normalized();
        }
    } else if (m.type_ == Type::table) {
        ValueReader in(d.tokens("values"), d.location("values"), d.scopedKey("values"));
        in.expected = "a list of (t (x y z) (roll pitch yaw))";
        const auto start = in.beginList();
        if (start.uniform) {
            in.fail("a list of rows");
        }
        while (!in.endOfList()) {
            in.expect('(');
            Row row;
            row.t = in.number();
            row.position = readVector(in);
            row.orientation = rollPitchYaw(readVector(in));
            in.expect(')');
            if (!m.table_.empty() && !(row.t > m.table_.back().t)) {
                std::ostringstream msg;  // shortest form: "found 0 after 0.5"
                msg << "expected increasing times, found " << row.t << " after "
                    << m.table_.back().t;
                in.error(msg.str());
            }
            m.table_.push_back(row);
        }
        in.finish();
        if (m.table_.empty()) {
            in.error("expected at least one row, found none");
        }
    }
    return m;
}

const char* Motion::typeName() const {
    switch (type_) {
        case Type::none:
            return "none";
        case Type::constantVelocity:
            return "constantVelocity";
        case Type::rotation:
            return "rotation";
        case Type::table:
            return "table";
        case Type::rigidBody:
            return "rigidBody";
    }
    return "none";
}

RigidPose Motion::pose(double t) const {
    RigidPose p;
    switch (type_) {
        case Type::none:
            break;
        case Type::rigidBody:  // its start: the world frame, the start velocities
            p.linearVelocity = velocity_;
            p.angularVelocity = angularVelocity_;
            break;
        case Type::constantVelocity:
            p.position = origin_ + velocity_ * t;
            p.linearVelocity = velocity_;
            break;
        case Type::rotation:
            p.position = origin_;
            p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(omega_ * t, axis_));
            p.angularVelocity = omega_ * axis_;
            break;
        case Type::table: {
            if (t <= table_.front().t || table_.size() == 1) {
                p.position = table_.front().position;
                p.orientation = table_.front().orientation;
                break;
            }
            if (t >= table_.back().t) {
                p.position = table_.back().position;
                p.orientation = table_.back().orientation;
                break;
            }
            std::size_t i = 1;
            while (table_[i].t < t) {
                ++i;
            }
            const Row& a = table_[i - 1];
            const Row& b = table_[i];
            const double span = b.t - a.t;
            const double w = (t - a.t) / span;
            p.position = (1 - w) * a.position + w * b.position;
            p.orientation = a.orientation.slerp(w, b.orientation);
            p.linearVelocity = (b.position - a.position) / span;
            // The segment's constant angular velocity: axis * angle / span of a -> b.
            Eigen::Quaterniond turn = b.orientation * a.orientation.conjugate();
            if (turn.w() < 0) {
                turn.coeffs() = -turn.coeffs();
            }
            const double s = turn.vec().norm();
            if (s > 0) {
                p.angularVelocity = turn.vec() / s * (2.0 * std::atan2(s, turn.w()) / span);
            }
            break;
        }
    }
    return p;
}

}  // namespace spindrift
