#include <smx/ros2_bridge/ros_names.h>

#include <cctype>
#include <stdexcept>

namespace smx::ros2_bridge {

std::string ddsTopic(const std::string& rosTopic)
{
    auto bad = [&](const std::string& why) {
        return std::invalid_argument("'" + rosTopic + "' is not a ROS 2 topic name: " + why);
    };
    if (rosTopic.empty() || rosTopic[0] != '/') throw bad("it must start with '/' (a fully qualified name)");
    if (rosTopic.size() == 1 || rosTopic.back() == '/') throw bad("it must not end with '/'");
    bool tokenStart = true;
    for (size_t i = 1; i < rosTopic.size(); ++i) {
        const char c = rosTopic[i];
        if (c == '/') {
            if (tokenStart) throw bad("empty token ('//')");
            tokenStart = true;
            continue;
        }
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
            throw bad(std::string("character '") + c + "' (letters, digits, '_' and '/' only)");
        if (tokenStart && std::isdigit(static_cast<unsigned char>(c))) throw bad("a token starts with a digit");
        tokenStart = false;
    }
    return "rt" + rosTopic;
}

RosTime toRosTime(int64_t stampNs)
{
    RosTime t;
    int64_t sec = stampNs / 1000000000;
    int64_t ns = stampNs % 1000000000;
    if (ns < 0) ns += 1000000000, --sec;
    t.sec = int32_t(sec);
    t.nanosec = uint32_t(ns);
    return t;
}

int64_t fromRosTime(const RosTime& t) { return int64_t(t.sec) * 1000000000 + t.nanosec; }

}  // namespace smx::ros2_bridge
