// How every type smx registers with Fast DDS is announced in discovery.
#pragma once

#include <smx/msg/registry.h>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace smx::msg {

// Discovery carries neither the type's TypeObject nor its TypeInformation, only its name (as DDS
// before XTypes): a Fast DDS 2.9.1 participant that does not know smx's types crashes building a
// dynamic type from a received TypeObject (TypeObjectFactory::get_sequence_identifier; seen with
// fast-discovery-server), and other vendors reject Fast DDS 2.9's TypeInformation encoding (Cyclone
// DDS 0.10: "pid 75 (TYPE_INFORMATION) invalid", the endpoint dropped; tests/integration/cyclone_*.yaml).
// smx's own tools know the types from the IDL text. For every type: smx's, the zero-copy plain
// types, ROS 2's (Ros2Bridge).
template <class T>
T* withNameOnly(T* type)
{
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(false);
    return type;
}

// A type that is not smx's (no smx Header: ROS 2's messages of idl/ros2/) as a MessageType with only
// what smx::dds::Participant uses: its DDS name and its serializer.
template <class PubSub>
MessageType foreignType()
{
    MessageType t{};
    t.name = PubSub().getName();
    t.makeTopicType = []() -> eprosima::fastdds::dds::TopicDataType* { return withNameOnly(new PubSub()); };
    return t;
}

}  // namespace smx::msg
