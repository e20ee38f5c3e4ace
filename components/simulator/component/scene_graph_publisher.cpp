#include "scene_graph_publisher.h"

#include <algorithm>
#include <vector>

namespace smx::simulator {

void SceneGraphPublisher::describe(ManifestBuilder& m)
{
    m.output<msg::SceneGraph>("scene_graph")
        .qos("smx_writer_deep")
        .description("ground-truth scene graphs of each push (SEC section 3.3): the objects and the pusher, the "
                     "pairs in contact (Bullet), at rest before, along the push, at rest after (last); one "
                     "recording per push");
}

SceneGraphPublisher::SceneGraphPublisher(PartHost& host, const World& world)
    : world_(world), out_(host.output<msg::SceneGraph>("scene_graph"))
{}

void SceneGraphPublisher::publish(uint64_t recording, const ContactPairs& before, const PushOutcome& o)
{
    std::vector<uint32_t> objects;
    for (const auto& [id, pose] : world_.poses())
        objects.push_back(id);
    uint64_t frame = 0;
    const auto send = [&](const ContactPairs& touching, bool pusher, bool last) {
        msg::SceneGraph g;
        g.header().frame_id("world");
        g.recording(recording);
        g.frame(frame++);
        std::vector<uint32_t> segments = objects;
        if (pusher) segments.push_back(kPusherLabel);
        std::sort(segments.begin(), segments.end());
        g.segments(segments);
        for (const auto& [a, b] : touching) {
            g.touch_a().push_back(a);
            g.touch_b().push_back(b);
        }
        g.last(last);
        out_.publish(g);
    };
    send(before, false, false);
    for (const ContactPairs& c : o.contacts)
        send(c, true, false);
    send(world_.contacts(), false, true);
}

} // namespace smx::simulator
