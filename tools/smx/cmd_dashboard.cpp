// smx dashboard: a web page of the running system, served from one DDS participant (issue 11).
// It follows smx/monitor/status and smx/monitor/log like `smx monitor`, and serves
//   GET  /                 the page (tools/smx/dashboard/*, built into smx: nothing is fetched at run time)
//   GET  /api/status       every component, as `smx monitor --json`, with the control settings
//   GET  /api/logs         the latest log records (at most kLogRing)
//   GET  /api/events       server-sent events: `status` at --rate Hz, `log` for every new record
//   GET  /api/picture?topic=T[&what=auto|colour|labels|depth]
//                          the newest message of a PointCloud, LabeledPointCloud or Image topic as a
//                          PNG, drawn by `smx view --follow 1` (one per topic while it is asked for)
//   GET  /api/sec          what SEC learning published since the dashboard started: the latest event
//                          chain of each model (SecMatrix topics), and per SecLabel topic the samples
//                          with their tau, similarity and model count
//   GET  /api/report       with --report DIR: DIR/report.json (an evaluator's output_dir, on this
//                          machine or a shared file system) and the names of its pictures, which
//   GET  /api/report/picture?name=N.png serves
//   POST /api/control      {"target", "command": "swap"|"set", "args": {...}} with the token in
//                          `Authorization: Bearer <token>`; refused unless --allow-control
// Every control request, carried out or refused, is logged on stdout and on smx/monitor/log.
// Every bad request (a bad topic name or percent-encoding, an unknown path, a wrong method, a header
// or request line httplib cannot read, a body too large or not the JSON expected, a bad query value)
// is answered 4xx with {"error": what is wrong}; the API, without DDS, is in dashboard_http.cpp
// (fuzzed by tests/fuzz/fuzz_dashboard.cpp).
#include "common.h"
#include "control_client.h"
#include "dashboard_http.h"
#include "status_json.h"

#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/status_watcher.h>

#include <fmt/format.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <iostream>
#include <mutex>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace smx::cli {
namespace {

using json = nlohmann::json;

struct DashboardOptions
{
    int port = 8080;
    std::string bind = "0.0.0.0";
    std::optional<int> domain;
    bool allowControl = false;
    double rate = 2.0;   // Hz of the status events
    int maxViewers = 64; // concurrent event streams
    double stale = 3.5;  // s without status: disconnected (as smx monitor)
    double controlTimeout = 30.0;
    std::string report; // an evaluator's output_dir: report.json and its pictures
};

constexpr size_t kLogRing = 500;

// 128 bits from the system's random source, as hex.
std::string newToken()
{
    std::random_device rd;
    std::string t;
    for (int i = 0; i < 4; ++i)
        t += fmt::format("{:08x}", rd());
    return t;
}

const char* levelName(int level)
{
    static const char* names[] = {"trace", "debug", "info", "warning", "error", "critical"};
    return level >= 0 && level <= 5 ? names[level] : "info";
}

// `smx view --follow 1` per (topic, what), started when a page asks for its picture and stopped
// when no page has asked for kIdle: the same drawing code as `smx view`, OpenCV out of smx.
class Pictures
{
  public:
    static constexpr std::chrono::seconds kIdle{30};
    static constexpr size_t kMaxFollowers = 8; // topics drawn at once (each is an smx_view process)

    Pictures(int domain, std::string dir) : domain_(domain), dir_(std::move(dir))
    {
        std::filesystem::create_directories(dir_);
    }
    ~Pictures()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (auto& [key, f] : followers_)
            stop(f);
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }

    using Picture = dashboard::Picture;

    // `topic` and `what` are checked by the API (dashboard_http.cpp).
    Picture get(const std::string& topic, const std::string& what)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!followers_.count(topic + "\n" + what) && followers_.size() >= kMaxFollowers)
            return {429, fmt::format("{} topics are drawn already; one is stopped {} s after its last request",
                                     kMaxFollowers, kIdle.count())};
        Follower& f = followers_[topic + "\n" + what];
        f.lastAsked = std::chrono::steady_clock::now();
        if (f.pid > 0 && waitpid(f.pid, &f.status, WNOHANG) == f.pid) f.pid = -f.pid; // it ended
        if (f.pid < 0) {
            Picture p{422, "smx view " + topic + ": " + tail(f.log)};
            followers_.erase(topic + "\n" + what); // the next request tries again
            return p;
        }
        if (f.pid == 0 && !start(f, topic, what))
            return {500, "cannot start smx_view: " + std::string(std::strerror(errno))};
        std::ifstream png(f.png, std::ios::binary);
        if (!png) return {202, "no picture of " + topic + " yet"};
        return {200, std::string((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>())};
    }

    // Stops the followers no page asked for lately.
    void reap()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto now = std::chrono::steady_clock::now();
        for (auto it = followers_.begin(); it != followers_.end();) {
            if (now - it->second.lastAsked > kIdle) {
                stop(it->second);
                it = followers_.erase(it);
            } else {
                ++it;
            }
        }
    }

  private:
    struct Follower
    {
        pid_t pid = 0; // > 0 running, < 0 ended (status), 0 not started
        int status = 0;
        std::string png, log;
        std::chrono::steady_clock::time_point lastAsked;
    };

    bool start(Follower& f, const std::string& topic, const std::string& what)
    {
        const std::string base = fmt::format("{}/{}", dir_, next_++);
        f.png = base + ".png";
        f.log = base + ".log";
        std::vector<std::string> args{
            siblingPath("smx_view"), topic, "-o", f.png, "--what", what, "--follow", "1", "--wait", "30", "--domain",
            std::to_string(domain_)};
        std::vector<char*> argv;
        for (std::string& a : args)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, f.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&actions, 1, 2);
        posix_spawnattr_t attr;
        posix_spawnattr_init(&attr);
        sigset_t none;
        sigemptyset(&none);
        posix_spawnattr_setsigmask(&attr, &none); // smx blocks the stop signals for sigwait
        posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
        pid_t pid = 0;
        const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
        posix_spawnattr_destroy(&attr);
        if (rc != 0) {
            errno = rc;
            return false;
        }
        f.pid = pid;
        return true;
    }

    static void stop(Follower& f)
    {
        if (f.pid <= 0) return;
        kill(f.pid, SIGTERM);
        for (int i = 0; i < 40 && waitpid(f.pid, &f.status, WNOHANG) == 0; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (waitpid(f.pid, &f.status, WNOHANG) == 0) {
            kill(f.pid, SIGKILL);
            waitpid(f.pid, &f.status, 0);
        }
        f.pid = 0;
    }

    static std::string tail(const std::string& file)
    {
        std::ifstream in(file);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
            text.pop_back();
        const size_t nl = text.rfind('\n');
        std::string last = nl == std::string::npos ? text : text.substr(nl + 1);
        const std::string prefix = "smx view: ";
        if (last.rfind(prefix, 0) == 0) last = last.substr(prefix.size());
        return last.empty() ? "it ended without a message" : last;
    }

    int domain_;
    std::string dir_;
    std::mutex mutex_;
    std::map<std::string, Follower> followers_;
    int next_ = 0;
};

// SEC topics (SecMatrix, SecLabel) found by discovery, followed from then on.
class SecStore
{
  public:
    static constexpr size_t kMaxMatrices = 32;  // per topic, the latest by label (or recording)
    static constexpr size_t kMaxSamples = 2000; // per label topic

    // Subscribes to the SEC topics `discovery` knows that are not followed yet.
    void follow(Client& p, const Discovery& discovery)
    {
        for (const auto& [topic, info] : discovery.topics()) {
            if (info.writers.empty() || readers_.count(topic)) continue;
            if (info.types.count(msg::typeOf<msg::SecMatrix>().name)) {
                readers_[topic] =
                    std::make_unique<AnyReader>(p, topic, msg::typeOf<msg::SecMatrix>(), [this, topic](const void* m) {
                        addMatrix(topic, *static_cast<const msg::SecMatrix*>(m));
                    });
            } else if (info.types.count(msg::typeOf<msg::SecLabel>().name)) {
                readers_[topic] =
                    std::make_unique<AnyReader>(p, topic, msg::typeOf<msg::SecLabel>(), [this, topic](const void* m) {
                        addLabel(topic, *static_cast<const msg::SecLabel*>(m));
                    });
            }
        }
    }

    json document()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        json j{{"matrices", json::object()}, {"labels", json::object()}};
        for (const auto& [topic, byKey] : matrices_) {
            json a = json::array();
            for (const auto& [key, m] : byKey)
                a.push_back(m.second);
            j["matrices"][topic] = a;
        }
        for (const auto& [topic, samples] : labels_)
            j["labels"][topic] = json(samples);
        return j;
    }

  private:
    void addMatrix(const std::string& topic, const msg::SecMatrix& m)
    {
        json rows = json::array();
        for (uint32_t r = 0; r < m.rows(); ++r) {
            std::string row;
            for (uint32_t c = 0; c < m.cols() && size_t(r) * m.cols() + c < m.relations().size(); ++c)
                row += char(m.relations()[size_t(r) * m.cols() + c]);
            rows.push_back(row);
        }
        json j{{"label", m.label()},
               {"samples", m.samples()},
               {"recording", m.recording()},
               {"rows", m.rows()},
               {"cols", m.cols()},
               {"segment_a", m.segment_a()},
               {"segment_b", m.segment_b()},
               {"key_frames", m.key_frames()},
               {"relations", rows},
               {"denoised", m.denoised()},
               {"stamp_ns", m.header().stamp_ns()}};
        // Chains of samples (label 0) by recording. Models come as a set after each sample, each with
        // that sample's recording: a new recording starts a new set (models merged away are gone).
        const uint64_t key = m.label() ? m.label() : (uint64_t(1) << 63) | m.recording();
        std::lock_guard<std::mutex> lock(mutex_);
        auto& byKey = matrices_[topic];
        if (m.label()) {
            auto [set, fresh] = modelSet_.try_emplace(topic, m.recording());
            if (!fresh && set->second != m.recording()) byKey.clear();
            set->second = m.recording();
        }
        byKey[key] = {++order_, j};
        while (byKey.size() > kMaxMatrices) {
            auto oldest = byKey.begin();
            for (auto it = byKey.begin(); it != byKey.end(); ++it)
                if (it->second.first < oldest->second.first) oldest = it;
            byKey.erase(oldest);
        }
    }

    void addLabel(const std::string& topic, const msg::SecLabel& l)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto& samples = labels_[topic];
        samples.push_back({{"sample", samples.size() + 1},
                           {"recording", l.recording()},
                           {"label", l.label()},
                           {"new_model", l.new_model()},
                           {"unknown", l.unknown()},
                           {"similarity", l.similarity()},
                           {"tau", l.tau()},
                           {"models", l.models()}});
        if (samples.size() > kMaxSamples) samples.erase(samples.begin());
    }

    std::mutex mutex_;
    uint64_t order_ = 0;
    std::map<std::string, std::map<uint64_t, std::pair<uint64_t, json>>> matrices_;
    std::map<std::string, std::vector<json>> labels_;
    std::map<std::string, uint64_t> modelSet_;                  // per models topic: the recording of the set shown
    std::map<std::string, std::unique_ptr<AnyReader>> readers_; // last: its callbacks use the above
};

class Dashboard : public dashboard::Backend
{
  public:
    Dashboard(const DashboardOptions& o, int domain)
        : o_(o), domain_(domain),
          client_(domain, ClientOptions::withDiscovery()),
          watcher_(client_), logs_(client_, dds::kLogTopic, msg::typeOf<msg::LogRecord>(),
                                        [this](const void* p) { addLog(*static_cast<const msg::LogRecord*>(p)); }),
          token_(o.allowControl ? newToken() : ""), logWriter_(client_, dds::kLogTopic, dds::kWriterProfile),
          pictures_(domain,
                    (std::filesystem::temp_directory_path() / fmt::format("smx_dashboard_{}", getpid())).string()),
          api_(*this, {o.allowControl, token_, o.report, o.controlTimeout})
    {
    }

    const std::string& token() const { return token_; }

    // Serves until a stop signal; false (after saying why) when the address cannot be bound.
    bool serve()
    {
        httplib::Server svr;
        // One thread per event stream, plus some for the other requests.
        const int threads = o_.maxViewers + 8;
        svr.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
        // SO_REUSEADDR only: httplib's default SO_REUSEPORT would let a second dashboard share the port.
        svr.set_socket_options([](int sock) {
            int yes = 1;
            setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        });
        api_.install(svr);
        int port = o_.port;
        if (port == 0) {
            port = svr.bind_to_any_port(o_.bind);
            if (port < 0) return bindFailed(svr);
        } else if (!svr.bind_to_port(o_.bind, port)) {
            return bindFailed(svr);
        }
        std::cout << fmt::format("smx dashboard: domain {}, http://{}:{}/ ({})\n", domain_, o_.bind, port,
                                 o_.allowControl ? "control allowed with the token below" : "read-only");
        if (o_.allowControl) std::cout << "smx dashboard: control token " << token_ << "\n";
        std::cout << std::flush;
        std::thread ticker([this] { tick(); });
        std::thread listener([&svr] { svr.listen_after_bind(); });
        while (!stopSignalWithin(0.5)) {
        }
        stopping_ = true;
        cv_.notify_all();
        svr.stop();
        listener.join();
        ticker.join();
        std::cout << "smx dashboard: stopped\n";
        return true;
    }

  private:
    bool bindFailed(const httplib::Server&)
    {
        std::cerr << fmt::format("smx dashboard: cannot listen on {}:{}: {} (another program on that port? "
                                 "--port 0 takes a free one)\n",
                                 o_.bind, o_.port, std::strerror(errno));
        return false;
    }

    json statusDocument()
    {
        json j;
        j["domain"] = domain_;
        j["control"] = o_.allowControl;
        j["rate_hz"] = o_.rate;
        j["components"] = json::array();
        const auto all = watcher_.latest();
        for (const auto& [key, s] : ordered(all))
            j["components"].push_back(statusJson(*s, o_.stale));
        return j;
    }

    // The status document made once per period for every viewer.
    void tick()
    {
        const auto period = std::chrono::duration<double>(1.0 / o_.rate);
        auto next = std::chrono::steady_clock::now();
        while (!stopping_) {
            pictures_.reap();
            sec_.follow(client_, client_.discovery());
            std::string doc = dashboard::dumpJson(statusDocument());
            {
                std::lock_guard<std::mutex> lock(mutex_);
                statusEvent_ = "event: status\ndata: " + doc + "\n\n";
                ++statusVersion_;
            }
            cv_.notify_all();
            next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
            std::unique_lock<std::mutex> lock(mutex_);
            cv_.wait_until(lock, next, [this] { return stopping_.load(); });
        }
    }

    void events(httplib::Response& res) override
    {
        if (viewers_.fetch_add(1) >= o_.maxViewers) {
            viewers_.fetch_sub(1);
            return dashboard::reply(res, 503,
                                    {{"error", fmt::format("{} viewers already (--max-viewers)", o_.maxViewers)}});
        }
        res.set_header("Cache-Control", "no-cache");
        res.set_header("X-Accel-Buffering", "no");
        auto sentStatus = std::make_shared<uint64_t>(0);
        std::shared_ptr<uint64_t> sentLog;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            sentLog = std::make_shared<uint64_t>(logSeq_); // the page fetches /api/logs for the past
        }
        res.set_chunked_content_provider(
            "text/event-stream",
            [this, sentStatus, sentLog](size_t, httplib::DataSink& sink) {
                std::string out;
                if (*sentStatus == 0) {
                    // A new viewer starts from now, not from the last period's document.
                    out = "event: status\ndata: " + dashboard::dumpJson(statusDocument()) + "\n\n";
                    std::lock_guard<std::mutex> lock(mutex_);
                    *sentStatus = statusVersion_;
                    return sink.write(out.data(), out.size());
                }
                {
                    std::unique_lock<std::mutex> lock(mutex_);
                    cv_.wait_for(lock, std::chrono::seconds(1),
                                 [&] { return stopping_ || statusVersion_ != *sentStatus || logSeq_ != *sentLog; });
                    if (stopping_) return false;
                    if (statusVersion_ != *sentStatus) {
                        out += statusEvent_;
                        *sentStatus = statusVersion_;
                    }
                    // The records this stream has not had yet (all of them still in the ring).
                    const uint64_t first = logSeq_ - logRing_.size();
                    for (uint64_t s = std::max(*sentLog, first); s < logSeq_; ++s)
                        out += "event: log\ndata: " + dashboard::dumpJson(logRing_[s - first]) + "\n\n";
                    *sentLog = logSeq_;
                }
                if (out.empty()) out = ": keep-alive\n\n";
                return sink.write(out.data(), out.size());
            },
            [this](bool) { viewers_.fetch_sub(1); });
    }

    void addLog(const msg::LogRecord& r)
    {
        json l{{"stamp_ns", r.header().stamp_ns()}, {"component", r.component_name()}, {"process", r.process()},
               {"level", levelName(r.level())},     {"level_value", r.level()},        {"message", r.message()}};
        {
            std::lock_guard<std::mutex> lock(mutex_);
            logRing_.push_back(std::move(l));
            if (logRing_.size() > kLogRing) logRing_.pop_front();
            ++logSeq_;
        }
        cv_.notify_all();
    }

    // On stdout and on smx/monitor/log, where every viewer's log panel shows it.
    void logAction(int level, const std::string& message) override
    {
        std::cout << "smx dashboard: " << message << std::endl;
        msg::LogRecord r;
        r.header().source("smx dashboard");
        r.header().seq(++logWriterSeq_);
        r.header().stamp_ns(msg::nowNs());
        r.component_name("dashboard");
        r.process("smx dashboard");
        r.level(level);
        r.message(message);
        logWriter_.write(r);
    }

    // ---- dashboard::Backend: called by the API with checked requests ----

    json status() override { return statusDocument(); }

    json logs() override
    {
        json a = json::array();
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& l : logRing_)
            a.push_back(l);
        return a;
    }

    json sec() override { return sec_.document(); }

    dashboard::Picture picture(const std::string& topic, const std::string& what) override
    {
        return pictures_.get(topic, what);
    }

    dashboard::ControlAnswer control(const dashboard::ControlRequest& request) override
    {
        msg::Control c;
        c.target(request.target);
        c.command(request.command);
        for (const auto& [k, v] : request.args) {
            msg::KeyValue kv;
            kv.key(k);
            kv.value(v);
            c.args().push_back(kv);
        }
        std::optional<msg::ControlReply> r;
        {
            std::lock_guard<std::mutex> lock(controlMutex_); // one request at a time
            r = controlRequest(client_, c, o_.controlTimeout);
        }
        dashboard::ControlAnswer a;
        if (!r) return a;
        a.answered = true;
        a.ok = r->ok();
        a.message = r->message();
        for (const auto& kv : r->values())
            a.values.emplace_back(kv.key(), kv.value());
        return a;
    }

    DashboardOptions o_;
    int domain_;
    // Before the DDS entities, whose listeners use them.
    std::mutex mutex_;
    std::condition_variable cv_;
    std::atomic<bool> stopping_{false};
    std::string statusEvent_;
    uint64_t statusVersion_ = 0;
    std::deque<json> logRing_;
    uint64_t logSeq_ = 0; // records received so far
    std::atomic<int> viewers_{0};
    std::mutex controlMutex_;

    Client client_; // with discovery: topics, for the SEC ones
    StatusWatcher watcher_;
    AnyReader logs_;
    std::string token_;
    Writer<msg::LogRecord> logWriter_;
    uint64_t logWriterSeq_ = 0;
    Pictures pictures_;
    SecStore sec_;       // after the participant: its readers go first
    dashboard::Api api_; // last: it uses the above
};

} // namespace

void addDashboard(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("dashboard",
                                   "A web page of the running system: components, rates, logs; control with a token");
    static DashboardOptions o;
    cmd->add_option("--port", o.port, "TCP port (0: a free one, printed)")
        ->default_val(8080)
        ->check(CLI::Range(0, 65535));
    cmd->add_option("--bind", o.bind, "address to listen on (127.0.0.1: this machine only)")->default_val("0.0.0.0");
    cmd->add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    cmd->add_flag("--allow-control", o.allowControl,
                  "let the page swap components and change properties, with the token printed at start-up");
    cmd->add_option("--rate", o.rate, "status updates per second to each page")
        ->default_val(2.0)
        ->check(CLI::Range(0.2, 20.0));
    cmd->add_option("--max-viewers", o.maxViewers, "pages open at once")->default_val(64)->check(CLI::Range(1, 1000));
    cmd->add_option("--report", o.report,
                    "an evaluator's output_dir (on this machine or a shared file system): its report.json and pictures "
                    "on the page")
        ->check(CLI::ExistingDirectory);
    cmd->callback([&status] {
        Dashboard d(o, dds::resolveDomain(o.domain, std::nullopt));
        status = d.serve() ? kOk : kFailure;
    });
}

} // namespace smx::cli
