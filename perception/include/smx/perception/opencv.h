// Conversions between smx image messages and OpenCV matrices.
#pragma once

#include <smx/msg/types.h>

#include <opencv2/core.hpp>

#include <string>

namespace smx::perception {

// Encodings and their Mat types: rgb8, bgr8 -> CV_8UC3; mono8 -> CV_8UC1; mono16 -> CV_16UC1; 32FC1 -> CV_32FC1.
// Pixels are copied as they are: no colour conversion, so an rgb8 Mat holds its channels in R, G, B order
// (use cv::cvtColor for OpenCV's usual BGR). Multi-byte pixels are in host byte order.

// Copies an image into a new continuous Mat; honours msg.step (row padding).
// Throws std::invalid_argument for an unknown encoding, a step shorter than a row, or data.size() != step * height.
cv::Mat toMat(const msg::Image& msg);

// Copies a Mat (continuous or not, e.g. an ROI) into msg: width, height, encoding, step (packed rows) and data.
// The header is left untouched. Throws std::invalid_argument for an unknown encoding or a Mat type that does
// not match it.
void fromMat(const cv::Mat& mat, const std::string& encoding, msg::Image& msg);

}  // namespace smx::perception
