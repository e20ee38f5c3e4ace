#include "watch.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace smx::test {

Watch::Watch(Context& ctx, WatchSpec spec, const msg::MessageType& type) : ctx_(ctx), spec_(std::move(spec)), type_(type)
{
    needCdr_ = spec_.where.IsMap() || spec_.every.IsMap() || spec_.sequence.rfind("header.", 0) != 0;
    reader_ = std::make_unique<AnyReader>(
        ctx_.client, spec_.topic, type_, [this](const void* sample) { onSample(sample); }, dds::kReaderProfile,
        [this](int current) {
            {
                std::lock_guard<std::mutex> lock(mutex_);
                matched_ = current;
            }
            cv_.notify_all();
        });
    ++ctx_.ownReaders[spec_.topic];
}

Watch::~Watch()
{
    reader_.reset(); // a callback under way finishes first
    --ctx_.ownReaders[spec_.topic];
}

int Watch::matched() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
}

bool Watch::waitMatched(int n, Clock::time_point deadline, std::string* why)
{
    std::unique_lock<std::mutex> lock(mutex_);
    return waitUntil(ctx_, lock, cv_, [&] { return matched_ >= n; }, deadline, why);
}

YAML::Node Watch::field(const std::vector<uint8_t>& cdr, const void* sample, const std::string& path) const
{
    const msg::Header& h = type_.header(sample);
    if (path == "header.seq") return YAML::Node(h.seq());
    if (path == "header.source") return YAML::Node(h.source());
    if (path == "header.stamp_ns") return YAML::Node(h.stamp_ns());
    return ctx_.schema.select(type_.name, cdr.data(), cdr.size(), path);
}

void Watch::onSample(const void* sample)
{
    const double t = secondsSince(start_);
    std::vector<uint8_t> cdr;
    Arrival a{t, type_.header(sample).source(), std::nullopt};
    bool counted = true;
    std::string mismatch;
    try {
        if (needCdr_) cdr = msgyaml::serialize(type_, sample);
        for (const auto& c : spec_.where) {
            const std::string path = c.first.as<std::string>();
            std::string why;
            if (!msgyaml::matches(field(cdr, sample, path), c.second, path, &why)) counted = false;
        }
        // `every` holds for the messages that meet `where` (all of them without a `where`).
        for (const auto& c : spec_.every) {
            if (!counted) break;
            const std::string path = c.first.as<std::string>();
            std::string why;
            if (!msgyaml::matches(field(cdr, sample, path), c.second, path, &why) && mismatch.empty()) {
                mismatch = fmt::format("message {} from {} (at {:.2f} s): {}", type_.header(sample).seq(), a.source, t, why);
            }
        }
        const YAML::Node s = field(cdr, sample, spec_.sequence);
        if (s.IsScalar()) a.seq = s.as<uint64_t>();
    } catch (const std::exception& e) {
        mismatch = e.what();
        counted = false;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        ++received_;
        if (!mismatch.empty() && firstMismatch_.empty()) firstMismatch_ = mismatch;
        if (counted) arrivals_.push_back(a);
    }
    cv_.notify_all();
}

namespace {

std::string firstOf(const std::vector<uint64_t>& v, size_t total)
{
    std::string s;
    for (size_t i = 0; i < v.size() && i < 10; ++i) s += (s.empty() ? "" : ", ") + std::to_string(v[i]);
    if (total > v.size() || v.size() > 10) s += fmt::format(" ... ({} in all)", total);
    return s;
}

}  // namespace

WatchStats Watch::stats() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return statsLocked();
}

WatchStats Watch::statsLocked() const
{
    WatchStats st;
    st.received = received_;
    st.count = arrivals_.size();
    st.firstMismatch = firstMismatch_;
    // The three largest gaps, largest first.
    std::vector<std::pair<double, size_t>> gaps;
    for (size_t i = 1; i < arrivals_.size(); ++i) gaps.emplace_back(arrivals_[i].t - arrivals_[i - 1].t, i);
    std::sort(gaps.begin(), gaps.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    auto seq = [](const Arrival& a) { return a.seq ? std::to_string(*a.seq) : std::string("?"); };
    for (size_t g = 0; g < gaps.size() && g < 3; ++g) {
        const size_t i = gaps[g].second;
        if (g == 0) st.maxGapS = gaps[g].first;
        st.gapWhere += fmt::format("{}{:.3f} s {} {} -> {} at {:.2f} s", g ? "; " : "", gaps[g].first, spec_.sequence,
                                   seq(arrivals_[i - 1]), seq(arrivals_[i]), arrivals_[i - 1].t);
    }
    std::map<std::string, std::vector<uint64_t>> bySource;
    for (const Arrival& a : arrivals_) {
        if (a.seq) bySource[a.source].push_back(*a.seq);
    }
    std::vector<uint64_t> missing, dups;
    for (auto& [source, seqs] : bySource) {
        std::sort(seqs.begin(), seqs.end());
        st.sequences += fmt::format("{}{} {} {}..{}", st.sequences.empty() ? "" : "; ", source, spec_.sequence,
                                    seqs.front(), seqs.back());
        for (size_t i = 1; i < seqs.size(); ++i) {
            if (seqs[i] == seqs[i - 1]) {
                ++st.duplicates;
                if (dups.size() < 10) dups.push_back(seqs[i]);
            }
            for (uint64_t m = seqs[i - 1] + 1; m < seqs[i]; ++m) {
                ++st.missing;
                if (missing.size() < 10) missing.push_back(m);
            }
        }
    }
    st.missingList = firstOf(missing, st.missing);
    st.duplicateList = firstOf(dups, st.duplicates);
    return st;
}

bool Watch::waitFor(const std::function<bool(const WatchStats&)>& done, Clock::time_point deadline, std::string* why)
{
    std::unique_lock<std::mutex> lock(mutex_);
    return waitUntil(ctx_, lock, cv_, [&] { return done(statsLocked()); }, deadline, why);
}

}  // namespace smx::test
