#include <smx/sec/extract.h>

#include <algorithm>

namespace smx::sec {

namespace {

std::vector<SceneGraph> normalized(const std::vector<SceneGraph>& graphs)
{
    std::vector<SceneGraph> out = graphs;
    for (auto& g : out)
        g.normalize();
    return out;
}

std::vector<size_t> mainGraphsOfNormalized(const std::vector<SceneGraph>& g)
{
    std::vector<size_t> out;
    for (size_t i = 0; i < g.size(); ++i)
        // Section 3.3: a node or an edge formed or deleted since the previous graph.
        if (i == 0 || g[i].segments != g[i - 1].segments || g[i].touching != g[i - 1].touching) out.push_back(i);
    return out;
}

} // namespace

std::vector<size_t> mainGraphs(const std::vector<SceneGraph>& graphs)
{
    return mainGraphsOfNormalized(normalized(graphs));
}

Sec fullEventChain(const std::vector<SceneGraph>& graphs)
{
    const std::vector<SceneGraph> g = normalized(graphs);
    const std::vector<size_t> keys = mainGraphsOfNormalized(g);
    // Section 3.3: "all pairs of objects need to be considered once".
    std::vector<uint32_t> seen;
    for (const auto& graph : g)
        seen.insert(seen.end(), graph.segments.begin(), graph.segments.end());
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    Sec s;
    for (size_t k : keys)
        s.key_frames.push_back(g[k].frame);
    for (size_t x = 0; x < seen.size(); ++x)
        for (size_t y = x + 1; y < seen.size(); ++y) {
            const uint32_t p = seen[x], q = seen[y];
            std::vector<Relation> row;
            row.reserve(keys.size());
            for (size_t k : keys) {
                const SceneGraph& graph = g[k];
                if (!graph.has(p) || !graph.has(q))
                    row.push_back(Relation::Absent); // "the absence of an object yields A"
                else if (std::binary_search(graph.touching.begin(), graph.touching.end(), std::make_pair(p, q)))
                    row.push_back(Relation::Touching);
                else
                    row.push_back(Relation::NotTouching); // "N means that there is no edge"
            }
            s.pairs.emplace_back(p, q);
            s.rows.push_back(std::move(row));
        }
    return s;
}

KeyFrameSegments keyFrameSegments(const std::vector<SceneGraph>& graphs)
{
    const std::vector<SceneGraph> g = normalized(graphs);
    KeyFrameSegments out;
    for (size_t k : mainGraphsOfNormalized(g))
        out.push_back(g[k].segments);
    return out;
}

bool hasTouchingChange(const std::vector<Relation>& row)
{
    // Choice (README): the change must be between consecutive key frames; N A T is not a change from N
    // to T, since the pair was not observed in between.
    for (size_t j = 1; j < row.size(); ++j)
        if ((row[j - 1] == Relation::NotTouching && row[j] == Relation::Touching) ||
            (row[j - 1] == Relation::Touching && row[j] == Relation::NotTouching))
            return true;
    return false;
}

Sec removeStaticRows(const Sec& s)
{
    s.check();
    Sec out;
    out.key_frames = s.key_frames;
    for (size_t i = 0; i < s.rows.size(); ++i)
        if (hasTouchingChange(s.rows[i])) {
            out.pairs.push_back(s.pairs[i]);
            out.rows.push_back(s.rows[i]);
        }
    return out;
}

Sec extractSec(const std::vector<SceneGraph>& graphs)
{
    return removeStaticRows(fullEventChain(graphs));
}

} // namespace smx::sec
