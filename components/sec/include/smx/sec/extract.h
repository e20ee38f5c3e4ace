// Extraction of a Semantic Event Chain from a sequence of scene graphs (Aksoy, Tamosiunaite, Wörgötter,
// section 3.3): main graphs wherever a node or edge appears or disappears, a row per segment pair and a
// column per main graph with the relations A, N, T, and the static rows removed. The de-noising of
// appendix A is in denoise.h. Choices where the paper is ambiguous: components/sec/README.md.
#pragma once

#include <smx/sec/sec.h>

#include <cstddef>
#include <vector>

namespace smx::sec {

// Section 3.3: "A new main graph is identified whenever a new node or edge is formed or an existing edge
// or node is deleted." The indices into `graphs` of the main graphs: the first graph, then every graph
// whose segments or touching pairs differ from those of the graph before it. Graphs are compared
// normalized (SceneGraph::normalize; throws std::invalid_argument as it does).
std::vector<size_t> mainGraphs(const std::vector<SceneGraph>& graphs);

// The event chain before the static rows are removed: a row for every pair of segments seen in any
// graph (sorted, first < second), a column per main graph (key_frames = SceneGraph::frame), relation A
// when either segment of the pair is absent, T when they touch, N otherwise.
Sec fullEventChain(const std::vector<SceneGraph>& graphs);

// Section 3.3: "static rows which do not contain any change from N to T or vice versa are deleted".
// True when two consecutive columns hold N then T or T then N (an A in between breaks the change).
bool hasTouchingChange(const std::vector<Relation>& row);
Sec removeStaticRows(const Sec& s);

// The segments present (sorted) in each main graph, aligned with the chain's columns: what the rows
// left after removeStaticRows cannot always tell (appendix A, rule 5 needs who appears later).
using KeyFrameSegments = std::vector<std::vector<uint32_t>>;
KeyFrameSegments keyFrameSegments(const std::vector<SceneGraph>& graphs);

// fullEventChain followed by removeStaticRows: the raw SEC of section 3.3.
Sec extractSec(const std::vector<SceneGraph>& graphs);

} // namespace smx::sec
