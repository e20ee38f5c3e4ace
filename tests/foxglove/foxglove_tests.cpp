// Foxglove views of smx messages on plain data: the CDR of foxglove::PointCloud, RawImage and
// PoseInFrame read back field by field, NaN points dropped, label colours, the schemas, bad messages.
#include "samples.h"

#include <smx/foxglove.h>

#include <catch2/catch.hpp>

#include <cstring>
#include <set>
#include <string>
#include <unistd.h>

using namespace smx;
using namespace smx::foxglove;
using namespace smx::foxglove::testing;

namespace {

// XCDR1 little endian after the 4-byte encapsulation header, as the Foxglove view is written.
struct Reader
{
    const std::vector<uint8_t>& b;
    size_t at = 4;
    template <class T> T get()
    {
        at += (sizeof(T) - (at - 4) % sizeof(T)) % sizeof(T);
        REQUIRE(at + sizeof(T) <= b.size());
        T v;
        std::memcpy(&v, b.data() + at, sizeof(T));
        at += sizeof(T);
        return v;
    }
    std::string str()
    {
        const uint32_t n = get<uint32_t>();
        REQUIRE(n >= 1);
        REQUIRE(at + n <= b.size());
        REQUIRE(b[at + n - 1] == 0);
        std::string s(reinterpret_cast<const char*>(b.data() + at), n - 1);
        at += n;
        return s;
    }
};

struct Field
{
    std::string name;
    uint32_t offset, type;
};

void checkTimeAndFrame(Reader& r, uint64_t seq, const std::string& frame)
{
    const uint64_t ns = uint64_t(kStampNs) + seq;
    CHECK(r.get<uint32_t>() == uint32_t(ns / 1000000000));
    CHECK(r.get<uint32_t>() == uint32_t(ns % 1000000000));
    CHECK(r.str() == frame);
}

std::vector<double> readPose(Reader& r)
{
    std::vector<double> p(7);
    for (double& v : p)
        v = r.get<double>();
    return p;
}

struct CloudView
{
    uint32_t stride = 0;
    std::vector<Field> fields;
    std::vector<uint8_t> data;
};

CloudView readCloud(const std::vector<uint8_t>& cdr, uint64_t seq)
{
    Reader r{cdr};
    checkTimeAndFrame(r, seq, "camera");
    CHECK(readPose(r) == std::vector<double>{0, 0, 0, 0, 0, 0, 1});
    CloudView v;
    v.stride = r.get<uint32_t>();
    const uint32_t nf = r.get<uint32_t>();
    for (uint32_t i = 0; i < nf; ++i) {
        Field f;
        f.name = r.str();
        f.offset = r.get<uint32_t>();
        f.type = r.get<uint32_t>();
        v.fields.push_back(f);
    }
    const uint32_t n = r.get<uint32_t>();
    REQUIRE(r.at + n == cdr.size()); // the data is the last thing in the message
    v.data.assign(cdr.begin() + long(r.at), cdr.end());
    return v;
}

std::vector<std::string> fieldText(const CloudView& v)
{
    std::vector<std::string> s;
    for (const Field& f : v.fields)
        s.push_back(f.name + "@" + std::to_string(f.offset) + ":" + std::to_string(f.type));
    return s;
}

} // namespace

TEST_CASE("a PointCloud's view: its finite points in order with their colours, NaN and infinite points dropped")
{
    const msg::PointCloud c = cloud(5, 8, 4);
    const std::vector<uint8_t> in = cdrOf(c);
    CloudCounts counts;
    const std::vector<uint8_t> out = convert("smx::msg::PointCloud", in.data(), in.size(), &counts);
    const CloudView v = readCloud(out, 5);
    CHECK(v.stride == 16);
    // NumericType: UINT8 1, FLOAT32 7.
    CHECK(fieldText(v) ==
          std::vector<std::string>{"x@0:7", "y@4:7", "z@8:7", "red@12:1", "green@13:1", "blue@14:1", "alpha@15:1"});
    size_t k = 0, invalid = 0;
    for (size_t i = 0; i < 32; ++i) {
        if (invalidPoint(i)) {
            ++invalid;
            continue;
        }
        INFO("cloud point " << i << ", view point " << k);
        REQUIRE((k + 1) * 16 <= v.data.size());
        float p[3];
        std::memcpy(p, v.data.data() + 16 * k, 12);
        for (size_t j = 0; j < 3; ++j) {
            CHECK(p[j] == c.xyz()[3 * i + j]);
            CHECK(v.data[16 * k + 12 + j] == c.rgb()[3 * i + j]);
        }
        CHECK(v.data[16 * k + 15] == 255);
        ++k;
    }
    CHECK(v.data.size() == 16 * k);
    CHECK(counts.points == 32);
    CHECK(counts.dropped == invalid);
    CHECK(invalid == 11); // 0, 5, 7, 10, 14, 15, 20, 21, 25, 28, 30
}

TEST_CASE("a LabeledPointCloud's view: colour by label (0 grey), the label kept as field label UINT32")
{
    const msg::LabeledPointCloud c = labeledCloud(2, 8, 4);
    const std::vector<uint8_t> in = cdrOf(c);
    const CloudView v = readCloud(convert("smx::msg::LabeledPointCloud", in.data(), in.size()), 2);
    CHECK(v.stride == 20);
    CHECK(fieldText(v).back() == "label@16:5"); // UINT32
    CHECK(v.fields.size() == 8);
    size_t k = 0, unlabelled = 0;
    for (size_t i = 0; i < 32; ++i) {
        if (invalidPoint(i)) continue;
        INFO("cloud point " << i);
        const uint8_t* p = v.data.data() + 20 * k;
        float x;
        std::memcpy(&x, p, 4);
        CHECK(x == c.xyz()[3 * i]);
        uint32_t label;
        std::memcpy(&label, p + 16, 4);
        CHECK(label == c.labels()[i]);
        const Rgb want = labelColour(label);
        CHECK(int(p[12]) == int(want.r));
        CHECK(int(p[13]) == int(want.g));
        CHECK(int(p[14]) == int(want.b));
        CHECK(p[15] == 255);
        if (label == 0) ++unlabelled;
        ++k;
    }
    CHECK(v.data.size() == 20 * k);
    CHECK(unlabelled == 2); // points 11 and 22
}

TEST_CASE("label colours: 0 grey, labels 1 to 1024 each its own colour, none grey")
{
    const Rgb zero = labelColour(0);
    CHECK((zero.r == 128 && zero.g == 128 && zero.b == 128));
    std::set<uint32_t> seen;
    for (uint32_t l = 1; l <= 1024; ++l) {
        const Rgb c = labelColour(l);
        const uint32_t key = uint32_t(c.r) << 16 | uint32_t(c.g) << 8 | c.b;
        INFO("label " << l);
        CHECK(seen.insert(key).second);
        CHECK(key != 0x808080u);
    }
    // Neighbouring labels (segments next to each other often are) differ clearly.
    for (uint32_t l = 1; l < 300; ++l) {
        const Rgb a = labelColour(l), b = labelColour(l + 1);
        CHECK(std::abs(int(a.r) - int(b.r)) + std::abs(int(a.g) - int(b.g)) + std::abs(int(a.b) - int(b.b)) > 100);
    }
}

TEST_CASE("an Image's view: a RawImage with the same size, encoding, step and bytes")
{
    const msg::Image m = image(3);
    const std::vector<uint8_t> in = cdrOf(m);
    const std::vector<uint8_t> out = convert("smx::msg::Image", in.data(), in.size());
    Reader r{out};
    checkTimeAndFrame(r, 3, "camera");
    CHECK(r.get<uint32_t>() == 4);
    CHECK(r.get<uint32_t>() == 3);
    CHECK(r.str() == "rgb8");
    CHECK(r.get<uint32_t>() == 12);
    REQUIRE(r.get<uint32_t>() == 36);
    CHECK(std::vector<uint8_t>(out.begin() + long(r.at), out.end()) == m.data());
}

TEST_CASE("pose views: HandPose's palm and ObjectPose's placement as PoseInFrame")
{
    const std::vector<double> one{1.1, 1.2, 1.3, 0.5, -0.5, 0.5, -0.5}, two{2.1, 2.2, 2.3, 0.5, -0.5, 0.5, -0.5};
    {
        const std::vector<uint8_t> in = cdrOf(handPose(4));
        const std::vector<uint8_t> out = convert("smx::msg::HandPose", in.data(), in.size());
        Reader r{out};
        checkTimeAndFrame(r, 4, "world");
        CHECK(readPose(r) == one);
        CHECK(r.at == out.size());
    }
    {
        const std::vector<uint8_t> in = cdrOf(objectPose(6));
        const std::vector<uint8_t> out = convert("smx::msg::ObjectPose", in.data(), in.size());
        Reader r{out};
        checkTimeAndFrame(r, 6, "world");
        CHECK(readPose(r) == two);
        CHECK(r.at == out.size());
    }
}

TEST_CASE("the view schemas: Foxglove's names and types, self-contained OMG IDL")
{
    CHECK(viewSchemaName("smx::msg::PointCloud") == "foxglove::PointCloud");
    CHECK(viewSchemaName("smx::msg::LabeledPointCloud") == "foxglove::PointCloud");
    CHECK(viewSchemaName("smx::msg::Image") == "foxglove::RawImage");
    CHECK(viewSchemaName("smx::msg::HandPose") == "foxglove::PoseInFrame");
    CHECK(viewSchemaName("smx::msg::ObjectPose") == "foxglove::PoseInFrame");
    CHECK(viewSchemaName("smx::msg::GraspCommand").empty()); // two poses: which one is not for us to say
    CHECK(viewSchemaName("smx::msg::Payload").empty());
    const std::string& pc = viewSchemaText("foxglove::PointCloud");
    CHECK(pc.find("module foxglove {") != std::string::npos);
    for (const char* s :
         {"struct Time", "enum NumericType", "struct PackedElementField", "struct Pose", "struct PointCloud"})
        CHECK(pc.find(s) != std::string::npos);
    CHECK(pc.find("#include") == std::string::npos);
    CHECK(viewSchemaText("foxglove::RawImage").find("struct RawImage") != std::string::npos);
    CHECK(viewSchemaText("foxglove::PoseInFrame").find("struct PoseInFrame") != std::string::npos);
    CHECK_THROWS_AS(viewSchemaText("foxglove::Grid"), ConvertError);
    CHECK(viewTopic("/camera/points") == "/camera/points/foxglove");
    mcap::Channel smxChannel{0, 1, "/camera/points", "cdr", {{"smx_type", "smx::msg::PointCloud"}}};
    mcap::Channel view{1, 2, "/camera/points/foxglove", "cdr", {{kViewOfKey, "/camera/points"}}};
    CHECK_FALSE(isViewChannel(smxChannel, "smx::msg::PointCloud"));
    CHECK(isViewChannel(view, "foxglove::PointCloud"));
    CHECK(isViewChannel(mcap::Channel{2, 2, "/other", "cdr", {}}, "foxglove::PointCloud"));
}

TEST_CASE("bad messages are refused with what is wrong, never read past their end")
{
    const std::vector<uint8_t> good = cdrOf(labeledCloud());
    SECTION("every truncation")
    {
        for (size_t n = 0; n < good.size(); ++n) {
            INFO(n << " of " << good.size() << " bytes");
            CHECK_THROWS_AS(convert("smx::msg::LabeledPointCloud", good.data(), n), ConvertError);
        }
    }
    SECTION("sizes that do not match width and height")
    {
        msg::PointCloud c = cloud();
        c.width(9);
        const std::vector<uint8_t> in = cdrOf(c);
        CHECK_THROWS_WITH(convert("smx::msg::PointCloud", in.data(), in.size()),
                          "xyz has 96 floats, 3 * width * height is 108");
        msg::LabeledPointCloud l = labeledCloud();
        l.labels().pop_back();
        const std::vector<uint8_t> lin = cdrOf(l);
        CHECK_THROWS_WITH(convert("smx::msg::LabeledPointCloud", lin.data(), lin.size()),
                          "labels has 31 entries, width * height is 32");
        msg::Image im = image();
        im.step(13);
        const std::vector<uint8_t> iin = cdrOf(im);
        CHECK_THROWS_WITH(convert("smx::msg::Image", iin.data(), iin.size()), "data has 36 bytes, step * height is 39");
    }
    SECTION("not little-endian CDR")
    {
        std::vector<uint8_t> be = good;
        be[1] = 0x00;
        CHECK_THROWS_WITH(convert("smx::msg::LabeledPointCloud", be.data(), be.size()),
                          Catch::Contains("not little-endian CDR"));
    }
    SECTION("a type without a view")
    {
        CHECK_THROWS_WITH(convert("smx::msg::Payload", good.data(), good.size()),
                          "smx::msg::Payload has no Foxglove view");
    }
}

TEST_CASE("view channels in an MCAP file: one schema per view type, a channel per smx topic with its metadata")
{
    const std::string path = "/tmp/smx_foxglove_test_" + std::to_string(::getpid()) + ".mcap";
    {
        mcap::Writer w(path);
        ViewChannels views(w);
        CHECK(views.add("/a", "smx::msg::PointCloud") == 0);
        CHECK(views.add("/b", "smx::msg::LabeledPointCloud") == 1);
        CHECK(views.add("/c", "smx::msg::Image") == 2);
        CHECK_FALSE(views.add("/d", "smx::msg::Payload"));
        w.close();
    }
    const mcap::FileSummary s = mcap::read(path);
    REQUIRE(s.schemas.size() == 2);
    CHECK(s.schemas.at(1).name == "foxglove::PointCloud");
    CHECK(s.schemas.at(1).encoding == "omgidl");
    CHECK(s.schemas.at(2).name == "foxglove::RawImage");
    REQUIRE(s.channels.size() == 3);
    CHECK(s.channels.at(1).topic == "/b/foxglove");
    CHECK(s.channels.at(1).schemaId == 1);
    CHECK(s.channels.at(1).messageEncoding == "cdr");
    CHECK(s.channels.at(1).metadata.at(kViewOfKey) == "/b");
    std::remove(path.c_str());
}
