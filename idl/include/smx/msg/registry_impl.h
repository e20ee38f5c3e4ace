// Only for the generated registry: builds a MessageType for a generated type.
#pragma once

#include <smx/msg/registry.h>
#include <smx/msg/summary.h>
#include <smx/msg/validate.h>

namespace smx::msg {

template <class T, class PubSub>
MessageType makeMessageType(const char* name)
{
    MessageType t;
    t.name = name;
    t.makeTopicType = []() -> eprosima::fastdds::dds::TopicDataType* {
        auto* type = new PubSub();
        type->auto_fill_type_object(true);
        type->auto_fill_type_information(true);
        return type;
    };
    t.create = []() -> void* { return new T(); };
    t.destroy = [](void* p) { delete static_cast<T*>(p); };
    t.header = [](const void* p) -> const Header& { return static_cast<const T*>(p)->header(); };
    t.mutableHeader = [](void* p) -> Header& { return static_cast<T*>(p)->header(); };
    t.summary = [](const void* p, bool full) { return summarize(*static_cast<const T*>(p), full); };
    t.validate = [](const void* p) { return validate(*static_cast<const T*>(p)); };
    return t;
}

}  // namespace smx::msg
