#include <smx/simulator/world.h>

#include <btBulletDynamicsCommon.h>

#include <algorithm>

#include <cmath>

namespace smx::simulator {

namespace {

btVector3 bt(const Eigen::Vector3d& v)
{
    return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
Eigen::Vector3d eig(const btVector3& v)
{
    return {v.x(), v.y(), v.z()};
}

btTransform bt(const Eigen::Isometry3d& T)
{
    const Eigen::Quaterniond q(T.rotation());
    return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
                       bt(Eigen::Vector3d(T.translation())));
}

Eigen::Isometry3d eig(const btTransform& t)
{
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const btQuaternion q = t.getRotation();
    T.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
    T.translation() = eig(t.getOrigin());
    return T;
}

std::unique_ptr<btCollisionShape> makeShape(const Shape& s)
{
    switch (s.type) {
    case ShapeType::Box:
        return std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * s.size)));
    case ShapeType::Cylinder:
        return std::make_unique<btCylinderShapeZ>(
            btVector3(btScalar(s.radius), btScalar(s.radius), btScalar(0.5 * s.height)));
    case ShapeType::Sphere:
        return std::make_unique<btSphereShape>(btScalar(s.radius));
    }
    return nullptr;
}

} // namespace

struct World::Impl
{
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

    std::vector<std::unique_ptr<btCollisionShape>> shapes; // owned, children included
    std::vector<std::unique_ptr<btMotionState>> motions;
    std::vector<std::unique_ptr<btRigidBody>> statics;
    struct Body
    {
        uint32_t id;
        std::unique_ptr<btRigidBody> body;
        Eigen::Isometry3d comInObject; // the body frame (centre of mass) in the object frame
        double mass = 0;
        btVector3 inertia{0, 0, 0};
        bool kinematic = false;
    };
    std::vector<Body> bodies;
    double restFor = 0;

    // The hand: a kinematic compound, in the world while `handIn`.
    HandGeometry handGeometry;
    Eigen::Vector3d shoulder = Eigen::Vector3d(0.45, -0.55, 0.35);
    std::unique_ptr<btCompoundShape> handShape;
    std::vector<std::unique_ptr<btCollisionShape>> handChildren;
    std::unique_ptr<btDefaultMotionState> handMotion;
    std::unique_ptr<btRigidBody> hand;
    bool handIn = false;
    Eigen::Isometry3d handPose = Eigen::Isometry3d::Identity();
    std::vector<HandTouch> touches;

    Body& body(uint32_t id)
    {
        for (auto& b : bodies)
            if (b.id == id) return b;
        throw std::out_of_range("no object with id " + std::to_string(id));
    }

    ~Impl()
    {
        if (handIn) world.removeRigidBody(hand.get());
        for (auto& b : bodies)
            world.removeRigidBody(b.body.get());
        for (auto& s : statics)
            world.removeRigidBody(s.get());
    }

    btRigidBody* addStatic(std::unique_ptr<btCollisionShape> shape, const Eigen::Isometry3d& T, double friction)
    {
        motions.push_back(std::make_unique<btDefaultMotionState>(bt(T)));
        btRigidBody::btRigidBodyConstructionInfo info(0, motions.back().get(), shape.get());
        info.m_friction = btScalar(friction);
        statics.push_back(std::make_unique<btRigidBody>(info));
        shapes.push_back(std::move(shape));
        world.addRigidBody(statics.back().get());
        return statics.back().get();
    }
};

World::World(const Scene& scene, const WorldOptions& options)
    : scene_(scene), options_(options), impl_(std::make_unique<Impl>())
{
    Impl& w = *impl_;
    w.world.setGravity(btVector3(0, 0, btScalar(-options.gravity)));

    w.addStatic(makeShape(Shape{ShapeType::Box, scene.table.size, 0, 0, {}, {}, {}}), scene.table.pose.isometry(),
                scene.table.friction);
    Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
    floor.translation() = Eigen::Vector3d(0, 0, scene.table.topZ() - options.floorBelowTable - 0.05);
    w.addStatic(std::make_unique<btBoxShape>(btVector3(10, 10, 0.05)), floor, 0.6);

    for (const Object& o : scene.objects) {
        // Centre of mass: volume-weighted centroid of the shapes (uniform density).
        double volume = 0;
        Eigen::Vector3d com = Eigen::Vector3d::Zero();
        for (const Shape& s : o.shapes) {
            volume += s.volume();
            com += s.volume() * s.pose.position;
        }
        com /= volume;
        Eigen::Isometry3d comInObject = Eigen::Isometry3d::Identity();
        comInObject.translation() = com;

        auto compound = std::make_unique<btCompoundShape>();
        for (const Shape& s : o.shapes) {
            auto child = makeShape(s);
            compound->addChildShape(bt(Eigen::Isometry3d(comInObject.inverse() * s.pose.isometry())), child.get());
            w.shapes.push_back(std::move(child));
        }
        btVector3 inertia(0, 0, 0);
        compound->calculateLocalInertia(btScalar(o.mass), inertia);
        w.motions.push_back(
            std::make_unique<btDefaultMotionState>(bt(Eigen::Isometry3d(o.pose.isometry() * comInObject))));
        btRigidBody::btRigidBodyConstructionInfo info(btScalar(o.mass), w.motions.back().get(), compound.get(),
                                                      inertia);
        info.m_friction = btScalar(o.friction);
        info.m_rollingFriction = btScalar(0.001);
        info.m_spinningFriction = btScalar(0.001);
        info.m_linearDamping = btScalar(0.05);
        info.m_angularDamping = btScalar(0.1);
        auto body = std::make_unique<btRigidBody>(info);
        body->setSleepingThresholds(btScalar(options.settleLinear * 2), btScalar(options.settleAngular * 2));
        w.world.addRigidBody(body.get());
        w.shapes.push_back(std::move(compound));
        w.bodies.push_back({o.id, std::move(body), comInObject, o.mass, inertia, false});
    }
    for (const Shape& b : scene.backdrop)
        w.addStatic(makeShape(b), b.pose.isometry(), 0.5);
}

World::~World() = default;

void World::step(int steps)
{
    const btScalar dt = btScalar(options_.timeStep);
    for (int i = 0; i < steps; ++i) {
        impl_->world.stepSimulation(dt, 1, dt);
        time_ += options_.timeStep;
        if (impl_->handIn) recordHandTouches();
        impl_->restFor = atRest() ? impl_->restFor + options_.timeStep : 0;
    }
}

bool World::atRest() const
{
    for (const auto& b : impl_->bodies) {
        if (!b.body->isActive()) continue;
        if (b.body->getLinearVelocity().length() > options_.settleLinear) return false;
        if (b.body->getAngularVelocity().length() > options_.settleAngular) return false;
    }
    return true;
}

SettleResult World::settle(double timeLimit)
{
    SettleResult r;
    impl_->restFor = 0;
    while (r.time < timeLimit) {
        step();
        r.time += options_.timeStep;
        if (impl_->restFor >= options_.settleHold - 1e-9) {
            r.settled = true;
            break;
        }
    }
    return r;
}

std::map<uint32_t, Pose> World::poses() const
{
    std::map<uint32_t, Pose> out;
    for (const auto& b : impl_->bodies)
        out[b.id] = Pose::fromIsometry(eig(b.body->getWorldTransform()) * b.comInObject.inverse());
    return out;
}

Pose World::pose(uint32_t id) const
{
    for (const auto& b : impl_->bodies)
        if (b.id == id) return Pose::fromIsometry(eig(b.body->getWorldTransform()) * b.comInObject.inverse());
    throw std::out_of_range("no object with id " + std::to_string(id));
}

std::vector<WorldShape> World::shapes() const
{
    std::vector<WorldShape> out;
    Shape table{ShapeType::Box, scene_.table.size, 0, 0, scene_.table.pose, scene_.table.color, scene_.table.texture};
    out.push_back({table, 0});
    for (const Shape& b : scene_.backdrop)
        out.push_back({b, 0});
    const auto now = poses();
    for (const Object& o : scene_.objects) {
        const Eigen::Isometry3d T = now.at(o.id).isometry();
        for (const Shape& s : o.shapes) {
            WorldShape ws{s, o.id};
            ws.shape.pose = Pose::fromIsometry(T * s.pose.isometry());
            out.push_back(ws);
        }
    }
    if (impl_->handIn) {
        const Eigen::Isometry3d& H = impl_->handPose;
        for (Shape s : impl_->handGeometry.handShapes()) {
            s.pose = Pose::fromIsometry(H * s.pose.isometry());
            out.push_back({s, kHandLabel});
        }
        for (const Shape& s : impl_->handGeometry.armShapes(H, impl_->shoulder))
            out.push_back({s, kArmLabel});
    }
    return out;
}

PushOutcome World::push(const PushParams& p)
{
    PushOutcome out;
    Impl& w = *impl_;
    const Eigen::Vector3d dir = p.direction.normalized();
    if (!(p.distance > 0) || !(p.speed > 0) || !dir.allFinite()) {
        out.settle = settle(p.settleLimit);
        return out;
    }
    // Hand orientation: x along the push, z as close to world up as possible.
    Eigen::Vector3d z = Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(dir) * dir;
    if (z.norm() < 1e-6) z = Eigen::Vector3d::UnitY();
    z.normalize();
    Eigen::Matrix3d R;
    R << dir, z.cross(dir), z;
    const Eigen::Quaterniond q(R);

    const Eigen::Vector3d start = p.contact - dir * p.pusherRadius;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = start;

    btSphereShape sphere(btScalar(p.pusherRadius));
    btDefaultMotionState motion(bt(T));
    btRigidBody::btRigidBodyConstructionInfo info(0, &motion, &sphere);
    info.m_friction = 0.3f;
    btRigidBody pusher(info);
    pusher.setCollisionFlags(pusher.getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    pusher.setActivationState(DISABLE_DEACTIVATION);
    w.world.addRigidBody(&pusher);
    for (auto& b : w.bodies)
        b.body->activate(true);

    const int steps = std::max(1, static_cast<int>(std::ceil(p.distance / p.speed / options_.timeStep)));
    const int poseEvery = std::max(1, static_cast<int>(std::lround(p.handPoseEvery / options_.timeStep)));
    out.handPoses.push_back(Pose{start, q});
    out.contacts.push_back(contactsWith(&pusher, kPusherLabel, 0.001)); // before the first step: as at rest
    for (int i = 1; i <= steps; ++i) {
        const double s = p.distance * i / steps;
        T.translation() = start + dir * s;
        motion.setWorldTransform(bt(T));
        step();
        out.distanceMoved = s;
        if (i % poseEvery == 0 || i == steps) {
            out.handPoses.push_back(Pose{Eigen::Vector3d(T.translation()), q});
            out.contacts.push_back(contactsWith(&pusher, kPusherLabel, 0.001));
        }
        const int manifolds = w.dispatcher.getNumManifolds();
        for (int m = 0; m < manifolds; ++m) {
            const btPersistentManifold* pm = w.dispatcher.getManifoldByIndexInternal(m);
            if (pm->getNumContacts() == 0) continue;
            const btCollisionObject* other = nullptr;
            if (pm->getBody0() == &pusher) other = pm->getBody1();
            if (pm->getBody1() == &pusher) other = pm->getBody0();
            if (!other) continue;
            for (const auto& b : w.bodies)
                if (b.body.get() == other) out.touched.insert(b.id);
        }
    }
    w.world.removeRigidBody(&pusher);
    out.settle = settle(p.settleLimit);
    return out;
}

Eigen::Vector3d World::centreOfMass(uint32_t id) const
{
    return eig(impl_->body(id).body->getWorldTransform().getOrigin());
}

void World::setHandGeometry(const HandGeometry& geometry, const Eigen::Vector3d& shoulder)
{
    Impl& w = *impl_;
    const bool wasIn = w.handIn;
    const Eigen::Isometry3d pose = w.handPose;
    removeHand();
    w.handGeometry = geometry;
    w.shoulder = shoulder;
    w.hand.reset();
    w.handShape.reset();
    w.handChildren.clear();
    if (wasIn) placeHand(Pose::fromIsometry(pose));
}

const HandGeometry& World::handGeometry() const
{
    return impl_->handGeometry;
}

void World::placeHand(const Pose& palm)
{
    Impl& w = *impl_;
    w.handPose = palm.isometry();
    if (!w.hand) {
        w.handShape = std::make_unique<btCompoundShape>();
        for (const Shape& s : w.handGeometry.handShapes()) {
            auto child = makeShape(s);
            w.handShape->addChildShape(bt(s.pose.isometry()), child.get());
            w.handChildren.push_back(std::move(child));
        }
        w.handMotion = std::make_unique<btDefaultMotionState>(bt(w.handPose));
        btRigidBody::btRigidBodyConstructionInfo info(0, w.handMotion.get(), w.handShape.get());
        info.m_friction = 0.5f;
        w.hand = std::make_unique<btRigidBody>(info);
        w.hand->setCollisionFlags(w.hand->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
        w.hand->setActivationState(DISABLE_DEACTIVATION);
    }
    w.handMotion->setWorldTransform(bt(w.handPose));
    if (!w.handIn) { // appears where it is placed, with no velocity
        w.hand->setWorldTransform(bt(w.handPose));
        w.hand->setInterpolationWorldTransform(bt(w.handPose));
        w.world.addRigidBody(w.hand.get());
        w.handIn = true;
    }
    for (auto& b : w.bodies)
        if (!b.kinematic) b.body->activate(true);
}

void World::removeHand()
{
    Impl& w = *impl_;
    if (w.handIn) w.world.removeRigidBody(w.hand.get());
    w.handIn = false;
}

bool World::hasHand() const
{
    return impl_->handIn;
}

Pose World::handPose() const
{
    return impl_->handIn ? Pose::fromIsometry(impl_->handPose) : Pose{};
}

ContactPairs World::contacts(double tolerance) const
{
    return contactsWith(nullptr, 0, tolerance);
}

ContactPairs World::contactsWith(const void* extra, uint32_t extraId, double tolerance) const
{
    Impl& w = *impl_;
    const auto idOf = [&](const btCollisionObject* o) -> int64_t {
        if (extra && o == extra) return extraId;
        if (w.handIn && o == w.hand.get()) return kHandLabel;
        for (const auto& b : w.bodies)
            if (b.body.get() == o) return b.id;
        return -1; // table, backdrop: background
    };
    ContactPairs out;
    const int manifolds = w.dispatcher.getNumManifolds();
    for (int m = 0; m < manifolds; ++m) {
        const btPersistentManifold* pm = w.dispatcher.getManifoldByIndexInternal(m);
        const int64_t a = idOf(pm->getBody0()), b = idOf(pm->getBody1());
        if (a < 0 || b < 0 || a == b) continue;
        for (int c = 0; c < pm->getNumContacts(); ++c)
            if (pm->getContactPoint(c).getDistance() <= btScalar(tolerance)) {
                out.emplace_back(uint32_t(std::min(a, b)), uint32_t(std::max(a, b)));
                break;
            }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

std::vector<HandTouch> World::takeHandTouches()
{
    std::vector<HandTouch> out;
    out.swap(impl_->touches);
    return out;
}

void World::recordHandTouches()
{
    Impl& w = *impl_;
    const int manifolds = w.dispatcher.getNumManifolds();
    for (int m = 0; m < manifolds; ++m) {
        const btPersistentManifold* pm = w.dispatcher.getManifoldByIndexInternal(m);
        const bool handIs0 = pm->getBody0() == w.hand.get(), handIs1 = pm->getBody1() == w.hand.get();
        if (!handIs0 && !handIs1) continue;
        const btCollisionObject* other = handIs0 ? pm->getBody1() : pm->getBody0();
        for (const auto& b : w.bodies) {
            if (b.body.get() != other) continue;
            for (int c = 0; c < pm->getNumContacts(); ++c) {
                const btManifoldPoint& pt = pm->getContactPoint(c);
                if (pt.getDistance() > 0.001f) continue;
                HandTouch t;
                t.object = b.id;
                t.point = eig(handIs0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
                t.part = w.handGeometry.partAt(w.handPose, t.point);
                t.time = time_;
                w.touches.push_back(t);
            }
        }
    }
}

void World::setKinematic(uint32_t id, bool kinematic)
{
    Impl& w = *impl_;
    Impl::Body& b = w.body(id);
    if (b.kinematic == kinematic) return;
    btRigidBody* body = b.body.get();
    w.world.removeRigidBody(body);
    body->setLinearVelocity(btVector3(0, 0, 0));
    body->setAngularVelocity(btVector3(0, 0, 0));
    if (kinematic) {
        body->setMassProps(0, btVector3(0, 0, 0));
        body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
        body->setActivationState(DISABLE_DEACTIVATION);
        body->getMotionState()->setWorldTransform(body->getWorldTransform());
    } else {
        body->setMassProps(btScalar(b.mass), b.inertia);
        body->setCollisionFlags(body->getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
        body->forceActivationState(ACTIVE_TAG);
        body->setDeactivationTime(0);
    }
    body->updateInertiaTensor();
    w.world.addRigidBody(body);
    b.kinematic = kinematic;
}

void World::setObjectPose(uint32_t id, const Pose& pose)
{
    Impl::Body& b = impl_->body(id);
    const btTransform T = bt(Eigen::Isometry3d(pose.isometry() * b.comInObject));
    if (b.kinematic) {
        b.body->getMotionState()->setWorldTransform(T);
    } else {
        b.body->setWorldTransform(T);
        b.body->getMotionState()->setWorldTransform(T);
        b.body->setLinearVelocity(btVector3(0, 0, 0));
        b.body->setAngularVelocity(btVector3(0, 0, 0));
        b.body->activate(true);
    }
}

} // namespace smx::simulator
