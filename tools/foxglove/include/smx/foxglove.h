// Foxglove views of smx messages: the CDR of an smx message (as `smx record` stores it) turned into the
// CDR of the Foxglove schema that Foxglove's 3D and image panels draw without an extension:
//   smx::msg::PointCloud, smx::msg::LabeledPointCloud -> foxglove::PointCloud
//   smx::msg::Image                                   -> foxglove::RawImage
//   smx::msg::HandPose (palm), smx::msg::ObjectPose (placement) -> foxglove::PoseInFrame
// Schemas are the OMG IDL of Foxglove's published schemas (foxglove/schemas, omgidl); messages are
// XCDR1 little endian with the 4-byte encapsulation header, as smx's own. Plain data: no DDS here.
//
// In an MCAP file a view is a channel of its own: topic "<smx topic>/foxglove", encoding "cdr",
// metadata {"smx_foxglove_of": "<smx topic>"}; `smx replay` does not publish such channels.
#pragma once

#include <smx/mcap.h>

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx::foxglove {

// A message that cannot be converted: the text says what is wrong with it (sizes, truncation, ...).
class ConvertError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

inline constexpr const char* kViewTopicSuffix = "/foxglove";
inline constexpr const char* kViewOfKey = "smx_foxglove_of"; // channel metadata: the smx topic it shows

// "foxglove::PointCloud", "foxglove::RawImage", "foxglove::PoseInFrame"; empty when the smx type has no view.
std::string viewSchemaName(const std::string& smxType);
// The omgidl text of a view schema (self-contained: every type it uses, in module foxglove).
const std::string& viewSchemaText(const std::string& schemaName);
std::string viewTopic(const std::string& smxTopic);
// True for a channel that is a Foxglove view (its metadata, or a foxglove:: schema).
bool isViewChannel(const mcap::Channel& channel, const std::string& schemaName);

// Counts of one cloud conversion.
struct CloudCounts
{
    uint64_t points = 0;  // in the smx message
    uint64_t dropped = 0; // with a NaN or infinite coordinate: not in the view
};

// The view of one smx message (its CDR with the encapsulation header). Throws ConvertError.
std::vector<uint8_t> convert(const std::string& smxType, const uint8_t* cdr, size_t size,
                             CloudCounts* counts = nullptr);

// The colour a LabeledPointCloud point of `label` gets in the view: label 0 grey (128,128,128), every
// other label its own hue (golden-ratio steps round the colour wheel), so that neighbouring labels differ;
// labels 1 to 1024 have 1024 different colours.
struct Rgb
{
    uint8_t r = 0, g = 0, b = 0;
};
Rgb labelColour(uint32_t label);

// Adds view channels to an MCAP file being written, next to the smx channels. Not thread-safe: call
// under the lock that guards the writer.
class ViewChannels
{
  public:
    explicit ViewChannels(mcap::Writer& writer) : writer_(writer) {}
    // The view channel of an smx channel (added with its schema the first time); nullopt when the type has none.
    std::optional<uint16_t> add(const std::string& smxTopic, const std::string& smxType);

  private:
    mcap::Writer& writer_;
    std::map<std::string, uint16_t> schemas_; // view schema name -> id
};

} // namespace smx::foxglove
