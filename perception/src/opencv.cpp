#include <smx/perception/opencv.h>

#include <cstring>
#include <stdexcept>

namespace smx::perception {
namespace {

// Mat type for an encoding; throws for an unknown one.
int matType(const std::string& encoding)
{
    if (encoding == "rgb8" || encoding == "bgr8") {
        return CV_8UC3;
    }
    if (encoding == "mono8") {
        return CV_8UC1;
    }
    if (encoding == "mono16") {
        return CV_16UC1;
    }
    if (encoding == "32FC1") {
        return CV_32FC1;
    }
    throw std::invalid_argument("smx::perception: unsupported image encoding '" + encoding
                                + "' (supported: rgb8, bgr8, mono8, mono16, 32FC1)");
}

}  // namespace

cv::Mat toMat(const msg::Image& msg)
{
    const int type = matType(msg.encoding());
    const std::size_t rowBytes = std::size_t(msg.width()) * CV_ELEM_SIZE(type);
    const std::size_t step = msg.step();
    if (msg.height() > 0 && step < rowBytes) {
        throw std::invalid_argument("smx::perception: Image.step is " + std::to_string(step) + " bytes, expected at least "
                                    + std::to_string(rowBytes) + " for width " + std::to_string(msg.width())
                                    + " in encoding '" + msg.encoding() + "'");
    }
    const std::size_t expected = step * msg.height();
    if (msg.data().size() != expected) {
        throw std::invalid_argument("smx::perception: Image.data has " + std::to_string(msg.data().size())
                                    + " bytes, expected step * height = " + std::to_string(step) + " * "
                                    + std::to_string(msg.height()) + " = " + std::to_string(expected)
                                    + " (encoding '" + msg.encoding() + "')");
    }

    cv::Mat mat(int(msg.height()), int(msg.width()), type);
    const std::uint8_t* src = msg.data().data();
    if (step == rowBytes) {
        if (expected > 0) {
            std::memcpy(mat.data, src, expected);
        }
    } else {
        for (int r = 0; r < mat.rows; ++r) {
            std::memcpy(mat.ptr(r), src + r * step, rowBytes);
        }
    }
    return mat;
}

void fromMat(const cv::Mat& mat, const std::string& encoding, msg::Image& msg)
{
    const int type = matType(encoding);
    if (mat.type() != type) {
        throw std::invalid_argument("smx::perception: encoding '" + encoding + "' needs a " + cv::typeToString(type)
                                    + " Mat, got " + cv::typeToString(mat.type()));
    }
    if (mat.dims > 2) {
        throw std::invalid_argument("smx::perception: fromMat needs a 2D Mat, got " + std::to_string(mat.dims)
                                    + " dimensions");
    }

    const std::size_t rowBytes = std::size_t(mat.cols) * mat.elemSize();
    msg.width(std::uint32_t(mat.cols));
    msg.height(std::uint32_t(mat.rows));
    msg.encoding(encoding);
    msg.step(std::uint32_t(rowBytes));
    std::vector<std::uint8_t>& data = msg.data();
    data.resize(rowBytes * mat.rows);
    if (data.empty()) {
        return;
    }
    if (mat.isContinuous()) {
        std::memcpy(data.data(), mat.data, data.size());
    } else {
        for (int r = 0; r < mat.rows; ++r) {
            std::memcpy(data.data() + r * rowBytes, mat.ptr(r), rowBytes);
        }
    }
}

}  // namespace smx::perception
