// smx eval multiview: Mustafa et al.'s experiments (section IV) on the simulated work cell: 40 objects,
// 10 poses under each of three lightings; trained on two lightings, tested on the third, five seeds each
// (the paper's protocol): accuracy by cue (shape, colour, combined) with and without the colour
// calibration, the learning curve over training samples per object for one, two and three views, the
// top-4 accuracy and the rejection of low confidences.
#pragma once

#include <string>

namespace smx::eval {

struct MultiviewOptions
{
    int objects = 40;   // the catalogue's first this many
    int samples = 10;   // poses per object and lighting (the paper: 10)
    int seeds = 5;      // repetitions of each train / test split (forest seed, training subset)
    std::string out = "eval_out/multiview";
    // The ObjectRecognizer's model: the forest (combined cue, calibrated, three views) on every sample of
    // the standard and bright light, and `model_instances` per object and lighting kept for the pose.
    std::string write_model;
    int model_instances = 3;
    bool model_only = false; // write the model, skip the experiments
};

// Prints the tables to stdout, progress to stderr; writes <out>/report.json, accuracy.png, learning.png.
int runMultiview(const MultiviewOptions& o);

} // namespace smx::eval
