#include "bodies/RigidBodyWorld.h"

#include "core/Error.h"

#include <Eigen/Eigenvalues>

#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

namespace spindrift::bodies {

namespace {

btVector3 bt(const Vec3d& v) {
    return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())};
}

Vec3d eigen(const btVector3& v) {
    return {double(v.x()), double(v.y()), double(v.z())};
}

btMatrix3x3 btBasis(const Eigen::Matrix3d& m) {
    return {btScalar(m(0, 0)), btScalar(m(0, 1)), btScalar(m(0, 2)),
            btScalar(m(1, 0)), btScalar(m(1, 1)), btScalar(m(1, 2)),
            btScalar(m(2, 0)), btScalar(m(2, 1)), btScalar(m(2, 2))};
}

Eigen::Matrix3d eigen(const btMatrix3x3& m) {
    Eigen::Matrix3d out;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            out(r, c) = double(m[r][c]);
        }
    }
    return out;
}

}  // namespace

struct RigidBodyWorld::Impl {
    btDefaultCollisionConfiguration configuration;
    btCollisionDispatcher dispatcher{&configuration};
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
    double margin = 0;

    struct Body {
        std::unique_ptr<btConvexHullShape> shape;
        std::unique_ptr<btDefaultMotionState> motion;
        std::unique_ptr<btRigidBody> body;
        Eigen::Matrix3d principal;  ///< the principal axes at the start (columns, world)
        Vec3d startCentre;
        double mass;
    };
    struct Static {
        std::unique_ptr<btTriangleMesh> mesh;
        std::unique_ptr<btBvhTriangleMeshShape> shape;
        std::unique_ptr<btCollisionObject> object;
    };
    std::vector<Body> bodies;
    std::vector<Static> statics;
    struct Moving {
        Static wall;
        std::unique_ptr<btDefaultMotionState> motion;
    };
    std::vector<Moving> moving;
};

RigidBodyWorld::RigidBodyWorld(const Vec3d& gravity, double margin)
    : impl_(std::make_unique<Impl>()) {
    impl_->world.setGravity(bt(gravity));
    btContactSolverInfo& solver = impl_->world.getSolverInfo();
    solver.m_numIterations = 30;
    solver.m_splitImpulse = 1;
    impl_->world.getDispatchInfo().m_enableSatConvex = true;
    impl_->margin = margin;
}

RigidBodyWorld::~RigidBodyWorld() {
    for (auto& b : impl_->bodies) {
        impl_->world.removeRigidBody(b.body.get());
    }
    for (auto& s : impl_->statics) {
        impl_->world.removeCollisionObject(s.object.get());
    }
    for (auto& m : impl_->moving) {
        impl_->world.removeRigidBody(static_cast<btRigidBody*>(m.wall.object.get()));
    }
}

std::size_t RigidBodyWorld::addBody(double mass,
                                    const SolidProperties& solid,
                                    const std::vector<Vec3f>& hull,
                                    const Vec3d& planeNormal) {
    // Bullet wants the inertia diagonal in the body's own frame: the principal axes of the
    // tensor, a right-handed basis.
    const Eigen::Matrix3d inertia = solid.inertia * (mass / solid.volume);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(inertia);
    Eigen::Matrix3d axes = principal.eigenvectors();
    if (axes.determinant() < 0) {
        axes.col(2) = -axes.col(2);
    }
    Impl::Body b;
    b.principal = axes;
    b.startCentre = solid.centre;
    b.mass = mass;
    // The hull's own corners, not every vertex of the surface (a sampled box has
    // hundreds: each contact query is linear in them).
    std::vector<double> points;
    points.reserve(3 * hull.size());
    for (const Vec3f& v : hull) {
        // In the body frame: about the centre, along the principal axes.
        const Vec3d local = axes.transpose() * (v.cast<double>() - solid.centre);
        points.insert(points.end(), {local.x(), local.y(), local.z()});
    }
    btConvexHullComputer corners;
    corners.compute(points.data(), 3 * int(sizeof(double)), int(hull.size()), btScalar(0),
                    btScalar(0));
    b.shape = std::make_unique<btConvexHullShape>();
    for (int k = 0; k < corners.vertices.size(); ++k) {
        b.shape->addPoint(corners.vertices[k], false);
    }
    b.shape->recalcLocalAabb();
    // Contacts of a hull clipped as polygons (SAT) on its own faces, margins left out: a
    // crate rests on the floor and on another crate where its surface is (with GJK on the
    // margins it skidded off a crate it was dropped on, and rested a margin high).
    b.shape->initializePolyhedralFeatures();
    b.shape->setMargin(btScalar(impl_->margin));
    btTransform start;
    start.setBasis(btBasis(axes));
    start.setOrigin(bt(solid.centre));
    b.motion = std::make_unique<btDefaultMotionState>(start);
    const btVector3 diagonal = bt(Vec3d(principal.eigenvalues()));
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), b.motion.get(), b.shape.get(),
                                                  diagonal);
    info.m_friction = 0.5;
    info.m_restitution = 0.1;
    b.body = std::make_unique<btRigidBody>(info);
    b.body->setActivationState(DISABLE_DEACTIVATION);  // the fluid keeps moving it
    b.body->setDamping(0, 0);
    if (planeNormal.squaredNorm() > 0) {
        const Vec3d n = planeNormal.cwiseAbs().normalized();
        b.body->setLinearFactor(bt(Vec3d::Ones() - n));
        b.body->setAngularFactor(bt(n));
    }
    impl_->world.addRigidBody(b.body.get());
    impl_->bodies.push_back(std::move(b));
    return impl_->bodies.size() - 1;
}

void RigidBodyWorld::addStatic(const std::vector<Vec3f>& vertices,
                               const std::vector<std::array<int, 3>>& triangles) {
    Impl::Static s;
    s.mesh = std::make_unique<btTriangleMesh>();
    for (const auto& t : triangles) {
        s.mesh->addTriangle(bt(Vec3d(vertices[t[0]].cast<double>())),
                            bt(Vec3d(vertices[t[1]].cast<double>())),
                            bt(Vec3d(vertices[t[2]].cast<double>())));
    }
    s.shape = std::make_unique<btBvhTriangleMeshShape>(s.mesh.get(), true);
    s.shape->setMargin(btScalar(impl_->margin));
    s.object = std::make_unique<btCollisionObject>();
    s.object->setCollisionShape(s.shape.get());
    s.object->setFriction(0.5);
    s.object->setRestitution(0.1);
    impl_->world.addCollisionObject(s.object.get());
    impl_->statics.push_back(std::move(s));
}

std::size_t RigidBodyWorld::addMovingWall(const std::vector<Vec3f>& vertices,
                                          const std::vector<std::array<int, 3>>& triangles) {
    Impl::Moving m;
    m.wall.mesh = std::make_unique<btTriangleMesh>();
    for (const auto& t : triangles) {
        m.wall.mesh->addTriangle(bt(Vec3d(vertices[t[0]].cast<double>())),
                                 bt(Vec3d(vertices[t[1]].cast<double>())),
                                 bt(Vec3d(vertices[t[2]].cast<double>())));
    }
    m.wall.shape = std::make_unique<btBvhTriangleMeshShape>(m.wall.mesh.get(), true);
    m.wall.shape->setMargin(btScalar(impl_->margin));
    // A kinematic body of no mass: Bullet moves it by its motion state, not by forces.
    m.motion = std::make_unique<btDefaultMotionState>(btTransform::getIdentity());
    btRigidBody::btRigidBodyConstructionInfo info(0, m.motion.get(), m.wall.shape.get());
    info.m_friction = 0.5;
    info.m_restitution = 0.1;
    auto body = std::make_unique<btRigidBody>(info);
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
    impl_->world.addRigidBody(body.get());
    m.wall.object = std::move(body);
    impl_->moving.push_back(std::move(m));
    return impl_->moving.size() - 1;
}

void RigidBodyWorld::setWallPose(std::size_t wall, const RigidPose& pose, bool jump) {
    Impl::Moving& m = impl_->moving.at(wall);
    btTransform t;
    t.setOrigin(bt(pose.position));
    t.setBasis(btBasis(pose.orientation.toRotationMatrix()));
    m.motion->setWorldTransform(t);
    if (jump) {
        auto* body = static_cast<btRigidBody*>(m.wall.object.get());
        body->setWorldTransform(t);
        body->setInterpolationWorldTransform(t);
    }
}

std::size_t RigidBodyWorld::size() const {
    return impl_->bodies.size();
}

double RigidBodyWorld::mass(std::size_t body) const {
    return impl_->bodies.at(body).mass;
}

BodyState RigidBodyWorld::state(std::size_t body) const {
    const Impl::Body& b = impl_->bodies.at(body);
    const btTransform& t = b.body->getCenterOfMassTransform();
    BodyState s;
    s.centre = eigen(t.getOrigin());
    s.orientation = Eigen::Quaterniond(eigen(t.getBasis()) * b.principal.transpose()).normalized();
    s.velocity = eigen(b.body->getLinearVelocity());
    s.angularVelocity = eigen(b.body->getAngularVelocity());
    return s;
}

void RigidBodyWorld::setState(std::size_t body, const BodyState& s) {
    Impl::Body& b = impl_->bodies.at(body);
    btTransform t;
    t.setOrigin(bt(s.centre));
    t.setBasis(btBasis(s.orientation.toRotationMatrix() * b.principal));
    b.body->setCenterOfMassTransform(t);
    b.motion->setWorldTransform(t);
    b.body->setLinearVelocity(bt(s.velocity));
    b.body->setAngularVelocity(bt(s.angularVelocity));
}

RigidPose RigidBodyWorld::pose(std::size_t body) const {
    const Impl::Body& b = impl_->bodies.at(body);
    const BodyState s = state(body);
    RigidPose p;
    p.orientation = s.orientation;
    p.position = s.centre - (s.orientation * b.startCentre);
    p.angularVelocity = s.angularVelocity;
    // RigidPose's velocity is its material's at `position`.
    p.linearVelocity = s.velocity + s.angularVelocity.cross(p.position - s.centre);
    return p;
}

void RigidBodyWorld::applyLoad(std::size_t body, const Vec3d& force, const Vec3d& torque) {
    Impl::Body& b = impl_->bodies.at(body);
    b.body->applyCentralForce(bt(force));
    b.body->applyTorque(bt(torque));
}

void RigidBodyWorld::step(double dt) {
    if (!(dt > 0)) {
        throw Error("RigidBodyWorld::step: dt must be > 0");
    }
    // One step of dt exactly (no fixed substeps): the fluid's step is the clock.
    impl_->world.stepSimulation(btScalar(dt), 0);
}

}  // namespace spindrift::bodies
