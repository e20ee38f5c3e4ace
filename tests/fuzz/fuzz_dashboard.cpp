// Fuzz target: the bytes a network peer sends to `smx dashboard`. The input is one connection (a
// request, or several pipelined), parsed by httplib as the server does (no socket:
// dashboard::RawServer) and answered by the dashboard's API (tools/smx/dashboard_http.cpp) over a
// backend without DDS. Any 5xx answer (an exception escaped, or a bad request taken for the
// server's fault) aborts, as does a crash or an out-of-bounds read. SMX_FUZZ_PRINT=1 prints the answers.
#include "dashboard_http.h"
#include "dashboard_assets.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace smx::cli {
const char* const kDashboardIndexHtml = "<!doctype html><title>smx</title>";
const char* const kDashboardAppJs = "// app";
const char* const kDashboardStyleCss = "/* style */";
} // namespace smx::cli

namespace {

using namespace smx::cli::dashboard;

// What a dashboard with one component, a few log records and a picture answers.
class FakeBackend : public Backend
{
  public:
    json status() override
    {
        return {{"domain", 0}, {"components", json::array({{{"name", "ticker"}, {"shown_state", "connected"}}})}};
    }
    json logs() override { return json::array({{{"message", "hello \xff"}}}); } // not UTF-8: replaced
    json sec() override { return {{"matrices", json::object()}, {"labels", json::object()}}; }
    void events(httplib::Response& res) override
    {
        res.set_chunked_content_provider("text/event-stream", [](size_t, httplib::DataSink& sink) {
            const std::string e = "event: status\ndata: {}\n\n";
            sink.write(e.data(), e.size());
            sink.done();
            return true;
        });
    }
    Picture picture(const std::string& topic, const std::string&) override
    {
        if (topic == "/drawn") return {200, "\x89PNG"};
        return {202, "no picture of " + topic + " yet"};
    }
    ControlAnswer control(const ControlRequest& r) override
    {
        ControlAnswer a;
        a.answered = r.target != "gone";
        a.ok = r.command == "set";
        a.message = "done";
        a.values = r.args;
        return a;
    }
    void logAction(int, const std::string&) override {}
};

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static FakeBackend backend;
    // Control allowed, with a known token, so that well-formed control requests get through too.
    static Api api(backend, {true, "0123456789abcdef0123456789abcdef", "", 30.0});
    static RawServer server(api);
    static const bool print = std::getenv("SMX_FUZZ_PRINT") != nullptr; // to read the answers of a corpus
    const RawServer::Result r = server.handle(std::string(reinterpret_cast<const char*>(data), size));
    if (print) std::fprintf(stderr, "%.600s\n----\n", r.bytes.c_str());
    for (int status : r.statuses) {
        if (status >= 500 || status < 100) {
            std::fprintf(stderr, "fuzz_dashboard: answered %d:\n%.2000s\n", status, r.bytes.c_str());
            std::abort();
        }
    }
    return 0;
}
