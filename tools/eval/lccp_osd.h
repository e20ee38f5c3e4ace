// smx eval lccp-osd DIR: the LCCP paper's Table I and Fig. 4 (Stein et al., CVPR 2014, section 4.1
// and appendix B) on the modified Object Segmentation Database, through the real components: for
// every run `smx run scenarios/lccp_osd.yaml` (PcdProvider over DIR -> LccpSegmenter ->
// SegmentationEvaluator, ground truth in mOSD's labels), with the run's settings as --set, until it
// ends by itself (end_when_done); then the evaluator's report.json is read back.
#pragma once

#include <string>
#include <vector>

namespace smx::eval {

struct LccpOsdOptions
{
    std::string dir;                                        // a folder of mOSD .pcd scenes, or a glob
    std::string out = "eval_out/lccp_osd";
    std::vector<std::string> presets = {"P1", "P2"};        // appendix Tab. II
    std::vector<std::string> implementations = {"pcl", "organized"};  // Table I runs, side by side
    double beta = 10;                                       // beta_Thresh of Table I (deg)
    double beta_step = 10;                                  // Fig. 4 sweep 0..180 (0: no sweep)
    std::string sweep_implementation = "organized";         // the implementation of the sweep's runs
    bool pictures = false;                                  // segments and ground truth per scene (first run)
    int domain = -1;                                        // DDS domain of the runs (-1: 150 + pid % 80)
};

// Prints the tables to stdout, progress to stderr; writes <out>/report.json, <out>/fig4.png and each
// run's folder <out>/runs/<name>/ (run.log, the evaluator's report.json and pictures).
int runLccpOsd(const LccpOsdOptions& o);

}  // namespace smx::eval
