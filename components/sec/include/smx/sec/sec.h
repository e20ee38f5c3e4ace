// Semantic Event Chains (Aksoy, Tamosiunaite, Wörgötter, "Model-free incremental learning of the
// semantics of manipulation actions", in the deliverable's section 2.4): the plain data the SEC
// modules share. A scene graph per frame (section 3.3: nodes are segments, edges join segments that
// touch; the background / supporting surface is excluded); an event chain (SEC) as a matrix whose rows
// are segment pairs and whose columns are key frames, with the relations N (not touching), T
// (touching) and A (absent). No DDS here.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace smx::sec {

// Section 3.3: "Possible spatial relations are Not touching (N), Touching (T), and Absence (A)".
// The character values are those of smx::msg::SecMatrix.relations.
enum class Relation : char
{
    Absent = 'A',
    NotTouching = 'N',
    Touching = 'T',
};

// Throws std::invalid_argument naming the character for anything but 'A', 'N', 'T'.
Relation relationFromChar(char c);
inline char toChar(Relation r) { return static_cast<char>(r); }

// One frame's graph: the segments present and the touching pairs among them (first < second, both in
// `segments`). `frame` is the frame index in the recording, `stamp` its time in seconds.
struct SceneGraph
{
    uint64_t frame = 0;
    double stamp = 0;
    std::vector<uint32_t> segments;
    std::vector<std::pair<uint32_t, uint32_t>> touching;

    bool has(uint32_t segment) const;
    bool touches(uint32_t a, uint32_t b) const; // either order
    // Sorted, duplicate-free segments and pairs (first < second); throws std::invalid_argument for a
    // pair with a segment not in `segments` or a segment touching itself.
    void normalize();
};

// An event chain. rows[i][j] is the relation of pairs[i] at key frame j; every row has
// key_frames.size() entries. key_frames holds the frame index of each column's main graph.
struct Sec
{
    std::vector<std::pair<uint32_t, uint32_t>> pairs;
    std::vector<std::vector<Relation>> rows;
    std::vector<uint64_t> key_frames;

    size_t rowCount() const { return rows.size(); }
    size_t columnCount() const { return key_frames.size(); }
    // Throws std::invalid_argument when a row's length differs from key_frames.size() or pairs and
    // rows differ in number.
    void check() const;

    // For tests and logs: one string per row ("AANNTTNA"); parse throws std::invalid_argument naming the
    // row and character. Pairs default to (i, i + 1) when not given, key frames to 0, 1, 2, ...
    static Sec fromStrings(const std::vector<std::string>& rows,
                           const std::vector<std::pair<uint32_t, uint32_t>>& pairs = {});
    std::vector<std::string> toStrings() const;
    // "a-b: AANNTT" per line.
    std::string str() const;
};

} // namespace smx::sec
