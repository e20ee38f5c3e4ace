// The HTTP API of `smx dashboard` without its DDS side: every request is checked here (method, path,
// percent-encoding, query values, topic names, the control body and token) and answered with a 4xx
// naming what is wrong; only a well-formed request reaches the Backend (DDS, smx_view, the file
// system). RawServer runs one connection's bytes through httplib's own request parsing with no
// socket, so that tests/fuzz/fuzz_dashboard.cpp feeds it what a network peer could send.
#pragma once

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace smx::cli::dashboard {

using json = nlohmann::json;

// A picture of a topic: 200 with a PNG, 202 not drawn yet, else an error status and the reason.
struct Picture
{
    int status = 200;
    std::string body;
};

using KeyValues = std::vector<std::pair<std::string, std::string>>;

// A swap or set, authorized and checked, for the host that runs `target`.
struct ControlRequest
{
    std::string target, command;
    KeyValues args;
    std::string what; // for the log: "set relay rate=2 from 127.0.0.1"
};

struct ControlAnswer
{
    bool answered = false; // false: no host running the target answered in time
    bool ok = false;
    std::string message;
    KeyValues values;
};

// What the API asks of the running dashboard. Called only with checked arguments.
class Backend
{
  public:
    virtual ~Backend() = default;
    virtual json status() = 0;
    virtual json logs() = 0;
    virtual json sec() = 0;
    // Starts the server-sent event stream on `res` (or answers why not).
    virtual void events(httplib::Response& res) = 0;
    // `topic` is a valid topic name, `what` one of auto, colour, labels, depth.
    virtual Picture picture(const std::string& topic, const std::string& what) = 0;
    virtual ControlAnswer control(const ControlRequest& request) = 0;
    // On stdout and on smx/monitor/log (level as spdlog's: 2 info, 3 warning, 4 error).
    virtual void logAction(int level, const std::string& message) = 0;
};

struct ApiOptions
{
    bool allowControl = false;
    std::string token;  // with allowControl: the bearer token of /api/control
    std::string report; // an evaluator's output_dir ("": none)
    double controlTimeout = 30.0;
};

// Largest request body accepted (a control request is a few hundred bytes).
constexpr size_t kMaxBody = 64 * 1024;

class Api
{
  public:
    Api(Backend& backend, ApiOptions options);

    // Routes `svr`'s requests to handle() and names the reason of every error httplib finds itself
    // (a request line or header it cannot parse, a body too large, ...).
    void install(httplib::Server& svr);

    // Answers one parsed request. Never throws: an exception becomes a 500 naming it (a bug).
    void handle(const httplib::Request& req, httplib::Response& res);

  private:
    void dispatch(const httplib::Request& req, httplib::Response& res);
    void control(const httplib::Request& req, httplib::Response& res);
    void report(httplib::Response& res);
    void reportPicture(const std::string& name, httplib::Response& res);

    Backend& backend_;
    ApiOptions o_;
};

// `j` as JSON text; strings that are not UTF-8 are replaced, never thrown on (json::dump throws).
std::string dumpJson(const json& j);

// Sets `res` to `status` with `body` as JSON; text that is not UTF-8 (a client's bytes echoed in a
// message) is replaced, never thrown on.
void reply(httplib::Response& res, int status, const json& body);

// Empty when `topic` is a topic name (as in a scenario: '/' then letters, digits and '_' in tokens
// separated by single '/'), else what is wrong with it.
std::string topicProblem(const std::string& topic);

// Strict percent-decoding (RFC 3986; '+' is a space in a query): false, with `error` naming the
// offset and the bytes, for a '%' not followed by two hex digits.
bool percentDecode(const std::string& in, bool plusIsSpace, std::string& out, std::string& error);

// `text` with control characters and bytes that are not printable ASCII as \xHH, at most `max` bytes
// of it: how a client's bytes are shown in a message.
std::string printable(const std::string& text, size_t max = 200);

// One connection's bytes through httplib's request parsing and the Api, without a socket.
class RawServer : private httplib::Server
{
  public:
    explicit RawServer(Api& api);
    struct Result
    {
        std::string bytes;         // everything written back
        std::vector<int> statuses; // of each response, as logged by httplib after writing it
    };
    // At most `maxRequests` requests of a keep-alive connection (pipelined in `input`).
    Result handle(const std::string& input, int maxRequests = 8);

  private:
    std::vector<int>* statuses_ = nullptr;
};

} // namespace smx::cli::dashboard
