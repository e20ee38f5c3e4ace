#include <smx/msg/registry.h>

#include <chrono>

namespace smx::msg {

const MessageType* findType(const std::string& name)
{
    for (const MessageType* t : allTypes()) {
        if (t->name == name || t->name == "smx::msg::" + name) return t;
    }
    return nullptr;
}

std::vector<std::string> typeNames()
{
    std::vector<std::string> names;
    for (const MessageType* t : allTypes()) names.push_back(t->name);
    return names;
}

int64_t nowNs()
{
    using namespace std::chrono;
    return duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count();
}

}  // namespace smx::msg
