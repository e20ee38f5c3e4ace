// MCAP files (https://mcap.dev/spec, major version 0), written and read by smx's own code: chunked,
// uncompressed records with CRC32s, message indexes, and a summary section (schemas, channels,
// statistics, chunk indexes) with summary offsets, so that standard MCAP tools open the files.
// Plain data: no DDS here. smx records messages as encoding "cdr" with their IDL as schema ("omgidl").
#pragma once

#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx::mcap {

// A file that cannot be written or read; the message names the file and, when reading, the offset.
class McapError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

struct Schema
{
    uint16_t id = 0;
    std::string name;
    std::string encoding; // e.g. "omgidl"
    std::string data;     // e.g. the IDL text
};

struct Channel
{
    uint16_t id = 0;
    uint16_t schemaId = 0;
    std::string topic;
    std::string messageEncoding; // e.g. "cdr"
    std::map<std::string, std::string> metadata;
};

struct Message
{
    uint16_t channelId = 0;
    uint32_t sequence = 0;
    uint64_t logTime = 0;     // ns
    uint64_t publishTime = 0; // ns
    std::vector<uint8_t> data;
};

struct Statistics
{
    uint64_t messageCount = 0;
    uint16_t schemaCount = 0;
    uint32_t channelCount = 0;
    uint32_t chunkCount = 0;
    uint64_t messageStartTime = 0, messageEndTime = 0;
    std::map<uint16_t, uint64_t> channelMessageCounts;
};

struct WriterOptions
{
    std::string profile;           // "" : none of the well-known profiles
    std::string library = "smx";   // who wrote the file
    uint64_t chunkSize = 4 << 20;  // a chunk is closed once its records exceed this many bytes
};

class Writer
{
  public:
    // Creates (truncates) the file; throws McapError naming it when it cannot.
    explicit Writer(const std::string& path, WriterOptions options = {});
    ~Writer(); // close(), errors swallowed
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
    uint16_t addChannel(uint16_t schemaId, const std::string& topic, const std::string& messageEncoding,
                        const std::map<std::string, std::string>& metadata = {});
    void write(uint16_t channelId, uint32_t sequence, uint64_t logTime, uint64_t publishTime, const uint8_t* data,
               size_t size);
    // The last chunk, the summary and the footer; the file is complete afterwards. Idempotent.
    // Nothing after a failed write (see salvage()).
    void close();
    // After a failed write (disk full, file size limit; the McapError says which): cuts the file
    // back to the last record that reached the disk whole and ends it there (Data End, then a Footer
    // without summary), so that it reads up to that point. Returns the messages it holds. Throws
    // McapError when not even that can be written.
    uint64_t salvage();
    bool failed() const { return failed_; }

    const Statistics& statistics() const { return stats_; }

  private:
    struct ChunkIndex
    {
        uint64_t start = 0, end = 0, offset = 0, length = 0, indexLength = 0, size = 0;
        std::map<uint16_t, uint64_t> indexOffsets;
    };
    void put(const std::string& bytes); // to the file, with the running CRC
    void flushChunk();

    std::string path_;
    WriterOptions options_;
    std::ofstream out_;
    uint64_t offset_ = 0;
    uint32_t crc_ = 0; // of everything written so far
    bool inSummary_ = false;
    uint32_t summaryCrc_ = 0; // of everything from the summary section on
    bool closed_ = false;
    std::vector<Schema> schemas_;
    std::vector<Channel> channels_;
    Statistics stats_;
    // The open chunk.
    std::string chunk_;
    uint64_t chunkStart_ = 0, chunkEnd_ = 0;
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunkIndex_; // channel -> (log time, offset)
    std::vector<ChunkIndex> chunks_;
    // Ends of the records written so far (every one a place the file can be cut), with the CRC up to there.
    struct Clean
    {
        uint64_t offset = 0;
        uint32_t crc = 0;
        uint64_t messages = 0;  // in the chunks before it
    };
    std::vector<Clean> clean_;
    uint64_t flushedMessages_ = 0, chunkMessages_ = 0;
    bool failed_ = false;
};

struct FileSummary
{
    std::string profile, library;
    std::map<uint16_t, Schema> schemas;
    std::map<uint16_t, Channel> channels;
    Statistics statistics;  // from the file's Statistics record
    bool hasStatistics = false;
    uint64_t messages = 0;  // counted while reading
};

// Reads a whole file from start to end, checking the magic, every record's bounds and the CRCs
// (chunks, data section, summary); calls `onMessage` for every message, in file order. Throws
// McapError naming the file and offset of the first problem.
FileSummary read(const std::string& path, const std::function<void(const Channel&, const Message&)>& onMessage = {});

} // namespace smx::mcap
