// smx_badlink: a network link between two network namespaces with a delay and a loss rate, for the
// two-host tests (issue 26, item 3) — what `tc qdisc add ... netem delay 5ms loss 1%` on a veth pair
// does, done in user space because kernels without sch_netem (this project's CI among them) refuse
// netem. Two TUN devices, one moved into each namespace with its address, the multicast route DDS
// discovery needs and a 64 KB MTU (a UDP datagram is one packet, as on a veth pair with GSO); every
// packet read from one is written to the other after the delay, or dropped with the loss
// probability (each packet on its own, as netem's loss without correlation).
//   smx_badlink --a NS:DEV:ADDR/LEN --b NS:DEV:ADDR/LEN [--delay-ms 5] [--loss-percent 1] [--seed 1]
//               [--report-s S]
// Prints `smx_badlink: ready, ...` once both ends are up, every S s (if given) the traffic since the
// last line, and on SIGINT/SIGTERM the packets carried and dropped each way; then removes the devices (they go with the program). The link can be cut and
// restored by setting a device down and up in its namespace (`ip -n NS link set DEV down`).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <random>
#include <string>
#include <sys/ioctl.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> stop{false};
void onSignal(int) { stop = true; }

struct End
{
    std::string ns, dev, addr;
    int fd = -1;
};

struct Stats
{
    std::atomic<unsigned long long> packets{0}, bytes{0}, lost{0}, overflow{0};
};

bool parseEnd(const std::string& s, End& e)
{
    const size_t p1 = s.find(':'), p2 = s.find(':', p1 == std::string::npos ? p1 : p1 + 1);
    if (p1 == std::string::npos || p2 == std::string::npos) return false;
    e.ns = s.substr(0, p1), e.dev = s.substr(p1 + 1, p2 - p1 - 1), e.addr = s.substr(p2 + 1);
    return !e.ns.empty() && !e.dev.empty() && e.dev.size() < IFNAMSIZ && e.addr.find('/') != std::string::npos;
}

int openTun(const std::string& name)
{
    const int fd = ::open("/dev/net/tun", O_RDWR | O_CLOEXEC);
    if (fd < 0) return -1;
    ifreq ifr{};
    ifr.ifr_flags = IFF_TUN | IFF_NO_PI;
    std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
    if (::ioctl(fd, TUNSETIFF, &ifr) < 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

bool sh(const std::string& command)
{
    const int rc = std::system((command + " > /dev/null 2>&1").c_str());
    if (rc != 0) std::fprintf(stderr, "smx_badlink: '%s' failed (exit %d)\n", command.c_str(), rc);
    return rc == 0;
}

bool configure(const End& e)
{
    const std::string in = "ip -n " + e.ns + " ";
    return sh("ip link set " + e.dev + " netns " + e.ns) && sh(in + "link set " + e.dev + " mtu 65000 multicast on") &&
           sh(in + "addr add " + e.addr + " dev " + e.dev) && sh(in + "link set lo up") &&
           sh(in + "link set " + e.dev + " up") && sh(in + "route replace 224.0.0.0/4 dev " + e.dev);
}

// One direction: packets read from `from` wait `delay` in a queue (at most 64 MiB: more is dropped as
// a full link would) and are then written to `to`.
void carry(int from, int to, std::chrono::microseconds delay, double loss, unsigned seed, Stats& st)
{
    struct Packet
    {
        Clock::time_point due;
        std::vector<char> data;
    };
    std::deque<Packet> queue;
    size_t queued = 0;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    std::vector<char> buffer(70000);
    while (!stop.load(std::memory_order_relaxed)) {
        int timeout = 100;
        if (!queue.empty())
            timeout = static_cast<int>(std::clamp<long long>(
                std::chrono::duration_cast<std::chrono::milliseconds>(queue.front().due - Clock::now()).count(), 0, 100));
        pollfd p{from, POLLIN, 0};
        if (::poll(&p, 1, timeout) > 0 && (p.revents & POLLIN)) {
            for (int k = 0; k < 256; ++k) {  // what is there now, without blocking the queue's writes for long
                const ssize_t n = ::read(from, buffer.data(), buffer.size());
                if (n <= 0) break;
                if (uniform(rng) < loss) {
                    ++st.lost;
                } else if (queued + static_cast<size_t>(n) > (64u << 20)) {
                    ++st.overflow;
                } else {
                    queue.push_back({Clock::now() + delay, std::vector<char>(buffer.begin(), buffer.begin() + n)});
                    queued += static_cast<size_t>(n);
                }
                pollfd q{from, POLLIN, 0};
                if (::poll(&q, 1, 0) <= 0) break;
            }
        }
        const auto now = Clock::now();
        while (!queue.empty() && queue.front().due <= now) {
            const auto& d = queue.front().data;
            if (::write(to, d.data(), d.size()) == static_cast<ssize_t>(d.size())) {  // fails while that end is down
                ++st.packets;
                st.bytes += d.size();
            }
            queued -= d.size();
            queue.pop_front();
        }
    }
}

int usage(const std::string& what)
{
    std::fprintf(stderr,
                 "smx_badlink: %s\nusage: smx_badlink --a NS:DEV:ADDR/LEN --b NS:DEV:ADDR/LEN [--delay-ms 5] "
                 "[--loss-percent 1] [--seed 1]\n",
                 what.c_str());
    return 2;
}

}  // namespace

int main(int argc, char** argv)
{
    End a, b;
    double delayMs = 5, lossPercent = 1, reportS = 0;
    unsigned seed = 1;
    bool haveA = false, haveB = false;
    for (int i = 1; i < argc; ++i) {
        const std::string k = argv[i];
        if (i + 1 >= argc) return usage("missing value after " + k);
        const std::string v = argv[++i];
        if (k == "--a" || k == "--b") {
            if (!parseEnd(v, k == "--a" ? a : b)) return usage("bad " + k + " '" + v + "': expected NS:DEV:ADDR/LEN");
            (k == "--a" ? haveA : haveB) = true;
        } else if (k == "--delay-ms" || k == "--loss-percent" || k == "--seed" || k == "--report-s") {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (*end != '\0' || x < 0 || (k == "--loss-percent" && x > 100))
                return usage("bad value for " + k + ": '" + v + "'");
            if (k == "--delay-ms") delayMs = x;
            else if (k == "--loss-percent") lossPercent = x;
            else if (k == "--report-s") reportS = x;
            else seed = static_cast<unsigned>(x);
        } else {
            return usage("unknown argument '" + k + "'");
        }
    }
    if (!haveA || !haveB) return usage("both --a and --b are needed");
    a.fd = openTun(a.dev);
    b.fd = openTun(b.dev);
    if (a.fd < 0 || b.fd < 0) {
        std::fprintf(stderr, "smx_badlink: cannot make TUN devices %s and %s: %s (needs root and /dev/net/tun)\n",
                     a.dev.c_str(), b.dev.c_str(), std::strerror(errno));
        return 1;
    }
    if (!configure(a) || !configure(b)) return 1;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    Stats ab, ba;
    const auto delay = std::chrono::microseconds(static_cast<long long>(delayMs * 1000));
    std::thread t1(carry, a.fd, b.fd, delay, lossPercent / 100, seed, std::ref(ab));
    std::thread t2(carry, b.fd, a.fd, delay, lossPercent / 100, seed + 1, std::ref(ba));
    std::printf("smx_badlink: ready, %s (%s) <-> %s (%s), delay %.1f ms, loss %.1f %%\n", a.addr.c_str(), a.ns.c_str(),
                b.addr.c_str(), b.ns.c_str(), delayMs, lossPercent);
    std::fflush(stdout);
    unsigned long long lastAb = 0, lastBa = 0;
    auto lastReport = Clock::now();
    while (!stop) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (reportS <= 0 || Clock::now() - lastReport < std::chrono::duration<double>(reportS)) continue;
        const double s = std::chrono::duration<double>(Clock::now() - lastReport).count();
        lastReport = Clock::now();
        const unsigned long long nab = ab.bytes, nba = ba.bytes;
        std::printf("smx_badlink: %s->%s %.1f MB/s, %s->%s %.1f MB/s\n", a.ns.c_str(), b.ns.c_str(), (nab - lastAb) / s / 1e6,
                    b.ns.c_str(), a.ns.c_str(), (nba - lastBa) / s / 1e6);
        std::fflush(stdout);
        lastAb = nab, lastBa = nba;
    }
    t1.join();
    t2.join();
    std::printf("smx_badlink: %s->%s %llu packets (%llu bytes), %llu lost, %llu over a full queue; %s->%s %llu packets "
                "(%llu bytes), %llu lost, %llu over a full queue\n",
                a.ns.c_str(), b.ns.c_str(), ab.packets.load(), ab.bytes.load(), ab.lost.load(), ab.overflow.load(),
                b.ns.c_str(), a.ns.c_str(), ba.packets.load(), ba.bytes.load(), ba.lost.load(), ba.overflow.load());
    ::close(a.fd);
    ::close(b.fd);
    return 0;
}
