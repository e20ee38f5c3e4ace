#include <smx/sec/sec.h>

#include <algorithm>
#include <stdexcept>

namespace smx::sec {

Relation relationFromChar(char c)
{
    switch (c) {
    case 'A':
        return Relation::Absent;
    case 'N':
        return Relation::NotTouching;
    case 'T':
        return Relation::Touching;
    default:
        throw std::invalid_argument(std::string("relation '") + c + "': expected A, N or T");
    }
}

bool SceneGraph::has(uint32_t segment) const
{
    return std::find(segments.begin(), segments.end(), segment) != segments.end();
}

bool SceneGraph::touches(uint32_t a, uint32_t b) const
{
    const std::pair<uint32_t, uint32_t> p = a < b ? std::make_pair(a, b) : std::make_pair(b, a);
    return std::find(touching.begin(), touching.end(), p) != touching.end();
}

void SceneGraph::normalize()
{
    std::sort(segments.begin(), segments.end());
    segments.erase(std::unique(segments.begin(), segments.end()), segments.end());
    for (auto& p : touching) {
        if (p.first == p.second)
            throw std::invalid_argument("frame " + std::to_string(frame) + ": segment " + std::to_string(p.first) +
                                        " touches itself");
        if (p.first > p.second) std::swap(p.first, p.second);
        for (uint32_t s : {p.first, p.second})
            if (!std::binary_search(segments.begin(), segments.end(), s))
                throw std::invalid_argument("frame " + std::to_string(frame) + ": touching pair " +
                                            std::to_string(p.first) + "-" + std::to_string(p.second) +
                                            " names segment " + std::to_string(s) + ", which is not present");
    }
    std::sort(touching.begin(), touching.end());
    touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
}

void Sec::check() const
{
    if (pairs.size() != rows.size())
        throw std::invalid_argument("SEC: " + std::to_string(pairs.size()) + " pairs but " +
                                    std::to_string(rows.size()) + " rows");
    for (size_t i = 0; i < rows.size(); ++i)
        if (rows[i].size() != key_frames.size())
            throw std::invalid_argument("SEC row " + std::to_string(i) + ": " + std::to_string(rows[i].size()) +
                                        " relations for " + std::to_string(key_frames.size()) + " key frames");
}

Sec Sec::fromStrings(const std::vector<std::string>& rows, const std::vector<std::pair<uint32_t, uint32_t>>& pairs)
{
    Sec s;
    if (!pairs.empty() && pairs.size() != rows.size())
        throw std::invalid_argument("SEC: " + std::to_string(pairs.size()) + " pairs for " +
                                    std::to_string(rows.size()) + " rows");
    const size_t cols = rows.empty() ? 0 : rows.front().size();
    for (size_t i = 0; i < rows.size(); ++i) {
        if (rows[i].size() != cols)
            throw std::invalid_argument("SEC row " + std::to_string(i) + " '" + rows[i] + "': " +
                                        std::to_string(rows[i].size()) + " relations, row 0 has " +
                                        std::to_string(cols));
        std::vector<Relation> row;
        for (size_t j = 0; j < cols; ++j) {
            try {
                row.push_back(relationFromChar(rows[i][j]));
            } catch (const std::invalid_argument& e) {
                throw std::invalid_argument("SEC row " + std::to_string(i) + " column " + std::to_string(j) + ": " +
                                            e.what());
            }
        }
        s.rows.push_back(std::move(row));
        s.pairs.push_back(pairs.empty() ? std::make_pair(uint32_t(i), uint32_t(i + 1)) : pairs[i]);
    }
    for (size_t j = 0; j < cols; ++j)
        s.key_frames.push_back(j);
    return s;
}

std::vector<std::string> Sec::toStrings() const
{
    std::vector<std::string> out;
    for (const auto& row : rows) {
        std::string r;
        for (Relation x : row)
            r += toChar(x);
        out.push_back(r);
    }
    return out;
}

std::string Sec::str() const
{
    std::string out;
    const std::vector<std::string> r = toStrings();
    for (size_t i = 0; i < r.size(); ++i)
        out += std::to_string(pairs[i].first) + "-" + std::to_string(pairs[i].second) + ": " + r[i] + "\n";
    return out;
}

} // namespace smx::sec
