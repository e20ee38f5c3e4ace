// A trained recognizer in one file: the objects' names, the cue, the forest (section III-H) and the training
// instances kept for the pose (section V). Written by `smx eval multiview --write-model`, read by the
// ObjectRecognizer component.
#pragma once

#include <smx/multiview/forest.h>
#include <smx/multiview/instance_pose.h>
#include <smx/multiview/relations.h>

#include <string>
#include <vector>

namespace smx::multiview {

struct RecognitionModel
{
    std::vector<std::string> objects; // label -> name
    std::vector<Eigen::Vector3f> centres; // label -> its centre in its own frame (empty: not known), to compare poses
    Cue cue = Cue::Combined;
    ObjectForest forest;
    std::vector<Instance> instances;
    std::string provenance; // how it was trained (lightings, samples, seed)
};

// OpenCV FileStorage (YAML; gzip when the name ends in .gz). saveModel throws std::logic_error for an
// untrained forest; loadModel std::runtime_error "<path>: <what is wrong>".
void saveModel(const std::string& path, const RecognitionModel& model);
RecognitionModel loadModel(const std::string& path);

} // namespace smx::multiview
