// Typed samples of smx::msg::MessageType through their DDS serialization (smx::Serializer).
#include <smx/msg_yaml.h>

#include <smx/any_topic.h>
#include <smx/msg/registry.h>

#include <fmt/format.h>

namespace smx::msgyaml {

std::vector<uint8_t> serialize(const msg::MessageType& type, const void* sample)
{
    std::vector<uint8_t> cdr = Serializer(type).serialize(sample);
    if (cdr.empty()) throw CodecError(fmt::format("{}: Fast DDS did not serialize the sample", type.name));
    return cdr;
}

YAML::Node toYaml(const Schema& schema, const msg::MessageType& type, const void* sample, const DecodeOptions& o)
{
    const std::vector<uint8_t> cdr = serialize(type, sample);
    return schema.decode(type.name, cdr.data(), cdr.size(), o);
}

void fromYaml(const Schema& schema, const msg::MessageType& type, const YAML::Node& node, void* sample)
{
    const std::vector<uint8_t> cdr = schema.encode(type.name, node);
    if (!Serializer(type).deserialize(cdr.data(), cdr.size(), sample))
        throw CodecError(fmt::format("{}: Fast DDS did not deserialize the encoded message (does the IDL text match "
                                     "this build?)",
                                     type.name));
}

} // namespace smx::msgyaml
