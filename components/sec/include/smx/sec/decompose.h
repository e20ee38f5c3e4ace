// A chained recording split into its manipulations by the main manipulator (Aksoy, Tamosiunaite,
// Wörgötter, section 4.3: long chained sequences, each manipulation learned and classified on its own;
// appendix A, rule 5, for the hand's absence at both ends of a part). On plain SceneGraph frames.
#pragma once

#include <smx/sec/sec.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace smx::sec {

// Splits a sequence by the main manipulator: a manipulation is a maximal run of frames in which the
// manipulator touches something, runs separated by fewer than min_free_frames free frames (e.g. a
// flicker) joined; each boundary lies in the middle of the free gap between two runs, the first range
// starts at frame 0 and the last ends at frames.size(). Ranges are [begin, end) frame indices.
std::vector<std::pair<uint64_t, uint64_t>> decomposeByManipulator(const std::vector<SceneGraph>& frames,
                                                                  uint32_t manipulator, int min_free_frames = 6);

// Frames [begin, end) of a chained sequence as a recording of their own (frames keep their indices).
std::vector<SceneGraph> sliceFrames(const std::vector<SceneGraph>& frames, std::pair<uint64_t, uint64_t> range);

// A decomposed part as a single manipulation (appendix A, rule 5: "before and after the manipulation
// the hand is not in the scene"): sliceFrames, then the manipulator taken out of the graphs in the first
// half of the free frames before its first touch and the last half of those after its last touch, so
// that a part whose hand stayed in view between manipulations gives eq. A.1's A N T ... T N A row, not
// N T ... T N. Frames where the manipulator touches something are never changed.
std::vector<SceneGraph> framedPart(const std::vector<SceneGraph>& frames, std::pair<uint64_t, uint64_t> range,
                                   uint32_t manipulator);

} // namespace smx::sec
