// The control protocol: Control requests on smx/control, answered on smx/control/reply by the one
// server whose target they name (a host: its components and "host/<process>"; an agent:
// "agent/<name>"). A request is (header.source, header.seq); clients send it again until answered,
// servers carry it out once and answer every repeat alike. Commands are the servers' (host.cpp:
// set, swap, drain; smx agent: start, stop, list).
#pragma once

#include <smx/any_topic.h>

#include <smx/msg/types.h>

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>

namespace smx {

// A request writer and a reply reader that stay, for a program that sends many requests (smx run to
// its agents): no new endpoints to discover per request, which across a slow or lossy link can take
// longer than the request's timeout. One request at a time.
class ControlClient
{
  public:
    explicit ControlClient(Client& client);
    explicit ControlClient(dds::Participant& participant);
    ~ControlClient();
    ControlClient(const ControlClient&) = delete;
    ControlClient& operator=(const ControlClient&) = delete;
    // Sends `request` (its header source and seq are filled in) again every 0.3 s until a server
    // answers or `timeoutS` passes; nullopt when none did.
    std::optional<msg::ControlReply> request(msg::Control request, double timeoutS);

  private:
    void onReply(const msg::ControlReply& r);

    std::string source_;
    std::mutex mutex_;
    std::condition_variable cv_;
    uint64_t waitingSeq_ = 0;
    std::optional<msg::ControlReply> reply_;
    std::mutex requestMutex_;
    std::unique_ptr<Writer<msg::Control>> writer_;
    std::unique_ptr<Reader<msg::ControlReply>> reader_;  // last: its callback uses the above
};

// One request with endpoints of its own (ControlClient::request).
std::optional<msg::ControlReply> controlRequest(Client& client, msg::Control request, double timeoutS);

// Answers the requests for one server. `handle` is called on a DDS thread, once per request: it fills
// the reply (ok, message, values) and returns false when the request is not for this server (no
// answer). The server fills in the reply's target, request_source, request_seq and header (source
// `source`). Requests for which `longRunning` holds (a host's drain, which waits for
// acknowledgements that arrive on the thread that delivers requests) are handled on a thread of
// their own, one at a time, and answered from there; repeats meanwhile are not answered.
class ControlServer
{
  public:
    using Handler = std::function<bool(const msg::Control&, msg::ControlReply&)>;
    ControlServer(Client& client, std::string source, Handler handle,
                  std::function<bool(const msg::Control&)> longRunning = {});
    ControlServer(dds::Participant& participant, std::string source, Handler handle,
                  std::function<bool(const msg::Control&)> longRunning = {});
    ~ControlServer();
    ControlServer(const ControlServer&) = delete;
    ControlServer& operator=(const ControlServer&) = delete;
    // After this no request is handled and nothing is written (waits for a request being handled).
    void stop();

  private:
    using Id = std::pair<std::string, uint64_t>;
    void onRequest(const msg::Control& c);
    void answer(const Id& id, const msg::Control& c, msg::ControlReply reply);  // with mutex_ held

    std::string source_;
    Handler handle_;
    std::function<bool(const msg::Control&)> longRunning_;
    std::mutex mutex_;
    bool stopped_ = false;
    uint64_t replySeq_ = 0;
    std::map<Id, msg::ControlReply> handled_;  // answers by request
    std::set<Id> running_;                      // long-running requests under way
    std::thread longThread_;
    std::unique_ptr<Writer<msg::ControlReply>> replies_;
    std::unique_ptr<Reader<msg::Control>> requests_;  // last: its callback uses the above
};

}  // namespace smx
