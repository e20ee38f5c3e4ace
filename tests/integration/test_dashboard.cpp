// `smx dashboard` (issue 11) over HTTP: the status of a running scenario, live events at its rate,
// and control guarded by --allow-control and the token.
#include "process.h"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <regex>
#include <set>
#include <thread>

using namespace std::chrono_literals;
using smx::testing::Child;
using json = nlohmann::json;

namespace {

// The port and (with --allow-control) token the dashboard printed at start-up.
struct Started
{
    int port = 0;
    std::string token;
};

Started startedOn(const Child& dashboard, bool withToken)
{
    Started s;
    REQUIRE(smx::testing::logShows(dashboard, "http://", 20s));
    if (withToken) REQUIRE(smx::testing::logShows(dashboard, "control token ", 5s));
    const std::string log = dashboard.log();
    std::smatch m;
    REQUIRE(std::regex_search(log, m, std::regex(R"(http://[^:]+:(\d+)/)")));
    s.port = std::stoi(m[1]);
    if (withToken && std::regex_search(log, m, std::regex(R"(control token ([0-9a-f]{32}))"))) s.token = m[1];
    return s;
}

// `smx dashboard` on a free port of loopback, on `domain`, with `extra` options; its log in `log`.
Child dashboard(int domain, const std::string& log, std::vector<std::string> extra = {})
{
    std::vector<std::string> args{SMX_BIN, "dashboard", "--port", "0", "--bind", "127.0.0.1", "--domain",
                                  std::to_string(domain)};
    args.insert(args.end(), extra.begin(), extra.end());
    return Child(args, log);
}

// SIGINT to each, in order; each must end within `timeout`.
void stopInOrder(std::initializer_list<Child*> children, std::chrono::seconds timeout)
{
    for (Child* c : children) {
        c->signal(SIGINT);
        REQUIRE(c->wait(timeout));
    }
}

// GET /api/status until `pred` holds on it (or 20 s).
json statusWhen(httplib::Client& c, const std::function<bool(const json&)>& pred)
{
    json j;
    for (int i = 0; i < 100; ++i) {
        if (auto r = c.Get("/api/status"); r && r->status == 200) {
            j = json::parse(r->body);
            if (pred(j)) return j;
        }
        std::this_thread::sleep_for(200ms);
    }
    return j;
}

bool allConnected(const json& j, size_t n)
{
    if (j["components"].size() != n) return false;
    for (const auto& c : j["components"])
        if (c["shown_state"] != "connected") return false;
    return true;
}

httplib::Result postControl(httplib::Client& c, const std::string& token, const json& body)
{
    httplib::Headers h;
    if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
    return c.Post("/api/control", h, body.dump(), "application/json");
}

// The first answer to raw bytes sent on a new connection to 127.0.0.1:`port`: its head and its body
// of Content-Length bytes (the dashboard may keep the connection open for the next request).
std::string rawRequest(int port, const std::string& bytes)
{
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(fd >= 0);
    timeval tv{30, 0}; // a safety net only
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(uint16_t(port));
    REQUIRE(connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    for (size_t sent = 0; sent < bytes.size();) {
        const ssize_t n = send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
        if (n <= 0) break; // the dashboard may answer and close before it has read everything
        sent += size_t(n);
    }
    std::string answer;
    char buf[4096];
    for (ssize_t n; (n = recv(fd, buf, sizeof buf, 0)) > 0;) {
        answer.append(buf, size_t(n));
        const size_t head = answer.find("\r\n\r\n");
        if (head == std::string::npos) continue;
        std::smatch m;
        const std::string headers = answer.substr(0, head);
        const size_t length =
            std::regex_search(headers, m, std::regex("Content-Length: (\\d+)")) ? std::stoul(m[1]) : 0;
        if (answer.size() >= head + 4 + length) break;
    }
    close(fd);
    return answer;
}

}  // namespace

TEST_CASE("smx dashboard serves the page, the status of every component and live events, read-only by default")
{
    const int domain = smx::testing::testDomain("dashboard");
    Child run({SMX_BIN, "run", SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml", "--domain", std::to_string(domain)},
              "/tmp/smx_it_dashboard_run.log");
    Child dash = dashboard(domain, "/tmp/smx_it_dashboard.log");
    const Started s = startedOn(dash, false);
    httplib::Client c("127.0.0.1", s.port);
    c.set_read_timeout(10, 0);

    const json j = statusWhen(c, [](const json& j) { return allConnected(j, 3); });
    INFO(j.dump(2) << "\n" << run.log() << "\n" << dash.log());
    REQUIRE(allConnected(j, 3));
    CHECK(j["domain"] == domain);
    CHECK(j["control"] == false);
    std::set<std::string> names;
    for (const auto& comp : j["components"]) names.insert(comp["name"].get<std::string>());
    CHECK(names == std::set<std::string>{"ticker", "relay", "sink"});

    // The page and its script and style, from smx itself.
    auto page = c.Get("/");
    REQUIRE(page);
    CHECK(page->status == 200);
    CHECK(page->body.find("<title>smx dashboard</title>") != std::string::npos);
    for (const char* asset : {"/app.js", "/style.css"}) {
        auto r = c.Get(asset);
        REQUIRE(r);
        CHECK(r->status == 200);
        CHECK(r->body.size() > 500);
    }
    CHECK(c.Get("/nothing")->status == 404);

    // Server-sent events: a status at 2 Hz, each a full document.
    int events = 0;
    std::string stream;
    httplib::Client sse("127.0.0.1", s.port);
    const auto t0 = std::chrono::steady_clock::now();
    sse.Get("/api/events", [&](const char* data, size_t n) {
        stream.append(data, n);
        size_t pos;
        while ((pos = stream.find("\n\n")) != std::string::npos) {
            const std::string ev = stream.substr(0, pos);
            stream.erase(0, pos + 2);
            if (ev.rfind("event: status\ndata: ", 0) == 0) {
                const json doc = json::parse(ev.substr(20));
                std::string names;
                for (const auto& comp : doc["components"]) names += comp["name"].get<std::string>() + " ";
                INFO("status event " << events << " after " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s: " << names);
                CHECK(doc["components"].size() == 3);
                ++events;
            }
        }
        return std::chrono::steady_clock::now() - t0 < 3s;
    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(events << " status events in " << seconds << " s");
    CHECK(events >= 5);  // 2 Hz over ~3 s
    CHECK(events <= 8);

    // No control without --allow-control, whatever the token; the refusal is logged.
    auto r = postControl(c, "0123", {{"target", "relay"}, {"command", "swap"}});
    REQUIRE(r);
    CHECK(r->status == 403);
    CHECK(r->body.find("--allow-control") != std::string::npos);
    CHECK(smx::testing::logShows(dash, "refused swap relay from 127.0.0.1: control is off", 5s));
    const json after = statusWhen(c, [](const json&) { return true; });
    for (const auto& comp : after["components"]) CHECK(comp["swaps"] == 0);

    stopInOrder({&dash, &run}, 15s);
}

TEST_CASE("smx dashboard --allow-control: a swap with a wrong token is refused, with the printed token done")
{
    const int domain = smx::testing::testDomain("dashboard control");
    Child run({SMX_BIN, "run", SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml", "--domain", std::to_string(domain)},
              "/tmp/smx_it_dashboard_control_run.log");
    Child dash = dashboard(domain, "/tmp/smx_it_dashboard_control.log", {"--allow-control"});
    const Started s = startedOn(dash, true);
    REQUIRE(s.token.size() == 32);
    httplib::Client c("127.0.0.1", s.port);
    c.set_read_timeout(40, 0);
    REQUIRE(allConnected(statusWhen(c, [](const json& j) { return allConnected(j, 3); }), 3));
    CHECK(json::parse(c.Get("/api/status")->body)["control"] == true);

    const json swap = {{"target", "relay"}, {"command", "swap"}};
    auto none = postControl(c, "", swap);
    REQUIRE(none);
    CHECK(none->status == 403);
    CHECK(none->body.find("no token") != std::string::npos);
    std::string wrong = s.token;
    wrong[0] = wrong[0] == 'a' ? 'b' : 'a';
    auto bad = postControl(c, wrong, swap);
    REQUIRE(bad);
    CHECK(bad->status == 403);
    CHECK(bad->body.find("wrong token") != std::string::npos);
    CHECK(smx::testing::logShows(dash, "refused swap relay from 127.0.0.1: wrong token", 5s));
    // Not swapped by the refused requests.
    for (const auto& comp : json::parse(c.Get("/api/status")->body)["components"]) CHECK(comp["swaps"] == 0);

    auto ok = postControl(c, s.token, swap);
    REQUIRE(ok);
    INFO(ok->body << "\n" << dash.log());
    CHECK(ok->status == 200);
    const json reply = json::parse(ok->body);
    CHECK(reply["ok"] == true);
    CHECK(reply["values"].contains("new_build_id"));
    const json swapped = statusWhen(c, [](const json& j) {
        for (const auto& comp : j["components"])
            if (comp["name"] == "relay") return comp["swaps"] == 1 && comp["shown_state"] == "connected";
        return false;
    });
    bool relaySwapped = false;
    for (const auto& comp : swapped["components"])
        if (comp["name"] == "relay") relaySwapped = comp["swaps"] == 1;
    CHECK(relaySwapped);
    // The action is in the dashboard's log and in the log stream every viewer gets.
    CHECK(smx::testing::logShows(dash, "swap relay from 127.0.0.1: done", 5s));
    bool inLogs = false;
    for (int i = 0; i < 25 && !inLogs; ++i) {
        for (const auto& l : json::parse(c.Get("/api/logs")->body))
            inLogs = inLogs || l["message"].get<std::string>().find("swap relay from 127.0.0.1: done") != std::string::npos;
        if (!inLogs) std::this_thread::sleep_for(200ms);
    }
    CHECK(inLogs);

    // A property change the host refuses comes back as refused, with the host's reason.
    auto refused = postControl(c, s.token, {{"target", "ticker"}, {"command", "set"}, {"args", {{"nope", "1"}}}});
    REQUIRE(refused);
    CHECK(refused->status == 409);
    CHECK(refused->body.find("no property 'nope'") != std::string::npos);
    // A malformed request names what is wrong.
    auto malformed = c.Post("/api/control", {{"Authorization", "Bearer " + s.token}}, "{not json", "application/json");
    REQUIRE(malformed);
    CHECK(malformed->status == 400);
    CHECK(malformed->body.find("not JSON") != std::string::npos);

    stopInOrder({&dash, &run}, 15s);
}

TEST_CASE("smx dashboard: a port already taken is named, exit 1")
{
    // Another program listening on a port (a plain socket, no SO_REUSEPORT).
    const int blocker = socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(blocker >= 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(bind(blocker, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    REQUIRE(listen(blocker, 1) == 0);
    socklen_t len = sizeof a;
    REQUIRE(getsockname(blocker, reinterpret_cast<sockaddr*>(&a), &len) == 0);
    const int port = ntohs(a.sin_port);
    auto r = smx::testing::runCommand({SMX_BIN, "dashboard", "--port", std::to_string(port), "--bind", "127.0.0.1",
                                       "--domain", std::to_string(smx::testing::testDomain("dashboard port"))},
                                      20s);
    INFO(r.out);
    CHECK(r.exitCode == 1);
    CHECK(r.out.find("cannot listen on 127.0.0.1:" + std::to_string(port)) != std::string::npos);
    close(blocker);
}

TEST_CASE("smx dashboard in headless Chromium: components and states, a killed component failed then back, the labels picture changing with the scene")
{
    namespace fs = std::filesystem;
    const std::string modules = SMX_NODE_MODULES;
    if (!fs::exists("/usr/bin/chromium") || !fs::exists(modules + "/playwright-core")) {
        WARN("skipped: needs Debian's chromium and playwright-core in " << modules << " (tools/setup.sh installs both)");
        return;
    }
    const int domain = smx::testing::testDomain("dashboard browser");
    const std::string dir = "/tmp/smx_it_dashboard_browser";
    fs::remove_all(dir);
    fs::create_directories(dir + "/screenshots");
    // The main scenario without its verifier, which the browser script starts to push; the scene is
    // republished at 1 Hz without noise, so that a still scene gives the same labels each time.
    const std::string scenario = SMX_SOURCE_SCENARIOS "/lccp_push_verification.yaml";
    Child run({SMX_BIN, "run", scenario, "--processes", "simulator,segmenter,evaluator", "--domain", std::to_string(domain),
               "--set", "simulator.scene=" SMX_SOURCE_DIR "/config/scenes/two_boxes.yaml", "--set", "simulator.rate_hz=1",
               "--set", "simulator.noise=false", "--set",
               "evaluator.output_dir=" + dir + "/eval"},
              dir + "/run.log");
    fs::create_directories(dir + "/eval");
    Child dash = dashboard(domain, dir + "/dashboard.log", {"--report", dir + "/eval"});
    const Started s = startedOn(dash, false);
    const std::string url = "http://127.0.0.1:" + std::to_string(s.port) + "/";
    auto r = smx::testing::runCommand({"/usr/bin/env", "NODE_PATH=" + modules, "node",
                                       SMX_SOURCE_DIR "/tests/integration/dashboard_browser.js", url, SMX_BIN, scenario,
                                       std::to_string(domain), dir + "/screenshots", dir + "/eval"},
                                      180s);
    INFO(r.out << "\n--- smx run:\n" << run.log() << "\n--- dashboard:\n" << dash.log());
    CHECK(r.exitCode == 0);
    CHECK(r.out.find("segmenter failed: error: host 'segmenter'") != std::string::npos);
    for (const char* shot : {"1_connected.png", "2_failed.png", "3_restarted.png", "4_labels_before.png", "5_labels_after_push.png",
                             "6_report.png"})
        CHECK((fs::exists(dir + "/screenshots/" + shot) && fs::file_size(dir + "/screenshots/" + shot) > 10000));
    stopInOrder({&dash, &run}, 15s);
}

TEST_CASE("smx dashboard follows SEC learning: each model's event chain and tau over the samples")
{
    const int domain = smx::testing::testDomain("dashboard sec");
    // The dashboard first: it shows what is published from its start on.
    Child dash = dashboard(domain, "/tmp/smx_it_dashboard_sec.log");
    const Started s = startedOn(dash, false);
    std::this_thread::sleep_for(1s);
    Child run({SMX_BIN, "run", SMX_SOURCE_SCENARIOS "/sec_learning.yaml", "--domain", std::to_string(domain)},
              "/tmp/smx_it_dashboard_sec_run.log");
    httplib::Client c("127.0.0.1", s.port);
    // The models shown are the set published after the last sample shown: as many as it says.
    auto consistent = [](const json& sec) {
        const json& models = sec["matrices"]["/sec/models"];
        const json& last = sec["labels"]["/sec/labels"].back();
        if (models.empty() || models[0]["recording"] != last["recording"]) return false;
        return models.size() == last["models"].get<size_t>();
    };
    json sec;
    for (int i = 0; i < 450; ++i) {
        sec = json::parse(c.Get("/api/sec")->body);
        if (sec["labels"].contains("/sec/labels") && sec["labels"]["/sec/labels"].size() >= 24 &&
            sec["labels"].contains("/sec/classes") && sec["labels"]["/sec/classes"].size() >= 24 &&
            sec["matrices"].contains("/sec/models") && consistent(sec))
            break;
        std::this_thread::sleep_for(100ms);
    }
    INFO(sec.dump().substr(0, 3000) << "\n" << run.log());
    REQUIRE(sec["labels"].contains("/sec/labels"));
    const json& samples = sec["labels"]["/sec/labels"];
    CHECK(samples.size() >= 24);
    std::set<uint64_t> recordings;
    for (const auto& l : samples) {
        CHECK(l["tau"].get<double>() >= 0);
        CHECK(l["tau"].get<double>() <= 100);
        CHECK(l["models"].get<int>() >= 1);
        recordings.insert(l["recording"].get<uint64_t>());
    }
    CHECK(recordings.size() == samples.size());  // one sample per recording, none twice
    REQUIRE(sec["matrices"].contains("/sec/models"));
    const json& models = sec["matrices"]["/sec/models"];
    REQUIRE(!models.empty());
    // The last sample's model count is the number of models whose chains are shown (merged ones gone).
    CHECK(consistent(sec));
    for (const auto& m : models) {
        CHECK(m["label"].get<uint64_t>() > 0);
        CHECK(m["samples"].get<int>() >= 1);
        REQUIRE(m["relations"].size() == m["rows"].get<size_t>());
        for (const auto& row : m["relations"]) {
            const std::string r = row.get<std::string>();
            CHECK(r.size() == m["cols"].get<size_t>());
            CHECK(r.find_first_not_of("ANT") == std::string::npos);
        }
    }
    stopInOrder({&dash, &run}, 15s);
}

TEST_CASE("smx dashboard --report DIR serves the report and its pictures, nothing else of the file system")
{
    namespace fs = std::filesystem;
    const std::string dir = "/tmp/smx_it_dashboard_report";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir + "/secret.txt") << "not served";
    const int domain = smx::testing::testDomain("dashboard report");
    Child dash = dashboard(domain, "/tmp/smx_it_dashboard_report.log", {"--report", dir});
    const Started s = startedOn(dash, false);
    httplib::Client c("127.0.0.1", s.port);
    auto none = c.Get("/api/report");
    CHECK(none->status == 404);
    CHECK(none->body.find("no report yet") != std::string::npos);
    std::ofstream(dir + "/report.json") << R"({"pushes": [{"pushes": 1, "coverage": 0.9)";  // half written
    auto half = c.Get("/api/report");
    CHECK(half->status == 503);
    CHECK(half->body.find("not readable JSON yet") != std::string::npos);
    std::ofstream(dir + "/report.json") << R"({"pushes": [{"pushes": 1, "coverage": 0.9}], "segmentation": {"wov": 0.88}})";
    std::ofstream(dir + "/segments.png", std::ios::binary) << "\x89PNG fake";
    auto r = c.Get("/api/report");
    REQUIRE(r->status == 200);
    const json j = json::parse(r->body);
    CHECK(j["report"]["segmentation"]["wov"] == 0.88);
    CHECK(j["pictures"] == json::array({"segments.png"}));
    auto pic = c.Get("/api/report/picture?name=segments.png");
    CHECK(pic->status == 200);
    CHECK(pic->body == "\x89PNG fake");
    for (const char* bad : {"../report.json", "secret.txt", "/etc/passwd", ".png", "missing.png"}) {
        auto b = c.Get(std::string("/api/report/picture?name=") + httplib::detail::encode_query_param(bad));
        INFO(bad << ": " << b->status << " " << b->body);
        CHECK((b->status == 400 || b->status == 404));
        CHECK(b->body.find("not served") == std::string::npos);
    }
    // Pictures: a bad request is named; at most 8 topics are drawn at once (an smx_view each).
    CHECK(c.Get("/api/picture")->status == 400);
    CHECK(c.Get("/api/picture?topic=/a&what=sepia")->body.find("what: expected auto, colour, labels or depth") !=
          std::string::npos);
    for (int i = 0; i < 8; ++i) CHECK(c.Get("/api/picture?topic=/nothing/" + std::to_string(i))->status == 202);
    auto ninth = c.Get("/api/picture?topic=/nothing/8");
    CHECK(ninth->status == 429);
    CHECK(ninth->body.find("8 topics are drawn already") != std::string::npos);
    CHECK(c.Get("/api/picture?topic=/nothing/0")->status == 202);  // one already drawn is still served
    // A directory that does not exist is named at start-up.
    auto missing = smx::testing::runCommand({SMX_BIN, "dashboard", "--port", "0", "--report", dir + "/nope"}, 20s);
    CHECK(missing.exitCode == 2);
    CHECK(missing.out.find("--report") != std::string::npos);
    stopInOrder({&dash}, 15s);
}

TEST_CASE("smx dashboard answers every bad request with a 4xx naming what is wrong, and keeps serving")
{
    const int domain = smx::testing::testDomain("dashboard bad requests");
    Child dash = dashboard(domain, "/tmp/smx_it_dashboard_bad.log", {"--allow-control"});
    const Started s = startedOn(dash, true);
    httplib::Client c("127.0.0.1", s.port);
    auto post = [&](const std::string& body) {
        return "POST /api/control HTTP/1.1\r\nAuthorization: Bearer " + s.token +
               "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
    };
    struct Case
    {
        std::string request; // after "GET ": the target, or a whole raw request when it has a space
        int status;
        std::string says;
    };
    const std::vector<Case> cases = {
        // Issue 26: answered 500 (an exception escaped on the topic's bytes).
        {"/api/picture?topic=%00%ff", 400, R"(topic: '\\x00\\xff' must start with '/')"},
        {"/api/picture?topic=/camera/po%zzints", 400, "topic: '%zz' at offset 10 is not percent-encoding"},
        {"/api/picture?topic=/camera-points", 400, "may only contain letters, digits, '_' and '/'"},
        {"/api/picture?topic=/a&what=sepia", 400, "what: expected auto, colour, labels or depth, not 'sepia'"},
        {"/api/picture?topic=/a&topic=/b", 400, "topic: given more than once"},
        {"/api/nothing%ff", 404, R"(no such path '/api/nothing\\xff')"},
        {"/api/status%g", 400, "path: '%g' at offset 11 is not percent-encoding"},
        {"DELETE /api/status HTTP/1.1\r\nHost: x\r\n\r\n", 405, "method 'DELETE': /api/status takes GET"},
        {"GET /api/control HTTP/1.1\r\nHost: x\r\n\r\n", 405, "method 'GET': /api/control takes POST"},
        {"BREW /pot HTTP/1.1\r\n\r\n", 400, "method 'BREW' is not an HTTP method"},
        {"GET /api/status HTTP/7.0\r\n\r\n", 400, "version 'HTTP/7.0': expected HTTP/1.1 or HTTP/1.0"},
        {"GET /api/status HTTP/1.1\r\nX-Big: " + std::string(10000, 'a') + "\r\n\r\n", 400, "a header"},
        {"GET /" + std::string(10000, 'b') + " HTTP/1.1\r\n\r\n", 414, "request line longer than 8192 bytes"},
        {"POST /api/control HTTP/1.1\r\nContent-Length: 100000\r\n\r\n{}", 413, "request body larger than 65536 bytes"},
        {post(R"({"target": 1, "command": 2})"), 400, "request body: target: expected a string"},
        {post("[1, 2]"), 400, "request body: expected {"},
        {post("{\"target\": \"\xff"), 400, "request body: not JSON"},
    };
    for (const Case& k : cases) {
        const bool raw = k.request.find(' ') != std::string::npos;
        const std::string answer = rawRequest(
            s.port, raw ? k.request : "GET " + k.request + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
        INFO(k.request.substr(0, 120) << "\n-> " << answer.substr(0, 600));
        CHECK(answer.rfind("HTTP/1.1 " + std::to_string(k.status) + " ", 0) == 0);
        CHECK(answer.find(k.says) != std::string::npos);
    }
    // Nothing stopped: the page and the API still answer.
    auto st = c.Get("/api/status");
    REQUIRE(st);
    CHECK(st->status == 200);
    CHECK(c.Get("/")->status == 200);
    stopInOrder({&dash}, 15s);
}
