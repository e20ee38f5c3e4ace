// Writes an MCAP file of smx messages as `smx record --no-foxglove` does (schema: the smx IDL,
// omgidl; channels with smx_type; messages as CDR), one channel per view type and a Payload channel
// without a view: for `smx convert --foxglove` and the check with Foxglove's own decoders.
//   smx_foxglove_sample out.mcap
#include "samples.h"

#include <smx/idl_text.h>
#include <smx/mcap.h>

#include <iostream>
#include <map>

using namespace smx;
using namespace smx::foxglove::testing;

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::cerr << "usage: smx_foxglove_sample out.mcap\n";
        return 2;
    }
    try {
        mcap::Writer w(argv[1]);
        std::map<std::string, uint16_t> schemas;
        auto channel = [&](const std::string& topic, const std::string& type) {
            auto s = schemas.find(type);
            if (s == schemas.end()) s = schemas.emplace(type, w.addSchema(type, "omgidl", msg::kIdlText)).first;
            return w.addChannel(s->second, topic, "cdr", {{"smx_type", type}});
        };
        const uint16_t points = channel("/camera/points", "smx::msg::PointCloud");
        const uint16_t vga = channel("/camera/vga", "smx::msg::PointCloud");
        const uint16_t truth = channel("/camera/truth", "smx::msg::LabeledPointCloud");
        const uint16_t img = channel("/camera/image", "smx::msg::Image");
        const uint16_t hand = channel("/robot/hand", "smx::msg::HandPose");
        const uint16_t object = channel("/scene/object", "smx::msg::ObjectPose");
        const uint16_t payload = channel("/examples/ticks", "smx::msg::Payload");
        auto put = [&](uint16_t c, uint64_t seq, const std::vector<uint8_t>& cdr) {
            w.write(c, uint32_t(seq), uint64_t(kStampNs) + 1000 * seq, uint64_t(kStampNs + int64_t(seq)), cdr.data(),
                    cdr.size());
        };
        for (uint64_t seq = 1; seq <= 3; ++seq) {
            put(points, seq, cdrOf(cloud(seq, 8, 4)));
            put(truth, seq, cdrOf(labeledCloud(seq, 16, 8)));
            put(img, seq, cdrOf(image(seq)));
            put(hand, seq, cdrOf(handPose(seq)));
            put(object, seq, cdrOf(objectPose(seq)));
            msg::Payload p;
            setHeader(p, seq, "");
            p.data(std::vector<uint8_t>(64, uint8_t(seq)));
            put(payload, seq, cdrOf(p));
        }
        put(vga, 1, cdrOf(cloud(1, 640, 480)));
        w.close();
    } catch (const std::exception& e) {
        std::cerr << "smx_foxglove_sample: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
