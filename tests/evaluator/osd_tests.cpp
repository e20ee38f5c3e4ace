// mOSD's label conventions and OSD's scene categories on hand-made data.
#include <smx/evaluator/osd.h>

#include <catch2/catch.hpp>

#include <utility>

using namespace smx::evaluator;

TEST_CASE("osd: objects are label / 10, parts every label from 10, the table and no depth background")
{
    // 0 no depth, 1 and 3 table parts, 20 21 one object in two pieces, 30 another, 45 a fourth's part
    const Labels osd = {0, 1, 3, 20, 21, 21, 30, 45};
    CHECK(osdObjects(osd) == Labels{0, 0, 0, 2, 2, 2, 3, 4});
    CHECK(osdParts(osd) == Labels{0, 0, 0, 20, 21, 21, 30, 45});
    // The object split in two is one region of the objects ground truth and two of the parts: a
    // segmentation with the pieces apart is perfect for the parts, over-segmented for the objects.
    const Labels seg = {0, 7, 7, 1, 2, 2, 3, 4};
    CHECK(evaluateSegmentation(osdParts(osd), seg).wov == Approx(1.0));
    const SegmentationScores objects = evaluateSegmentation(osdObjects(osd), seg);
    CHECK(objects.gt_region_count == 3);
    CHECK(objects.wov < 1.0);
}

TEST_CASE("osd: scene categories from the scene names, as OSD's README numbers them")
{
    // Scene (name, file or path) and its category; "" is none.
    const std::pair<const char*, const char*> scenes[] = {{"learn0", "boxes"},
                                                          {"learn16.pcd", "boxes"},
                                                          {"/data/osd/learn17.pcd", "stacked boxes"},
                                                          {"learn24", "stacked boxes"},
                                                          {"learn25", "occluded"},
                                                          {"learn32", "occluded"},
                                                          {"learn33", "cylindric"},
                                                          {"learn44", "cylindric"},
                                                          {"learn45", ""},
                                                          {"test15", "boxes"},
                                                          {"test16", "stacked boxes"},
                                                          {"test30", "occluded"},
                                                          {"test31", "cylindric"},
                                                          {"test43.pcd", "mixed"},
                                                          {"test55", "complex"},
                                                          {"test65", "complex"},
                                                          {"test66", ""},
                                                          {"milk_cartoon_all_small_clorox.pcd", ""}};
    for (const auto& [scene, category] : scenes) {
        INFO(scene);
        CHECK(osdCategory(scene) == category);
    }
    CHECK(osdCategories().size() == 6);
}
