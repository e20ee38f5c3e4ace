// The registry of smx message types: every topic type generated from idl/*.idl, by name.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace smx::msg {
namespace base {
class Header;
}
using Header = base::Header;

// A sample that breaks its type's invariants (idl/include/smx/msg/validate.h): `kind` names the rule
// broken (counted per kind, e.g. "xyz size"), `detail` the values that break it. Empty kind: valid.
struct Problem
{
    std::string kind;
    std::string detail;
    bool ok() const { return kind.empty(); }
};

// What the framework and the tools need to handle a message type without knowing it statically.
struct MessageType
{
    std::string name;  // the DDS type name, e.g. "smx::msg::PointCloud"
    eprosima::fastdds::dds::TopicDataType* (*makeTopicType)();
    void* (*create)();
    void (*destroy)(void*);
    const Header& (*header)(const void*);
    Header& (*mutableHeader)(void*);
    std::string (*summary)(const void*, bool full);
    Problem (*validate)(const void*);
};

// Declared here, defined for each message type in the generated smx/msg/types.h registry.
template <class T>
const MessageType& typeOf();

const std::vector<const MessageType*>& allTypes();
// nullptr when no smx type has that name (short names such as "PointCloud" are accepted too).
const MessageType* findType(const std::string& name);
std::vector<std::string> typeNames();

// Registers the TypeObjects of all types with Fast DDS, so that other DDS tools can discover them.
void registerTypeObjects();

// Current wall-clock time in ns since the Unix epoch, the unit of Header::stamp_ns.
int64_t nowNs();

}  // namespace smx::msg
