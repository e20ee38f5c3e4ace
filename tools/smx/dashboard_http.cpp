// The HTTP API of `smx dashboard` (dashboard_http.h): checks, routing and answers, no DDS.
#include "dashboard_http.h"

#include "dashboard_assets.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

namespace smx::cli::dashboard {
namespace {

// A request that is wrong in a way the client can fix: answered with `status` and the message.
struct BadRequest : std::runtime_error
{
    BadRequest(int s, const std::string& what) : std::runtime_error(what), status(s) {}
    int status;
};

// The API: each path and the method it takes (GET also answers HEAD).
const std::map<std::string, std::string>& routes()
{
    static const std::map<std::string, std::string> r = {{"/", "GET"},
                                                         {"/app.js", "GET"},
                                                         {"/style.css", "GET"},
                                                         {"/api/status", "GET"},
                                                         {"/api/logs", "GET"},
                                                         {"/api/events", "GET"},
                                                         {"/api/sec", "GET"},
                                                         {"/api/picture", "GET"},
                                                         {"/api/report", "GET"},
                                                         {"/api/report/picture", "GET"},
                                                         {"/api/control", "POST"}};
    return r;
}

std::string apiPaths()
{
    std::string s;
    for (const auto& [path, method] : routes())
        s += (s.empty() ? "" : ", ") + method + " " + path;
    return s;
}

int hexValue(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// The query's parameters, strictly decoded; a parameter given twice is refused (which one counts
// would be a guess). Parameters the API does not know are ignored (the page adds t=<ms> against caches).
std::map<std::string, std::string> parseQuery(const std::string& query)
{
    std::map<std::string, std::string> params;
    size_t start = 0;
    while (start <= query.size()) {
        size_t end = query.find('&', start);
        if (end == std::string::npos) end = query.size();
        const std::string pair = query.substr(start, end - start);
        start = end + 1;
        if (pair.empty()) continue;
        const size_t eq = pair.find('=');
        std::string key, value, error;
        if (!percentDecode(pair.substr(0, eq), true, key, error))
            throw BadRequest(400, "query: parameter name: " + error);
        if (eq != std::string::npos && !percentDecode(pair.substr(eq + 1), true, value, error))
            throw BadRequest(400, "query: " + printable(key, 40) + ": " + error);
        if (!params.emplace(key, value).second)
            throw BadRequest(400, "query: " + printable(key, 40) + ": given more than once");
    }
    return params;
}

std::string param(const std::map<std::string, std::string>& params, const std::string& key,
                  const std::string& otherwise)
{
    auto it = params.find(key);
    return it == params.end() ? otherwise : it->second;
}

// What httplib found wrong before any handler ran (the body it leaves empty).
std::string httplibError(const httplib::Request& req, int status)
{
    static const std::set<std::string> methods = {"GET",     "HEAD",    "POST",  "PUT",  "DELETE",
                                                  "CONNECT", "OPTIONS", "TRACE", "PATCH"};
    switch (status) {
    case 400:
        if (!methods.count(req.method))
            return fmt::format("request line: method '{}' is not an HTTP method (expected e.g. 'GET /api/status "
                               "HTTP/1.1')",
                               printable(req.method, 40));
        if (req.version != "HTTP/1.1" && req.version != "HTTP/1.0")
            return fmt::format("request line: version '{}': expected HTTP/1.1 or HTTP/1.0", printable(req.version, 40));
        return "malformed request: a header (expected 'Name: value' on one line of at most 8192 bytes) or the body "
               "(as its Content-Length or Transfer-Encoding says) could not be read";
    case 413:
        return fmt::format("request body larger than {} bytes", kMaxBody);
    case 414:
        return "request line longer than 8192 bytes";
    case 416:
        return fmt::format("Range: '{}' is not a byte range of this answer",
                           printable(req.get_header_value("Range"), 80));
    case 417:
        return fmt::format("Expect: '{}': only 100-continue is known", printable(req.get_header_value("Expect"), 80));
    case 404:
        return fmt::format("no such path '{}'; the API: {}", printable(req.path), apiPaths());
    default:
        return fmt::format("{} {}: error {}", printable(req.method, 40), printable(req.path), status);
    }
}

// 128-bit tokens compared in constant time in the length of the secret.
bool sameToken(const std::string& a, const std::string& b)
{
    if (a.size() != b.size()) return false;
    unsigned char d = 0;
    for (size_t i = 0; i < a.size(); ++i)
        d |= static_cast<unsigned char>(a[i] ^ b[i]);
    return d == 0;
}

std::string stringMember(const json& body, const char* key)
{
    if (!body.contains(key)) return "";
    if (!body[key].is_string()) throw BadRequest(400, fmt::format("request body: {}: expected a string", key));
    return body[key].get<std::string>();
}

std::string dump(const json& j)
{
    return dumpJson(j);
}

} // namespace

std::string dumpJson(const json& j)
{
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

void reply(httplib::Response& res, int status, const json& body)
{
    res.status = status;
    res.set_content(dump(body), "application/json");
}

std::string topicProblem(const std::string& topic)
{
    constexpr size_t kMaxTopic = 256;
    const std::string shown = "'" + printable(topic, 80) + "'";
    if (topic.empty()) return "missing: expected a topic name, e.g. ?topic=/perception/lccp/labels";
    if (topic.size() > kMaxTopic) return fmt::format("{} is longer than {} characters", shown, kMaxTopic);
    if (topic[0] != '/') return shown + " must start with '/'";
    for (char c : topic)
        if (!(std::isalnum(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) < 128) && c != '_' &&
            c != '/')
            return shown + " may only contain letters, digits, '_' and '/'";
    if (topic.find("//") != std::string::npos) return shown + " contains '//'";
    if (topic.size() == 1 || topic.back() == '/') return shown + " must not end with '/'";
    return "";
}

bool percentDecode(const std::string& in, bool plusIsSpace, std::string& out, std::string& error)
{
    out.clear();
    out.reserve(in.size());
    for (size_t i = 0; i < in.size(); ++i) {
        const char c = in[i];
        if (c == '%') {
            const int hi = i + 1 < in.size() ? hexValue(in[i + 1]) : -1;
            const int lo = i + 2 < in.size() ? hexValue(in[i + 2]) : -1;
            if (hi < 0 || lo < 0) {
                error = fmt::format("'{}' at offset {} is not percent-encoding (expected '%' and two hex digits)",
                                    printable(in.substr(i, 3), 3), i);
                return false;
            }
            out += static_cast<char>(hi * 16 + lo);
            i += 2;
        } else {
            out += plusIsSpace && c == '+' ? ' ' : c;
        }
    }
    return true;
}

std::string printable(const std::string& text, size_t max)
{
    std::string out;
    for (size_t i = 0; i < text.size() && i < max; ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f && c != '\\')
            out += char(c);
        else
            out += fmt::format("\\x{:02x}", c);
    }
    if (text.size() > max) out += fmt::format("... ({} bytes)", text.size());
    return out;
}

Api::Api(Backend& backend, ApiOptions options) : backend_(backend), o_(std::move(options)) {}

void Api::install(httplib::Server& svr)
{
    svr.set_payload_max_length(kMaxBody);
    // Every request but the control POST is answered before httplib reads a body (none is taken).
    svr.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
        if (req.method == "POST" && req.path == "/api/control") return httplib::Server::HandlerResponse::Unhandled;
        handle(req, res);
        return httplib::Server::HandlerResponse::Handled;
    });
    svr.Post("/api/control", [this](const httplib::Request& req, httplib::Response& res) { handle(req, res); });
    svr.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
        if (res.body.empty()) reply(res, res.status, {{"error", httplibError(req, res.status)}});
    });
}

void Api::handle(const httplib::Request& req, httplib::Response& res)
{
    try {
        dispatch(req, res);
    } catch (const BadRequest& e) {
        reply(res, e.status, {{"error", e.what()}});
    } catch (const std::exception& e) {
        // A bug: the fuzz target (tests/fuzz/fuzz_dashboard.cpp) fails on it.
        reply(res, 500,
              {{"error",
                fmt::format("{} {}: internal error: {}", printable(req.method, 40), printable(req.path), e.what())}});
    }
}

void Api::dispatch(const httplib::Request& req, httplib::Response& res)
{
    // The target as sent (origin form: path[?query]), decoded here strictly rather than leniently.
    const std::string& target = req.target;
    const size_t q = target.find('?');
    std::string path, error;
    if (!percentDecode(target.substr(0, q), false, path, error)) throw BadRequest(400, "path: " + error);
    const auto params = parseQuery(q == std::string::npos ? "" : target.substr(q + 1));
    auto route = routes().find(path);
    if (route == routes().end())
        throw BadRequest(404, fmt::format("no such path '{}'; the API: {}", printable(path), apiPaths()));
    const bool head = req.method == "HEAD";
    if (req.method != route->second && !(head && route->second == "GET")) {
        res.set_header("Allow", route->second == "GET" ? "GET, HEAD" : route->second);
        throw BadRequest(405, fmt::format("method '{}': {} takes {}", printable(req.method, 40), path, route->second));
    }

    if (path == "/") return res.set_content(kDashboardIndexHtml, "text/html; charset=utf-8");
    if (path == "/app.js") return res.set_content(kDashboardAppJs, "text/javascript; charset=utf-8");
    if (path == "/style.css") return res.set_content(kDashboardStyleCss, "text/css; charset=utf-8");
    if (path == "/api/status") return res.set_content(dump(backend_.status()), "application/json");
    if (path == "/api/logs") return res.set_content(dump(backend_.logs()), "application/json");
    if (path == "/api/sec") return res.set_content(dump(backend_.sec()), "application/json");
    if (path == "/api/events") {
        if (head) return res.set_content("", "text/event-stream");
        return backend_.events(res);
    }
    if (path == "/api/report") return report(res);
    if (path == "/api/report/picture") return reportPicture(param(params, "name", ""), res);
    if (path == "/api/control") return control(req, res);
    // /api/picture
    const std::string topic = param(params, "topic", "");
    if (std::string problem = topicProblem(topic); !problem.empty()) throw BadRequest(400, "topic: " + problem);
    const std::string what = param(params, "what", "auto");
    if (what != "auto" && what != "colour" && what != "labels" && what != "depth")
        throw BadRequest(400, "what: expected auto, colour, labels or depth, not '" + printable(what, 40) + "'");
    const Picture p = backend_.picture(topic, what);
    if (p.status != 200) return reply(res, p.status, {{"error", p.body}});
    res.set_header("Cache-Control", "no-store");
    res.set_content(p.body, "image/png");
}

void Api::report(httplib::Response& res)
{
    namespace fs = std::filesystem;
    if (o_.report.empty())
        return reply(res, 404,
                     {{"error", "no report: start smx dashboard with --report DIR (an evaluator's output_dir)"}});
    const fs::path file = fs::path(o_.report) / "report.json";
    std::ifstream in(file);
    if (!in) return reply(res, 404, {{"error", file.string() + ": no report yet"}});
    json j{{"dir", o_.report}};
    try {
        j["report"] = json::parse(in);
    } catch (const std::exception& e) {
        // The evaluator rewrites it after every cloud: a read in the middle of that sees half a file.
        return reply(res, 503, {{"error", file.string() + ": not readable JSON yet (" + e.what() + ")"}});
    }
    std::error_code ec;
    j["modified_s_ago"] =
        std::chrono::duration<double>(fs::file_time_type::clock::now() - fs::last_write_time(file, ec)).count();
    std::vector<std::string> pictures;
    for (const auto& entry : fs::directory_iterator(o_.report, ec))
        if (entry.path().extension() == ".png") pictures.push_back(entry.path().filename().string());
    std::sort(pictures.begin(), pictures.end());
    j["pictures"] = pictures;
    reply(res, 200, j);
}

void Api::reportPicture(const std::string& name, httplib::Response& res)
{
    // Only the report directory's own pictures: a plain file name ending in .png.
    if (o_.report.empty() || name.empty() || name.find('/') != std::string::npos ||
        name.find('\0') != std::string::npos || name[0] == '.' || name.size() < 5 ||
        name.substr(name.size() - 4) != ".png")
        return reply(res, 400, {{"error", "name: expected the file name of one of the report's pictures"}});
    std::ifstream in(std::filesystem::path(o_.report) / name, std::ios::binary);
    if (!in) return reply(res, 404, {{"error", printable(name) + ": not in " + o_.report}});
    res.set_header("Cache-Control", "no-store");
    res.set_content(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), "image/png");
}

void Api::control(const httplib::Request& req, httplib::Response& res)
{
    json body;
    try {
        body = json::parse(req.body);
    } catch (const std::exception& e) {
        throw BadRequest(400, std::string("request body: not JSON: ") + e.what());
    }
    if (!body.is_object())
        throw BadRequest(400, "request body: expected {\"target\": component, \"command\": \"swap\" or \"set\", "
                              "\"args\": {...}}");
    ControlRequest c;
    c.target = stringMember(body, "target");
    c.command = stringMember(body, "command");
    const bool hasArgs = body.contains("args");
    if (hasArgs && !body["args"].is_object()) throw BadRequest(400, "args: expected an object of strings");
    std::string args;
    if (hasArgs) {
        for (const auto& [k, v] : body["args"].items()) {
            c.args.emplace_back(k, v.is_string() ? v.get<std::string>() : dump(v));
            args += " " + k + "=" + c.args.back().second;
        }
    }
    c.what = fmt::format("{} {}{} from {}", c.command.empty() ? "(no command)" : printable(c.command, 40),
                         c.target.empty() ? "(no target)" : printable(c.target, 80), printable(args), req.remote_addr);
    if (!o_.allowControl) {
        backend_.logAction(3, "refused " + c.what + ": control is off");
        return reply(res, 403, {{"error", "control is off: start smx dashboard with --allow-control"}});
    }
    const std::string auth = req.get_header_value("Authorization");
    const std::string bearer = "Bearer ";
    const std::string given = auth.rfind(bearer, 0) == 0 ? auth.substr(bearer.size()) : "";
    if (!sameToken(given, o_.token)) {
        backend_.logAction(3, "refused " + c.what + (given.empty() ? ": no token" : ": wrong token"));
        return reply(res, 403, {{"error", given.empty() ? "no token (Authorization: Bearer <token>)" : "wrong token"}});
    }
    if (c.target.empty() || (c.command != "swap" && c.command != "set"))
        return reply(
            res, 400,
            {{"error", "expected {\"target\": component, \"command\": \"swap\" or \"set\", \"args\": {...}}"}});
    if (c.command == "set" && c.args.empty()) return reply(res, 400, {{"error", "set: args name no property"}});
    const ControlAnswer a = backend_.control(c);
    if (!a.answered) {
        backend_.logAction(4, c.what + ": no host running it answered");
        return reply(res, 504,
                     {{"error", fmt::format("no host running '{}' answered within {:.0f} s", printable(c.target, 80),
                                            o_.controlTimeout)}});
    }
    backend_.logAction(a.ok ? 2 : 4, c.what + (a.ok ? ": done: " : ": refused by its host: ") + a.message);
    json values = json::object();
    for (const auto& [k, v] : a.values)
        values[k] = v;
    reply(res, a.ok ? 200 : 409, {{"ok", a.ok}, {"message", a.message}, {"values", values}});
}

namespace {

// One connection's bytes in, the answers out.
class MemoryStream : public httplib::Stream
{
  public:
    MemoryStream(const std::string& in, std::string& out) : in_(in), out_(out) {}
    bool is_readable() const override { return true; }
    bool is_writable() const override { return true; }
    ssize_t read(char* ptr, size_t size) override
    {
        const size_t n = std::min(size, in_.size() - pos_);
        std::memcpy(ptr, in_.data() + pos_, n);
        pos_ += n;
        return static_cast<ssize_t>(n);
    }
    ssize_t write(const char* ptr, size_t size) override
    {
        out_.append(ptr, size);
        return static_cast<ssize_t>(size);
    }
    void get_remote_ip_and_port(std::string& ip, int& port) const override
    {
        ip = "127.0.0.1";
        port = 40000;
    }
    void get_local_ip_and_port(std::string& ip, int& port) const override
    {
        ip = "127.0.0.1";
        port = 8080;
    }
    socket_t socket() const override { return -1; }
    bool remaining() const { return pos_ < in_.size(); }

  private:
    const std::string& in_;
    size_t pos_ = 0;
    std::string& out_;
};

} // namespace

RawServer::RawServer(Api& api)
{
    api.install(*this);
    set_logger([this](const httplib::Request&, const httplib::Response& res) {
        if (statuses_) statuses_->push_back(res.status);
    });
}

RawServer::Result RawServer::handle(const std::string& input, int maxRequests)
{
    Result r;
    MemoryStream s(input, r.bytes);
    statuses_ = &r.statuses;
    for (int i = 0; i < maxRequests && s.remaining(); ++i) {
        bool closed = false;
        if (!process_request(s, false, closed, nullptr) || closed) break;
    }
    statuses_ = nullptr;
    return r;
}

} // namespace smx::cli::dashboard
