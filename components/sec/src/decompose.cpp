// The decomposition of a chained recording by its main manipulator (section 4.3; appendix A, rule 5).
#include <smx/sec/decompose.h>

#include <algorithm>

namespace smx::sec {

using Pair = std::pair<uint32_t, uint32_t>;

std::vector<std::pair<uint64_t, uint64_t>> decomposeByManipulator(const std::vector<SceneGraph>& frames,
                                                                  uint32_t manipulator, int min_free_frames)
{
    // Runs of frames in which the manipulator touches something.
    std::vector<std::pair<uint64_t, uint64_t>> runs;
    for (uint64_t f = 0; f < frames.size(); ++f) {
        const auto& t = frames[f].touching;
        const bool busy = std::any_of(t.begin(), t.end(),
                                      [&](const Pair& q) { return q.first == manipulator || q.second == manipulator; });
        if (!busy) continue;
        if (!runs.empty() && runs.back().second == f)
            runs.back().second = f + 1;
        else if (!runs.empty() && f - runs.back().second < uint64_t(std::max(0, min_free_frames)))
            runs.back().second = f + 1; // a short free gap (a flicker) does not end the manipulation
        else
            runs.push_back({f, f + 1});
    }
    std::vector<std::pair<uint64_t, uint64_t>> out;
    for (size_t k = 0; k < runs.size(); ++k) {
        const uint64_t begin = k == 0 ? 0 : (runs[k - 1].second + runs[k].first) / 2;
        const uint64_t end = k + 1 == runs.size() ? frames.size() : (runs[k].second + runs[k + 1].first) / 2;
        out.push_back({begin, end});
    }
    return out;
}

std::vector<SceneGraph> sliceFrames(const std::vector<SceneGraph>& frames, std::pair<uint64_t, uint64_t> range)
{
    const uint64_t b = std::min<uint64_t>(range.first, frames.size());
    const uint64_t e = std::min<uint64_t>(std::max(range.second, b), frames.size());
    return std::vector<SceneGraph>(frames.begin() + long(b), frames.begin() + long(e));
}

std::vector<SceneGraph> framedPart(const std::vector<SceneGraph>& frames, std::pair<uint64_t, uint64_t> range,
                                   uint32_t manipulator)
{
    std::vector<SceneGraph> part = sliceFrames(frames, range);
    const auto busy = [&](const SceneGraph& g) {
        return std::any_of(g.touching.begin(), g.touching.end(),
                           [&](const Pair& q) { return q.first == manipulator || q.second == manipulator; });
    };
    const auto first = std::find_if(part.begin(), part.end(), busy);
    if (first == part.end()) return part; // the manipulator touches nothing: no manipulation to frame
    const auto last = std::find_if(part.rbegin(), part.rend(), busy);
    const size_t begin_busy = size_t(first - part.begin()), end_busy = part.size() - size_t(last - part.rbegin());
    const auto remove = [&](SceneGraph& g) {
        g.segments.erase(std::remove(g.segments.begin(), g.segments.end(), manipulator), g.segments.end());
    };
    // Rule 5 for a decomposed part: the hand enters at the middle of the free frames before it, leaves
    // at the middle of those after it.
    for (size_t f = 0; f < begin_busy / 2; ++f)
        remove(part[f]);
    for (size_t f = end_busy + (part.size() - end_busy + 1) / 2; f < part.size(); ++f)
        remove(part[f]);
    return part;
}

} // namespace smx::sec
