// Fuzz target: what an input port does with bytes from the network. The first byte picks a message
// type; the rest is its CDR sample (encapsulation first), deserialized by the type's generated
// TopicDataType as Fast DDS would, then validated (smx/msg/validate.h) and, when valid, summarized
// in full (what `smx topic echo` prints). Nothing may crash, hang or read out of bounds.
#include <smx/msg/registry.h>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    using smx::msg::MessageType;
    static const std::vector<const MessageType*>& types = smx::msg::allTypes();
    static std::vector<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>> topicTypes = [] {
        std::vector<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>> out;
        for (const MessageType* t : types) out.emplace_back(t->makeTopicType());
        return out;
    }();
    if (size < 1) return 0;
    const size_t index = data[0] % types.size();
    const MessageType& type = *types[index];
    eprosima::fastrtps::rtps::SerializedPayload_t payload(uint32_t(size - 1));
    if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
    payload.length = uint32_t(size - 1);
    void* sample = type.create();
    if (topicTypes[index]->deserialize(&payload, sample)) {
        const smx::msg::Problem p = type.validate(sample);
        if (p.ok()) {
            (void)type.summary(sample, true);
            (void)type.header(sample);
        } else if (p.detail.empty()) {
            __builtin_trap();  // every problem says what is wrong
        }
    }
    type.destroy(sample);
    return 0;
}
