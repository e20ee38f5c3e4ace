// smx eval ecsad-pose: section 6.2 of Jørgensen, Buch, Kraft on simulated scenes with known poses: an
// object (L block, T block, chamfered block or box; its whole surface as the model) on a table behind 0-3
// occluders, seen by a Kinect-like view; the edge variant and the surface variant of the pose estimation
// (and optionally PCL's FPFH reference); the recognition rate (within 12 deg and 5 mm, symmetries
// allowed) against occlusion, and the time a pose takes.
#pragma once

#include <string>
#include <vector>

namespace smx::eval {

struct EcsadPoseOptions
{
    unsigned seed = 1;     // scene i is drawn from seed * 1000 + i
    int scenes = 24;       // occluders cycle 0, 1, 2, 3; object kinds cycle too
    std::string sensor = "kinect"; // of the simulated scenes: kinect, stereo or laser (Mian et al.'s data)
    int milk_scenes = 20;  // the milk carton behind a virtual occluder (0: none)
    bool surface = true;   // also the surface variant (ECSAD at every point)
    bool fpfh = false;     // also PCL's SampleConsensusPrerejective with FPFH (slow)
    // > 0: also the edge variant with the scene's table plane removed first, within this distance (m)
    float remove_plane = 0.005f;
    std::string forest = "config/models/ecsad_edges.yml.gz";
    std::string out = "eval_out/ecsad_pose";
    // When set: only write the integration test's data there: box_model.pcd (a 12 x 6 x 6 cm box, its
    // whole surface sampled at 2 mm, centred) and box_scene.pcd (those points moved onto a table beside
    // another box, in a camera frame 0.6 m away).
    std::string write_test_scene;
    // --freeform (issue 29): Mian-style scenes of 4-5 free-form objects (data/meshes/) touching each other,
    // `scenes` of them per sensor in `sensors`; ours (edges and surface, verified) against PCL's FPFH +
    // SampleConsensusPrerejective and PPFRegistration, per object instance.
    bool freeform = false;
    std::vector<std::string> sensors = {"laser", "kinect"};
    std::string meshes = "data/meshes";
    bool quick = false; // --freeform: 3 scenes (unless --scenes), laser-like only (unless --sensors)
};

// Prints the table to stdout (--freeform: its tables, recognition_freeform_<sensor>.png), progress to stderr, writes <out>/report.json and <out>/recognition.png.
int runEcsadPose(const EcsadPoseOptions& o);

} // namespace smx::eval
