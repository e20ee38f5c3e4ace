// mOSD's label conventions and OSD's scene categories on hand-made data.
#include <smx/evaluator/osd.h>

#include <catch2/catch.hpp>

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
    CHECK(osdCategory("learn0") == "boxes");
    CHECK(osdCategory("learn16.pcd") == "boxes");
    CHECK(osdCategory("/data/osd/learn17.pcd") == "stacked boxes");
    CHECK(osdCategory("learn24") == "stacked boxes");
    CHECK(osdCategory("learn25") == "occluded");
    CHECK(osdCategory("learn32") == "occluded");
    CHECK(osdCategory("learn33") == "cylindric");
    CHECK(osdCategory("learn44") == "cylindric");
    CHECK(osdCategory("learn45").empty());
    CHECK(osdCategory("test15") == "boxes");
    CHECK(osdCategory("test16") == "stacked boxes");
    CHECK(osdCategory("test30") == "occluded");
    CHECK(osdCategory("test31") == "cylindric");
    CHECK(osdCategory("test43.pcd") == "mixed");
    CHECK(osdCategory("test55") == "complex");
    CHECK(osdCategory("test65") == "complex");
    CHECK(osdCategory("test66").empty());
    CHECK(osdCategory("milk_cartoon_all_small_clorox.pcd").empty());
    CHECK(osdCategories().size() == 6);
}
