// Typed samples of smx::msg::MessageType through their own Fast DDS serialization.
#include <smx/msg_yaml.h>

#include <smx/msg/registry.h>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <fmt/format.h>

#include <cstring>

namespace smx::msgyaml {

namespace {

std::unique_ptr<eprosima::fastdds::dds::TopicDataType> topicType(const msg::MessageType& type)
{
    return std::unique_ptr<eprosima::fastdds::dds::TopicDataType>(type.makeTopicType());
}

} // namespace

std::vector<uint8_t> serialize(const msg::MessageType& type, const void* sample)
{
    auto t = topicType(type);
    void* data = const_cast<void*>(sample); // TopicDataType's interface; serialize only reads it
    eprosima::fastrtps::rtps::SerializedPayload_t payload(t->getSerializedSizeProvider(data)());
    if (!t->serialize(data, &payload))
        throw CodecError(fmt::format("{}: Fast DDS did not serialize the sample", type.name));
    return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

YAML::Node toYaml(const Schema& schema, const msg::MessageType& type, const void* sample, const DecodeOptions& o)
{
    const std::vector<uint8_t> cdr = serialize(type, sample);
    return schema.decode(type.name, cdr.data(), cdr.size(), o);
}

void fromYaml(const Schema& schema, const msg::MessageType& type, const YAML::Node& node, void* sample)
{
    const std::vector<uint8_t> cdr = schema.encode(type.name, node);
    auto t = topicType(type);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(uint32_t(cdr.size()));
    std::memcpy(payload.data, cdr.data(), cdr.size());
    payload.length = uint32_t(cdr.size());
    if (!t->deserialize(&payload, sample))
        throw CodecError(fmt::format("{}: Fast DDS did not deserialize the encoded message (does the IDL text match "
                                     "this build?)",
                                     type.name));
}

} // namespace smx::msgyaml
