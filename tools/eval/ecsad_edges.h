// smx eval ecsad-edges: section 6.1 of Jørgensen, Buch, Kraft (the deliverable's section 2.5) on the
// generated shapes: random forests trained on ECSAD, FPFH and SHOT descriptors of CAD-like, stereo-like and
// Kinect-like clouds, against the curvature and multi-scale curvature baselines and ECSAD's own curvature
// estimate; (1 - precision) vs recall curves per data source as PNG plots, the numbers behind them in
// report.json, and a timing table for descriptor plus classification. Optionally writes the ECSAD forest.
#pragma once

#include <string>

namespace smx::eval {

struct EcsadEdgesOptions
{
    unsigned seed = 1;        // of the shapes, scenes and views (training: seed, testing: seed + 1000)
    int train_cad = 12;       // CAD-like clouds of single shapes for training (all six kinds in turn)
    int train_views = 8;      // table-top scenes for training, each seen by a stereo-like and a Kinect-like view
    int test_clouds = 6;      // per data source (CAD-like shapes, stereo-like and Kinect-like scene views)
    float resolution = 0.004f; // section 4: 4 mm, support 5 x = 20 mm
    bool baselines = true;    // the FPFH and SHOT forests (slow)
    std::string write_model;  // when set, the ECSAD forest is saved there (OpenCV YAML, .gz compresses)
    std::string out = "eval_out/ecsad_edges";
};

// Prints the tables to stdout, progress to stderr, writes <out>/report.json and <out>/pr_<source>.png.
int runEcsadEdges(const EcsadEdgesOptions& o);

} // namespace smx::eval
