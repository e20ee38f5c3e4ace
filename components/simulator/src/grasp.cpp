#include <smx/simulator/grasp.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace smx::simulator {

namespace {

std::string partName(int part)
{
    return part < 0 ? std::string("palm") : part == 0 ? std::string("thumb") : fmt::format("finger {}", part);
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s)
{
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
    T.linear() = qa.slerp(s, qb).toRotationMatrix();
    T.translation() = (1 - s) * a.translation() + s * b.translation();
    return T;
}

} // namespace

GraspRunner::GraspRunner(World& world, double rotationRadius) : world_(world), rotationRadius_(rotationRadius) {}

double GraspRunner::segmentDuration(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double speed) const
{
    const double distance = (b.translation() - a.translation()).norm();
    const double angle = Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
    return std::max(distance, angle * rotationRadius_) / speed;
}

std::vector<GraspReport> GraspRunner::start(const GraspRequest& request)
{
    std::vector<GraspReport> reports;
    if (grasp_) {
        reports.push_back(finish(*grasp_, false));
        reports.back().message = fmt::format("interrupted by command {}; {}", request.seq, reports.back().message);
        grasp_.reset();
    }
    if (!(request.speed > 0)) {
        GraspReport stop;
        stop.seq = request.seq;
        stop.interrupted = true;
        const Eigen::Vector3d p = world_.handPose().position;
        stop.message = world_.hasHand() ? fmt::format("stopped at ({:.3f}, {:.3f}, {:.3f})", p.x(), p.y(), p.z())
                                        : std::string("stopped (no hand yet)");
        reports.push_back(stop);
        return reports;
    }
    Running r;
    r.request = request;
    r.started = world_.time();
    const Eigen::Isometry3d pre = request.pregrasp.isometry(), grasp = request.grasp.isometry();
    if (world_.hasHand()) {
        const Eigen::Isometry3d now = world_.handPose().isometry();
        r.path.push_back({now, pre, segmentDuration(now, pre, request.speed)});
    } else {
        world_.placeHand(request.pregrasp);
    }
    r.path.push_back({pre, grasp, segmentDuration(pre, grasp, request.speed)});
    world_.takeHandTouches(); // touches before this request are not its own
    grasp_ = std::move(r);
    return reports;
}

void GraspRunner::moveObject(const ObjectMotion& motion)
{
    Moving m;
    m.motion = motion;
    m.start = world_.pose(motion.object); // throws for an unknown id
    motions_.erase(std::remove_if(motions_.begin(), motions_.end(),
                                  [&](const Moving& o) { return o.motion.object == motion.object; }),
                   motions_.end());
    world_.setKinematic(motion.object, true);
    motions_.push_back(m);
}

std::vector<GraspReport> GraspRunner::advance(double seconds)
{
    std::vector<GraspReport> done;
    const int steps = std::max(0, static_cast<int>(std::lround(seconds / world_.options().timeStep)));
    for (int i = 0; i < steps; ++i)
        stepOnce(done);
    return done;
}

std::vector<GraspReport> GraspRunner::runToEnd(double limit)
{
    std::vector<GraspReport> done;
    const double end = world_.time() + limit;
    while (active() && world_.time() < end)
        stepOnce(done);
    if (world_.time() < end) world_.settle(end - world_.time());
    return done;
}

void GraspRunner::stepOnce(std::vector<GraspReport>& done)
{
    const double dt = world_.options().timeStep;
    bool reached = false;
    if (grasp_) {
        Running& r = *grasp_;
        r.t += dt;
        while (r.segment < r.path.size() && r.t >= r.path[r.segment].duration) {
            r.t -= r.path[r.segment].duration;
            ++r.segment;
        }
        if (r.segment >= r.path.size()) {
            world_.placeHand(Pose::fromIsometry(r.path.back().to));
            reached = true;
        } else {
            const Segment& s = r.path[r.segment];
            world_.placeHand(Pose::fromIsometry(interpolate(s.from, s.to, r.t / s.duration)));
        }
    }
    for (Moving& m : motions_) {
        m.t += dt;
        const double s = m.motion.duration > dt ? std::min(1.0, m.t / m.motion.duration) : 1.0;
        Pose p = m.start;
        p.position += s * m.motion.displacement;
        world_.setObjectPose(m.motion.object, p);
    }
    world_.step();
    const std::vector<HandTouch> touches = world_.takeHandTouches();
    if (grasp_) {
        for (const HandTouch& t : touches) {
            auto& first = grasp_->firstTouches;
            if (std::none_of(first.begin(), first.end(),
                             [&](const HandTouch& f) { return f.object == t.object && f.part == t.part; }))
                first.push_back(t);
        }
    }
    for (auto it = motions_.begin(); it != motions_.end();) {
        const double s = it->motion.duration > dt ? it->t / it->motion.duration : 1.0;
        if (s >= 1.0 - 1e-9) {
            world_.setKinematic(it->motion.object, false);
            it = motions_.erase(it);
        } else {
            ++it;
        }
    }
    if (reached) {
        done.push_back(finish(*grasp_, true));
        grasp_.reset();
    }
}

GraspReport GraspRunner::finish(Running& r, bool reached)
{
    GraspReport g;
    g.seq = r.request.seq;
    g.reached = reached;
    g.interrupted = !reached;
    g.firstTouches = r.firstTouches;
    g.duration = world_.time() - r.started;
    const Eigen::Isometry3d palm = world_.handPose().isometry();
    if (reached) {
        for (const Object& o : world_.scene().objects)
            if (world_.handGeometry().holds(palm, world_.centreOfMass(o.id))) g.held.push_back(o.id);
        g.success = !g.held.empty();
    }
    std::string held, touched;
    for (uint32_t id : g.held)
        held += (held.empty() ? "" : ", ") + std::to_string(id);
    for (const HandTouch& t : g.firstTouches)
        touched += fmt::format("{}object {} by the {} at {:.2f} s", touched.empty() ? "" : ", ", t.object,
                               partName(t.part), t.time - r.started);
    if (reached)
        g.message = g.success ? fmt::format("grasp pose reached, object(s) {} between thumb and fingers", held)
                              : std::string("grasp pose reached, no object between thumb and fingers");
    else
        g.message = fmt::format("stopped before the grasp pose after {:.2f} s", g.duration);
    g.message += touched.empty() ? std::string("; touched nothing") : "; touched " + touched;
    // Where the nearest object's centre of mass is in the hand frame (the success test's numbers).
    double nearest = std::numeric_limits<double>::infinity();
    std::string where;
    for (const Object& o : world_.scene().objects) {
        const Eigen::Vector3d c = palm.inverse() * world_.centreOfMass(o.id);
        if (c.norm() < nearest)
            nearest = c.norm(), where = fmt::format("; object {} at ({:.3f}, {:.3f}, {:.3f}) m in the hand frame", o.id,
                                                    c.x(), c.y(), c.z());
    }
    g.message += where;
    return g;
}

} // namespace smx::simulator
