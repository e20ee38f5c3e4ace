// Only for the generated registry: builds a MessageType for a generated type.
#pragma once

#include <smx/msg/registry.h>
#include <smx/msg/summary.h>
#include <smx/msg/type_support.h>
#include <smx/msg/validate.h>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace smx::msg {

// The generated deserialize() catches only Fast CDR's NotEnoughMemoryException; any other (a bool
// byte that is not 0 or 1: BadParamException) would escape into the reader's take() and end the
// process. A sample that does not deserialize is refused instead (found by tests/fuzz/fuzz_validate).
template <class PubSub>
class GuardedPubSub : public PubSub
{
  public:
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override
    {
        try {
            return PubSub::deserialize(payload, data);
        } catch (const eprosima::fastcdr::exception::Exception&) {
            return false;
        }
    }
};

template <class T, class PubSub>
MessageType makeMessageType(const char* name)
{
    MessageType t;
    t.name = name;
    t.makeTopicType = []() -> eprosima::fastdds::dds::TopicDataType* {
        return withNameOnly(new GuardedPubSub<PubSub>());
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
