#include <smx/evaluator/osd.h>

#include <filesystem>
#include <regex>

namespace smx::evaluator {

Labels osdObjects(const Labels& osd)
{
    Labels out(osd.size());
    for (size_t i = 0; i < osd.size(); ++i)
        out[i] = osd[i] >= 10 ? osd[i] / 10 : 0;  // mOSD README: "dividing remaining labels by 10"
    return out;
}

Labels osdParts(const Labels& osd)
{
    Labels out(osd.size());
    for (size_t i = 0; i < osd.size(); ++i)
        out[i] = osd[i] >= 10 ? osd[i] : 0;
    return out;
}

const std::vector<std::string>& osdCategories()
{
    static const std::vector<std::string> k = {"boxes", "stacked boxes", "occluded", "cylindric", "mixed", "complex"};
    return k;
}

std::string osdCategory(const std::string& sceneName)
{
    const std::string stem = std::filesystem::path(sceneName).stem().string();
    static const std::regex re("^(learn|test)([0-9]+)$");
    std::smatch m;
    if (!std::regex_match(stem, m, re)) return {};
    const int n = std::stoi(m[2].str());
    struct Range
    {
        int from, to;
        const char* category;
    };
    // OSD-0.2's README (quoted in mOSD's): the learn and test sets' scene numbers per category.
    static const std::vector<Range> learn = {{0, 16, "boxes"}, {17, 24, "stacked boxes"}, {25, 32, "occluded"},
                                             {33, 44, "cylindric"}};
    static const std::vector<Range> test = {{0, 15, "boxes"},      {16, 23, "stacked boxes"}, {24, 30, "occluded"},
                                            {31, 42, "cylindric"}, {43, 54, "mixed"},         {55, 65, "complex"}};
    for (const Range& r : m[1].str() == "learn" ? learn : test)
        if (n >= r.from && n <= r.to) return r.category;
    return {};
}

} // namespace smx::evaluator
