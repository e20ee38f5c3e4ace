// smx_cpu_hog: keeps N threads busy (default: one per core) for the load fixtures of the two-host
// tests and the benchmarks (issue 26, item 3): the CPU is taken by plain arithmetic at normal
// priority, so every other process gets its fair share and no more.
//   smx_cpu_hog [--threads N] [--seconds S]     (S 0: until SIGINT/SIGTERM)
// Prints `smx_cpu_hog: N threads busy` once they run, and on exit the work each did.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

std::atomic<bool> stop{false};

void onSignal(int) { stop = true; }

int usage(const char* what)
{
    std::fprintf(stderr, "smx_cpu_hog: %s\nusage: smx_cpu_hog [--threads N] [--seconds S]\n", what);
    return 2;
}

}  // namespace

int main(int argc, char** argv)
{
    unsigned threads = std::thread::hardware_concurrency();
    double seconds = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if ((a == "--threads" || a == "--seconds") && i + 1 < argc) {
            char* end = nullptr;
            const double v = std::strtod(argv[++i], &end);
            if (*end != '\0' || v < 0) return usage(("bad value for " + a + ": '" + argv[i] + "'").c_str());
            if (a == "--threads") {
                if (v < 1 || v > 1024) return usage("--threads must be 1 to 1024");
                threads = static_cast<unsigned>(v);
            } else {
                seconds = v;
            }
        } else {
            return usage(("unknown argument '" + a + "'").c_str());
        }
    }
    if (threads == 0) threads = 1;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::vector<unsigned long long> work(threads, 0);
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t)
        pool.emplace_back([&work, t] {
            volatile double x = 1.0;
            unsigned long long n = 0;
            while (!stop.load(std::memory_order_relaxed)) {
                for (int k = 0; k < 100000; ++k) x = x * 1.0000001 + 1e-9;
                ++n;
            }
            work[t] = n;
        });
    std::printf("smx_cpu_hog: %u threads busy\n", threads);
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    while (!stop) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (seconds > 0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(seconds)) stop = true;
    }
    for (auto& p : pool) p.join();
    unsigned long long total = 0;
    for (auto w : work) total += w;
    std::printf("smx_cpu_hog: stopped after %.1f s, %llu work units\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), total);
    return 0;
}
