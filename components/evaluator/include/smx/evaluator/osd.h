// The Object Segmentation Database's conventions (Richtsfeld et al., OSD-0.2; mOSD as rectified by
// S. Alexandrov in PCL's data repository, segmentation/mOSD, whose README defines them), on plain
// label vectors: the two ground truths of the LCCP paper's Table I and the scene categories.
#pragma once

#include <smx/evaluator/measures.h>

#include <string>
#include <vector>

namespace smx::evaluator {

// mOSD labels: 0 no depth, 1-9 (parts of) the table, 10k .. 10k+9 the parts of object k (a severely
// occluded object split into disjoint pieces has one label per piece).
// Objects ground truth: label / 10 for labels >= 10 (the original OSD's objects); table and no depth 0.
Labels osdObjects(const Labels& osd);
// Parts ground truth: every label >= 10 its own region; table and no depth 0.
Labels osdParts(const Labels& osd);

// The category of an OSD scene by its name ("learn12", "learn12.pcd", "test50.pcd", a path to one),
// as OSD's README lists them: learn 0-16 / test 0-15 "boxes", learn 17-24 / test 16-23 "stacked boxes",
// learn 25-32 / test 24-30 "occluded", learn 33-44 / test 31-42 "cylindric", test 43-54 "mixed",
// test 55-65 "complex". Empty for any other name.
std::string osdCategory(const std::string& sceneName);
// The categories in that order.
const std::vector<std::string>& osdCategories();

} // namespace smx::evaluator
