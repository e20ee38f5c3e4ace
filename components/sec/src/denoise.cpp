#include <smx/sec/denoise.h>

#include <smx/sec/extract.h>
#include <smx/sec/similarity.h>

#include <algorithm>
#include <stdexcept>

namespace smx::sec {

namespace {

bool involves(const std::pair<uint32_t, uint32_t>& pair, uint32_t segment)
{
    return pair.first == segment || pair.second == segment;
}

Sec keepRows(const Sec& s, const std::vector<bool>& keep)
{
    Sec out;
    out.key_frames = s.key_frames;
    for (size_t i = 0; i < s.rows.size(); ++i)
        if (keep[i]) {
            out.pairs.push_back(s.pairs[i]);
            out.rows.push_back(s.rows[i]);
        }
    return out;
}

} // namespace

std::vector<Relation> manipulationPattern()
{
    return {Relation::Absent, Relation::NotTouching, Relation::Touching, Relation::NotTouching, Relation::Absent};
}

double patternSimilarity(const std::vector<Relation>& row)
{
    static const CompressedRow pattern = compressRow(manipulationPattern()); // eq. A.1: AN NT TN NA
    return rowSimilarity(compressRow(row), pattern);                         // eq. B.1-B.2
}

size_t touchingCount(const std::vector<Relation>& row)
{
    return size_t(std::count(row.begin(), row.end(), Relation::Touching));
}

std::optional<size_t> manipulatorRow(const Sec& s)
{
    // Appendix A: "all rows in the event chain are compared with Eq. (A.1) and the most similar one is
    // taken"; of the equally similar rows, the one "having more touching relations" (choice, README).
    std::optional<size_t> best;
    double best_similarity = -1;
    size_t best_touching = 0;
    for (size_t i = 0; i < s.rows.size(); ++i) {
        const double sim = patternSimilarity(s.rows[i]);
        const size_t touching = touchingCount(s.rows[i]);
        if (sim > best_similarity || (sim == best_similarity && touching > best_touching)) {
            best = i;
            best_similarity = sim;
            best_touching = touching;
        }
    }
    return best;
}

std::vector<bool> presence(const Sec& s, uint32_t segment, const KeyFrameSegments* segments)
{
    std::vector<bool> seen(s.columnCount(), false);
    if (segments) {
        if (segments->size() != s.columnCount())
            throw std::invalid_argument("presence: " + std::to_string(segments->size()) +
                                        " key frames of segments for " + std::to_string(s.columnCount()) + " columns");
        for (size_t j = 0; j < seen.size(); ++j)
            seen[j] = std::binary_search((*segments)[j].begin(), (*segments)[j].end(), segment);
        return seen;
    }
    for (size_t i = 0; i < s.rows.size(); ++i)
        if (involves(s.pairs[i], segment))
            for (size_t j = 0; j < s.columnCount(); ++j)
                if (s.rows[i][j] != Relation::Absent) seen[j] = true;
    return seen;
}

Roles rolesOfRow(const Sec& s, size_t row, const KeyFrameSegments* segments)
{
    s.check();
    if (row >= s.rowCount())
        throw std::out_of_range("rolesOfRow: row " + std::to_string(row) + " of " + std::to_string(s.rowCount()));
    const auto [p, q] = s.pairs[row];
    const std::vector<bool> sp = presence(s, p, segments), sq = presence(s, q, segments);
    const auto first = [](const std::vector<bool>& v) { return std::find(v.begin(), v.end(), true) - v.begin(); };
    const auto last = [](const std::vector<bool>& v) { return std::find(v.rbegin(), v.rend(), true) - v.rbegin(); };
    const auto absent = [](const std::vector<bool>& v) { return std::count(v.begin(), v.end(), false); };
    bool q_is_manipulator = false;
    if (first(sp) != first(sq))
        q_is_manipulator = first(sq) > first(sp); // rule 5: the manipulator appears later
    else if (last(sp) != last(sq))
        q_is_manipulator = last(sq) > last(sp); // choice: then the one leaving earlier (counted from the end)
    else
        q_is_manipulator = absent(sq) > absent(sp); // choice: then the one absent more often, else p
    return q_is_manipulator ? Roles{q, p} : Roles{p, q};
}

Sec removeManipulatorTouchingOthers(const Sec& s, const Roles& r)
{
    s.check();
    std::vector<bool> keep(s.rowCount(), true);
    for (size_t i = 0; i < s.rowCount(); ++i)
        // Appendix A, rule 2: "the second rule does not allow the manipulator to interact with any other
        // object other than the primary object, such rows can be considered as noise".
        if (involves(s.pairs[i], r.manipulator) && !involves(s.pairs[i], r.primary_object) &&
            touchingCount(s.rows[i]) > 0)
            keep[i] = false;
    return keepRows(s, keep);
}

Sec removeNonInteractingSegments(const Sec& s, const Roles& r, std::vector<uint32_t>* secondary,
                                 std::vector<uint32_t>* supporters)
{
    s.check();
    // Choice (README): interaction is touching, judged on the chain after rule 2, so the accidental
    // touches of the manipulator removed there make no segment secondary.
    const auto touchersOf = [&](const std::vector<uint32_t>& of, const std::vector<uint32_t>& known) {
        std::vector<uint32_t> found;
        for (size_t i = 0; i < s.rowCount(); ++i) {
            if (touchingCount(s.rows[i]) == 0) continue;
            const auto [p, q] = s.pairs[i];
            for (const auto& [x, other] : {std::make_pair(p, q), std::make_pair(q, p)})
                if (std::count(of.begin(), of.end(), other) > 0 && std::count(known.begin(), known.end(), x) == 0)
                    found.push_back(x);
        }
        std::sort(found.begin(), found.end());
        found.erase(std::unique(found.begin(), found.end()), found.end());
        return found;
    };
    std::vector<uint32_t> kept = {r.manipulator, r.primary_object};
    const std::vector<uint32_t> sec = touchersOf(kept, kept);
    kept.insert(kept.end(), sec.begin(), sec.end());
    // Section 4.2: "the second hand is almost always used to help the manipulator, hence it is called the
    // supporter ... segments representing the manipulator and supporter are also matched", so the models
    // keep the supporter's rows. Choice (README): a segment touching a secondary object (the hand holding
    // the cucumber) interacts with the manipulation too; one step only, not transitively further.
    const std::vector<uint32_t> sup = touchersOf(sec, kept);
    kept.insert(kept.end(), sup.begin(), sup.end());
    std::vector<bool> keep(s.rowCount());
    for (size_t i = 0; i < s.rowCount(); ++i)
        // Appendix A, rule 3: "we can ignore any segment which does not have any interaction with the
        // manipulator or primary object".
        keep[i] = std::count(kept.begin(), kept.end(), s.pairs[i].first) > 0 &&
                  std::count(kept.begin(), kept.end(), s.pairs[i].second) > 0;
    if (secondary) *secondary = sec;
    if (supporters) *supporters = sup;
    return keepRows(s, keep);
}

Sec dropRepeatedColumns(const Sec& s)
{
    s.check();
    Sec out;
    out.pairs = s.pairs;
    out.rows.resize(s.rowCount());
    for (size_t j = 0; j < s.columnCount(); ++j) {
        bool repeated = j > 0;
        for (size_t i = 0; i < s.rowCount() && repeated; ++i)
            repeated = s.rows[i][j] == s.rows[i][j - 1];
        // Appendix A: "redundant duplicate (repetitive) columns observed after deleting noisy rows ...
        // are also removed"; choice (README): only a column equal to the one before it.
        if (repeated) continue;
        out.key_frames.push_back(s.key_frames[j]);
        for (size_t i = 0; i < s.rowCount(); ++i)
            out.rows[i].push_back(s.rows[i][j]);
    }
    return out;
}

DenoiseResult denoise(const Sec& raw, const KeyFrameSegments* segments)
{
    DenoiseResult result;
    if (segments && segments->size() != raw.columnCount())
        throw std::invalid_argument("denoise: " + std::to_string(segments->size()) + " key frames of segments for " +
                                    std::to_string(raw.columnCount()) + " columns");
    const Sec s = removeStaticRows(raw);
    const std::optional<size_t> row = manipulatorRow(s);
    if (!row) {
        result.sec = dropRepeatedColumns(s);
        return result;
    }
    const Roles roles = rolesOfRow(s, *row, segments);
    result.roles = roles;
    const Sec without_touches = removeManipulatorTouchingOthers(s, roles);
    const Sec interacting = removeNonInteractingSegments(without_touches, roles, &result.secondary_objects, &result.supporters);
    result.sec = dropRepeatedColumns(interacting);
    return result;
}

} // namespace smx::sec
