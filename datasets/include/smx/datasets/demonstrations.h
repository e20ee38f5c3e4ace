// Demonstration generator (issue 6, item 6; a data set beside the simulator, not in smx_sec): scripted
// manipulation demonstrations as one smx::sec::SceneGraph a frame, standing in for the Kinect recordings
// of Aksoy, Tamosiunaite, Wörgötter, "Model-free incremental learning of the semantics of manipulation
// actions" (section 3.1: eight manipulations, 15 versions each by 5 actors; section 4.3: 20 chained
// sequences with 103 manipulations and Pouring as the novel one). Each manipulation's relation script,
// the variations and the noise model are in datasets/DEMONSTRATIONS.md. Deterministic for a seed; no DDS.
// Splitting a chained sequence into its parts is smx_sec's (smx/sec/decompose.h).
#pragma once

#include <smx/sec/sec.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace smx::datasets {

// Section 3.1's eight manipulations, then Pouring (section 4.3, the novel one).
enum class Manipulation {
    Pushing,
    Hiding,
    Putting,
    Stirring,
    Cutting,
    Chopping,
    Taking,
    Uncovering,
    Pouring,
};

// The eight of section 3.1, in the paper's order (Pouring excluded).
const std::vector<Manipulation>& trainingManipulations();
// "pushing", "hiding", ..., "pouring".
std::string manipulationName(Manipulation m);
// Case-sensitive inverse of manipulationName; throws std::invalid_argument naming the text.
Manipulation manipulationFromName(const std::string& name);

// The role a segment plays in a demonstration (appendix A's and section 4.2's words).
enum class SegmentRole {
    Manipulator, // the hand doing the manipulation
    Supporter,   // the second hand, helping the manipulator (section 4.2)
    Primary,     // the object the manipulator touches
    Secondary,   // objects combined with the primary object
    Bystander,   // static objects that never touch anything
    Spurious,    // short-lived segments from segmentation noise
};
std::string segmentRoleName(SegmentRole r);

struct SegmentInfo
{
    uint32_t id = 0;
    SegmentRole role = SegmentRole::Bystander;
    std::string name; // "hand", "knife", "cucumber", "piece of cucumber", "noise", ...
};

// What the noise model did to one recording (for logs; tests count from the frames themselves).
struct NoiseCounts
{
    int flickers = 0;          // a touch off for exactly one frame
    int spurious_segments = 0; // a segment present for spurious_frames_min..max frames
    int occlusions = 0;        // an object absent for occlusion_frames_min..max frames
};

// Defaults are this generator's choices (the paper gives none: its noise is the Kinect's); see
// DEMONSTRATIONS.md. noise_level scales the three rates: 0 = noise-free, 1 = default, 2 = doubled.
struct GeneratorParams
{
    uint64_t seed = 1;
    double frame_rate_hz = 30; // Kinect frame rate
    double noise_level = 1;
    double flicker_probability = 0.0005;   // per touching pair and frame, at noise level 1
    double spurious_segments_per_s = 0.05; // at noise level 1
    int spurious_frames_min = 1;
    int spurious_frames_max = 4;
    double occlusions_per_s = 0.03; // at noise level 1; secondary and bystander objects only
    int occlusion_frames_min = 3;
    int occlusion_frames_max = 8;
    int bystanders_max = 3; // 0..bystanders_max static objects per recording
    // Chained sequences: the probability that the main manipulator leaves the view between two parts
    // (then every such part's manipulator row is eq. A.1's A N T N A, not N T N). Not in the paper.
    double chain_hand_leaves_probability = 0;
};

// The order in which the two hands leave at the end (section 4.1: "they leave the scene in
// different orders"); only manipulations with a supporter hand have more than one.
enum class WithdrawOrder {
    ManipulatorFirst,
    SupporterFirst,
    Simultaneous,
};

struct Demonstration
{
    Manipulation kind = Manipulation::Pushing;
    int actor = 0;   // 0..4
    int version = 0; // 0..2 per actor
    std::vector<sec::SceneGraph> frames;
    // Ground truth.
    uint32_t manipulator = 0;
    uint32_t primary = 0;
    uint32_t supporter = 0; // 0: no second hand
    std::vector<uint32_t> secondary;
    std::vector<uint32_t> bystanders;
    std::vector<SegmentInfo> segments; // every id that occurs, spurious ones included
    WithdrawOrder withdraw = WithdrawOrder::ManipulatorFirst;
    // Primary object's position per frame (metres, table frame): cutting saws back and forth along x,
    // chopping lifts and drops straight along z; elsewhere a smooth carry. Not part of the SEC.
    std::vector<std::array<double, 3>> primary_trajectory;
    NoiseCounts noise;
};

// One recording; actor 0..4, version >= 0 (throws std::invalid_argument otherwise). Uses params.seed.
Demonstration generate(Manipulation kind, int actor, int version, const GeneratorParams& params);
// Section 3.1: the 8 manipulations x 5 actors x 3 versions = 120 recordings, ordered by manipulation,
// actor, version. `seed` replaces params.seed.
std::vector<Demonstration> trainingSet(uint64_t seed, const GeneratorParams& params);
// Pouring, 5 actors x 3 versions = 15 recordings.
std::vector<Demonstration> pouringSet(uint64_t seed, const GeneratorParams& params);

// A long chained sequence (section 4.3) with one main manipulator hand doing every part in turn; the
// hand stays in the scene between parts unless params.chain_hand_leaves_probability says otherwise. parts[i] =
// (manipulation, [begin, end) frame range).
struct ChainedSequence
{
    std::string name; // "making a sandwich 1", ...
    std::vector<sec::SceneGraph> frames;
    std::vector<std::pair<Manipulation, std::pair<uint64_t, uint64_t>>> parts;
    uint32_t manipulator = 0;
    std::vector<SegmentInfo> segments;
    NoiseCounts noise;
};

// The 20 chained sequences with 103 manipulations in total (section 4.3). `seed` replaces params.seed.
std::vector<ChainedSequence> chainedSet(uint64_t seed, const GeneratorParams& params);

} // namespace smx::datasets
