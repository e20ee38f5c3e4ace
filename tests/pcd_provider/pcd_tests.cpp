// smx_pcd_provider (the PcdProvider's loading): file / folder / glob listing, XYZ / XYZRGB / XYZRGBA, errors.
#include <smx/pcd_provider/pcd_files.h>

#include "../support/temp_dir.h"

#include <pcl/io/pcd_io.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
using smx::pcd_provider::listPcdFiles;
using smx::pcd_provider::loadPcd;

namespace {

struct TempDir : smx::test::TempDir
{
    TempDir() : smx::test::TempDir("smx_pcd_tests") {}
};

template <class P> pcl::PointCloud<P> grid(unsigned w, unsigned h)
{
    pcl::PointCloud<P> c(w, h);
    for (unsigned v = 0; v < h; ++v)
        for (unsigned u = 0; u < w; ++u)
            c[v * w + u].x = float(u), c[v * w + u].y = float(v), c[v * w + u].z = 1.0f;
    return c;
}

} // namespace

TEST_CASE("pcd: XYZ and XYZRGB and XYZRGBA files load with their layout")
{
    TempDir d;
    auto xyz = grid<pcl::PointXYZ>(4, 3);
    auto rgb = grid<pcl::PointXYZRGB>(4, 3);
    for (auto& p : rgb)
        p.r = 10, p.g = 20, p.b = 30;
    auto rgba = grid<pcl::PointXYZRGBA>(12, 1);
    for (auto& p : rgba)
        p.r = 1, p.g = 2, p.b = 3;
    pcl::io::savePCDFileBinary(d.file("a.pcd"), xyz);
    pcl::io::savePCDFileASCII(d.file("b.pcd"), rgb);
    pcl::io::savePCDFileBinaryCompressed(d.file("c.pcd"), rgba);
    pcl::PointCloud<pcl::PointXYZRGBA> out;
    loadPcd(d.file("a.pcd"), out);
    CHECK(out.width == 4);
    CHECK(out.height == 3);
    CHECK(out.at(3, 2).x == 3.0f);
    CHECK(out.at(3, 2).r == 128);
    loadPcd(d.file("b.pcd"), out);
    CHECK(out.height == 3);
    CHECK(int(out.at(1, 1).g) == 20);
    loadPcd(d.file("c.pcd"), out);
    CHECK(out.height == 1);
    CHECK(out.width == 12);
    CHECK(int(out[5].b) == 3);
}

TEST_CASE("pcd: a folder and a glob list their files sorted and a file lists itself")
{
    TempDir d;
    auto c = grid<pcl::PointXYZ>(2, 2);
    for (const char* n : {"f2.pcd", "f10.pcd", "f1.pcd"})
        pcl::io::savePCDFileBinary(d.file(n), c);
    std::ofstream(d.file("notes.txt")) << "not a cloud";
    const std::vector<std::string> sorted{d.file("f1.pcd"), d.file("f10.pcd"), d.file("f2.pcd")};
    CHECK(listPcdFiles(d.path.string()) == sorted);
    CHECK(listPcdFiles(d.file("f*.pcd")) == sorted);
    CHECK(listPcdFiles(d.file("f2.pcd")) == std::vector<std::string>{d.file("f2.pcd")});
}

TEST_CASE("pcd: missing and malformed and field-less files throw naming the file")
{
    TempDir d;
    CHECK_THROWS_WITH(listPcdFiles(d.file("nothing*.pcd")), Catch::Contains("nothing*.pcd"));
    CHECK_THROWS_WITH(listPcdFiles(d.path.string()), Catch::Contains("no .pcd file"));
    pcl::PointCloud<pcl::PointXYZRGBA> out;
    CHECK_THROWS_WITH(loadPcd(d.file("missing.pcd"), out),
                      Catch::Contains("missing.pcd") && Catch::Contains("does not exist"));
    std::ofstream(d.file("bad.pcd")) << "VERSION .7\nFIELDS x y z\nSIZE 4 4\nthis is not a pcd file\n";
    CHECK_THROWS_WITH(loadPcd(d.file("bad.pcd"), out), Catch::Contains("bad.pcd"));
    std::ofstream(d.file("garbage.pcd")) << "garbage\n"; // crashed PCL's reader (no FIELDS line)
    CHECK_THROWS_WITH(loadPcd(d.file("garbage.pcd"), out), Catch::Contains("garbage.pcd"));
    std::ofstream(d.file("empty.pcd")).flush();
    CHECK_THROWS_WITH(loadPcd(d.file("empty.pcd"), out), Catch::Contains("empty.pcd"));
    std::ofstream(d.file("trunc.pcd"))
        << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
           "WIDTH 10\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10\nDATA binary\nabc";
    CHECK_THROWS_WITH(loadPcd(d.file("trunc.pcd"), out), Catch::Contains("trunc.pcd"));
    pcl::PointCloud<pcl::Normal> normals(3, 1);
    pcl::io::savePCDFileASCII(d.file("normals.pcd"), normals);
    CHECK_THROWS_WITH(loadPcd(d.file("normals.pcd"), out),
                      Catch::Contains("normals.pcd") && Catch::Contains("x, y, z"));
}

TEST_CASE("pcd: the shared Kinect cloud loads organized 640x480")
{
    const std::string path = std::string(SMX_DATA_DIR) + "/pcl/milk_cartoon_all_small_clorox.pcd";
    if (!fs::exists(path)) {
        FAIL("missing test data: " << path << " not found (data/pcl/ of the repository)");
    }
    pcl::PointCloud<pcl::PointXYZRGBA> out;
    loadPcd(path, out);
    CHECK(out.width == 640);
    CHECK(out.height == 480);
}
