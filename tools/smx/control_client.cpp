// `smx component set` and `smx swap`: see control_client.h.
#include "control_client.h"

#include "common.h"

#include <fmt/format.h>

#include <iostream>

namespace smx::cli {

msg::Control makeControl(const std::string& target, const std::string& command)
{
    msg::Control c;
    c.target(target);
    c.command(command);
    return c;
}

void addArgument(msg::Control& request, const std::string& key, const std::string& value)
{
    msg::KeyValue kv;
    kv.key(key);
    kv.value(value);
    request.args().push_back(kv);
}

int runControlCommand(const std::string& command, msg::Control request, std::optional<int> domain, double timeoutS,
                      const std::string& okPrefix, int refusedExit)
{
    const int d = dds::resolveDomain(domain, std::nullopt);
    Client client(d);
    const std::string target = request.target();
    const std::optional<msg::ControlReply> reply = controlRequest(client, std::move(request), timeoutS);
    if (!reply) {
        std::cerr << fmt::format("smx {}: no host running '{}' answered within {:.1f} s on domain {} "
                                 "(`smx monitor --domain {}` lists what runs)\n",
                                 command, target, timeoutS, d, d);
        return kFailure;
    }
    if (!reply->ok()) {
        std::cerr << fmt::format("smx {}: {}: {}\n", command, target, reply->message());
        return refusedExit;
    }
    std::cout << fmt::format("{}: {}{}\n", target, okPrefix, reply->message());
    return kOk;
}

}  // namespace smx::cli
