// Baselines of the render benchmark, next to smx::simulator::Renderer::render:
//  - BulletRayCaster: the same shapes in a Bullet collision world, one btCollisionWorld::rayTest per
//    pixel: what ray casting through the physics engine, instead of the analytic renderer, costs.
//  - onePlaneCloud: a ray per pixel against one plane (the table top), the output arrays written:
//    the floor any VGA ray-cast cloud of this layout costs.
// Neither adds sensor noise or shading.
#pragma once

#include <smx/simulator/renderer.h>

#include <memory>
#include <vector>

namespace smx::bench {

class BulletRayCaster
{
  public:
    // Builds the collision world once (as the simulator's physics world would already exist).
    explicit BulletRayCaster(const std::vector<simulator::WorldShape>& shapes);
    ~BulletRayCaster();
    BulletRayCaster(const BulletRayCaster&) = delete;
    BulletRayCaster& operator=(const BulletRayCaster&) = delete;

    // One closest-hit ray test per pixel, from the camera centre to depth `maxDepth`.
    simulator::RenderedCloud cast(const simulator::Camera& camera, double maxDepth = 4.0) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The world plane z = `planeZ` seen by `camera`, every pixel a ray, label 0, one colour.
simulator::RenderedCloud onePlaneCloud(const simulator::Camera& camera, double planeZ = 0.0);

} // namespace smx::bench
