// Baselines of the render benchmark (render_baselines.h).
#include "render_baselines.h"

#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <btBulletCollisionCommon.h>

#include <cmath>
#include <limits>

namespace smx::bench {

namespace sim = smx::simulator;

namespace {

btTransform toBullet(const Eigen::Isometry3d& T)
{
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d t = T.translation();
    return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
                       btVector3(btScalar(t.x()), btScalar(t.y()), btScalar(t.z())));
}

std::unique_ptr<btCollisionShape> toBullet(const sim::Shape& s)
{
    std::unique_ptr<btCollisionShape> out;
    switch (s.type) {
    case sim::ShapeType::Box:
        out = std::make_unique<btBoxShape>(
            btVector3(btScalar(s.size.x() / 2), btScalar(s.size.y() / 2), btScalar(s.size.z() / 2)));
        break;
    case sim::ShapeType::Cylinder:
        out = std::make_unique<btCylinderShapeZ>(
            btVector3(btScalar(s.radius), btScalar(s.radius), btScalar(s.height / 2)));
        break;
    case sim::ShapeType::Sphere:
        out = std::make_unique<btSphereShape>(btScalar(s.radius));
        break;
    }
    // Bullet's default margin (4 cm) rounds box and cylinder edges; ray tests should see the
    // exact shape, as the analytic renderer does.
    if (s.type != sim::ShapeType::Sphere) out->setMargin(btScalar(0.0005));
    return out;
}

// A cloud of the camera's size in which nothing was hit: NaN points, black, label 0.
sim::RenderedCloud emptyCloud(const sim::Camera& c)
{
    const size_t n = size_t(c.width) * size_t(c.height);
    sim::RenderedCloud out;
    out.width = uint32_t(c.width);
    out.height = uint32_t(c.height);
    out.xyz.assign(3 * n, std::numeric_limits<float>::quiet_NaN());
    out.rgb.assign(3 * n, 0);
    out.labels.assign(n, 0);
    return out;
}

} // namespace

struct BulletRayCaster::Impl
{
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btCollisionWorld world{&dispatcher, &broadphase, &config};
    std::vector<std::unique_ptr<btCollisionShape>> shapes;
    std::vector<std::unique_ptr<btCollisionObject>> objects;
    std::vector<sim::WorldShape> source;

    ~Impl()
    {
        for (auto& o : objects)
            world.removeCollisionObject(o.get());
    }
};

BulletRayCaster::BulletRayCaster(const std::vector<sim::WorldShape>& shapes) : impl_(std::make_unique<Impl>())
{
    impl_->source = shapes;
    for (size_t i = 0; i < shapes.size(); ++i) {
        impl_->shapes.push_back(toBullet(shapes[i].shape));
        auto o = std::make_unique<btCollisionObject>();
        o->setCollisionShape(impl_->shapes.back().get());
        o->setWorldTransform(toBullet(shapes[i].shape.pose.isometry()));
        o->setUserIndex(static_cast<int>(i));
        impl_->world.addCollisionObject(o.get());
        impl_->objects.push_back(std::move(o));
    }
    impl_->world.updateAabbs();
}

BulletRayCaster::~BulletRayCaster() = default;

sim::RenderedCloud BulletRayCaster::cast(const sim::Camera& c, double maxDepth) const
{
    sim::RenderedCloud out = emptyCloud(c);
    const Eigen::Matrix3d R = c.pose.linear();
    const btVector3 from = toBullet(c.pose).getOrigin();
    for (int v = 0; v < c.height; ++v) {
        for (int u = 0; u < c.width; ++u) {
            // Camera-frame ray (x, y, 1): the hit fraction times maxDepth is the depth z.
            const Eigen::Vector3d d((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
            const Eigen::Vector3d w = R * (d * maxDepth);
            const btVector3 to = from + btVector3(btScalar(w.x()), btScalar(w.y()), btScalar(w.z()));
            btCollisionWorld::ClosestRayResultCallback hit(from, to);
            hit.m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
            impl_->world.rayTest(from, to, hit);
            if (!hit.hasHit()) continue;
            const size_t i = size_t(v) * size_t(c.width) + size_t(u);
            const float z = float(hit.m_closestHitFraction * maxDepth);
            out.xyz[3 * i] = float(d.x()) * z;
            out.xyz[3 * i + 1] = float(d.y()) * z;
            out.xyz[3 * i + 2] = z;
            const sim::WorldShape& s = impl_->source[size_t(hit.m_collisionObject->getUserIndex())];
            for (int k = 0; k < 3; ++k)
                out.rgb[3 * i + size_t(k)] = s.shape.color[size_t(k)];
            out.labels[i] = s.label;
        }
    }
    return out;
}

sim::RenderedCloud onePlaneCloud(const sim::Camera& c, double planeZ)
{
    sim::RenderedCloud out = emptyCloud(c);
    // The plane in the camera frame: n·x = e.
    const Eigen::Isometry3d worldToCam = c.pose.inverse();
    const Eigen::Vector3f normal = (worldToCam.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
    const float e = float(normal.cast<double>().dot(worldToCam * Eigen::Vector3d(0, 0, planeZ)));
    const float ifx = float(1 / c.fx), ify = float(1 / c.fy);
    for (int v = 0; v < c.height; ++v) {
        for (int u = 0; u < c.width; ++u) {
            const Eigen::Vector3f d((float(u) - float(c.cx)) * ifx, (float(v) - float(c.cy)) * ify, 1.0f);
            const float den = normal.dot(d);
            if (std::abs(den) < 1e-9f) continue;
            const float z = e / den; // the ray's parameter is its depth, since d.z = 1
            if (!(z > 0)) continue;
            const size_t i = size_t(v) * size_t(c.width) + size_t(u);
            out.xyz[3 * i] = d.x() * z;
            out.xyz[3 * i + 1] = d.y() * z;
            out.xyz[3 * i + 2] = z;
            out.rgb[3 * i] = 150, out.rgb[3 * i + 1] = 110, out.rgb[3 * i + 2] = 70;
        }
    }
    return out;
}

} // namespace smx::bench
