// smx_sec plain data <-> smx messages, for the SEC components (plugin only).
#pragma once

#include <smx/msg/types.h>
#include <smx/sec/sec.h>

#include <stdexcept>
#include <string>

namespace smx::sec {

inline SceneGraph fromMsg(const msg::SceneGraph& m)
{
    if (m.touch_a().size() != m.touch_b().size())
        throw std::invalid_argument("touch_a has " + std::to_string(m.touch_a().size()) + " entries, touch_b " +
                                    std::to_string(m.touch_b().size()));
    SceneGraph g;
    g.frame = m.frame();
    g.stamp = double(m.header().stamp_ns()) * 1e-9;
    g.segments = m.segments();
    for (size_t i = 0; i < m.touch_a().size(); ++i)
        g.touching.emplace_back(m.touch_a()[i], m.touch_b()[i]);
    g.normalize(); // names the frame and the pair of a bad graph
    return g;
}

inline msg::SceneGraph toMsg(const SceneGraph& g, uint64_t recording, bool last)
{
    msg::SceneGraph m;
    m.recording(recording);
    m.frame(g.frame);
    m.segments(g.segments);
    for (const auto& [a, b] : g.touching) {
        m.touch_a().push_back(a);
        m.touch_b().push_back(b);
    }
    m.last(last);
    return m;
}

inline msg::SecMatrix toMsg(const Sec& s, uint64_t recording, bool denoised)
{
    msg::SecMatrix m;
    m.rows(uint32_t(s.rowCount()));
    m.cols(uint32_t(s.columnCount()));
    for (const auto& [a, b] : s.pairs) {
        m.segment_a().push_back(a);
        m.segment_b().push_back(b);
    }
    for (uint64_t k : s.key_frames)
        m.key_frames().push_back(uint32_t(k));
    for (const auto& row : s.rows)
        for (Relation r : row)
            m.relations().push_back(uint8_t(toChar(r)));
    m.denoised(denoised);
    m.recording(recording);
    return m;
}

// Throws std::invalid_argument naming what does not fit (sizes, relation characters).
inline Sec fromMsg(const msg::SecMatrix& m)
{
    const size_t rows = m.rows(), cols = m.cols();
    if (m.segment_a().size() != rows || m.segment_b().size() != rows)
        throw std::invalid_argument("rows " + std::to_string(rows) + " but " + std::to_string(m.segment_a().size()) +
                                    " segment_a and " + std::to_string(m.segment_b().size()) + " segment_b");
    if (m.key_frames().size() != cols)
        throw std::invalid_argument("cols " + std::to_string(cols) + " but " + std::to_string(m.key_frames().size()) +
                                    " key_frames");
    if (m.relations().size() != rows * cols)
        throw std::invalid_argument("rows x cols = " + std::to_string(rows * cols) + " but " +
                                    std::to_string(m.relations().size()) + " relations");
    Sec s;
    for (size_t i = 0; i < rows; ++i) {
        s.pairs.emplace_back(m.segment_a()[i], m.segment_b()[i]);
        std::vector<Relation> row;
        for (size_t j = 0; j < cols; ++j)
            row.push_back(relationFromChar(char(m.relations()[i * cols + j])));
        s.rows.push_back(std::move(row));
    }
    for (uint32_t k : m.key_frames())
        s.key_frames.push_back(k);
    return s;
}

} // namespace smx::sec
