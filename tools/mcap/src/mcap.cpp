#include <smx/mcap.h>

#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <fmt/format.h>

namespace smx::mcap {
namespace {

// Spec, "Magic": 0x89, M, C, A, P, 0x30, \r, \n.
const std::string kMagic("\x89MCAP0\r\n", 8);

enum Op : uint8_t {
    kHeader = 0x01,
    kFooter = 0x02,
    kSchema = 0x03,
    kChannel = 0x04,
    kMessage = 0x05,
    kChunk = 0x06,
    kMessageIndex = 0x07,
    kChunkIndex = 0x08,
    kStatistics = 0x0B,
    kSummaryOffset = 0x0E,
    kDataEnd = 0x0F,
};

uint32_t crc32Of(uint32_t crc, const char* data, size_t n)
{
    return uint32_t(::crc32(crc, reinterpret_cast<const Bytef*>(data), uInt(n)));
}

// Spec, "Serialization": little-endian integers; String and Array/Map with a uint32 byte length.
struct Out
{
    std::string b;
    template <class T> void le(T v)
    {
        for (size_t i = 0; i < sizeof(T); ++i) b.push_back(char((uint64_t(v) >> (8 * i)) & 0xff));
    }
    void str(const std::string& s)
    {
        le<uint32_t>(uint32_t(s.size()));
        b += s;
    }
    void map(const std::map<std::string, std::string>& m)
    {
        Out e;
        for (const auto& [k, v] : m) e.str(k), e.str(v);
        str(e.b);
    }
    template <class V> void idMap(const std::map<uint16_t, V>& m)
    {
        Out e;
        for (const auto& [k, v] : m) e.le<uint16_t>(k), e.le<uint64_t>(uint64_t(v));
        str(e.b);
    }
};

// A record: opcode, uint64 content length, content.
std::string record(uint8_t op, const std::string& content)
{
    Out o;
    o.le<uint8_t>(op);
    o.le<uint64_t>(content.size());
    o.b += content;
    return o.b;
}

std::string schemaRecord(const Schema& s)
{
    Out o;
    o.le<uint16_t>(s.id);
    o.str(s.name);
    o.str(s.encoding);
    o.str(s.data);
    return record(kSchema, o.b);
}

std::string channelRecord(const Channel& c)
{
    Out o;
    o.le<uint16_t>(c.id);
    o.le<uint16_t>(c.schemaId);
    o.str(c.topic);
    o.str(c.messageEncoding);
    o.map(c.metadata);
    return record(kChannel, o.b);
}

} // namespace

Writer::Writer(const std::string& path, WriterOptions options) : path_(path), options_(std::move(options))
{
    out_.open(path, std::ios::binary | std::ios::trunc);
    if (!out_) throw McapError(path + ": cannot create the file: " + std::strerror(errno));
    put(kMagic);
    Out h;
    h.str(options_.profile);
    h.str(options_.library);
    put(record(kHeader, h.b));
    clean_.assign(1, Clean{offset_, crc_, 0});  // the first place to cut: after the Header
}

Writer::~Writer()
{
    try {
        close();
    } catch (...) {
    }
}

void Writer::put(const std::string& bytes)
{
    if (failed_) throw McapError(path_ + ": write after a failed write");
    errno = 0;
    out_.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out_) {
        failed_ = true;
        throw McapError(fmt::format("{}: write failed at offset {}: {}", path_, offset_,
                                    errno ? std::strerror(errno) : "stream error"));
    }
    crc_ = crc32Of(crc_, bytes.data(), bytes.size());
    if (inSummary_) summaryCrc_ = crc32Of(summaryCrc_, bytes.data(), bytes.size());
    offset_ += bytes.size();
    if (!inSummary_) clean_.push_back(Clean{offset_, crc_, flushedMessages_});
}

uint64_t Writer::salvage()
{
    closed_ = true;
    out_.close();  // what is left in its buffer may not reach the disk: the file's size says what did
    struct stat st{};
    if (::stat(path_.c_str(), &st) != 0) throw McapError(path_ + ": " + std::strerror(errno));
    const uint64_t onDisk = uint64_t(st.st_size);
    const int fd = ::open(path_.c_str(), O_WRONLY);
    if (fd < 0) throw McapError(path_ + ": cannot reopen to end it: " + std::strerror(errno));
    // The latest cut first; an earlier one frees more room when the tail does not fit.
    for (auto it = clean_.rbegin(); it != clean_.rend(); ++it) {
        if (it->offset > onDisk || ::ftruncate(fd, off_t(it->offset)) != 0) continue;
        Out de;
        de.le<uint32_t>(it->crc);
        Out f;  // spec, "Footer": no summary section, no summary CRC
        f.le<uint64_t>(0);
        f.le<uint64_t>(0);
        f.le<uint32_t>(0);
        const std::string tail = record(kDataEnd, de.b) + record(kFooter, f.b) + kMagic;
        if (::pwrite(fd, tail.data(), tail.size(), off_t(it->offset)) == ssize_t(tail.size()) && ::fsync(fd) == 0) {
            ::close(fd);
            return it->messages;
        }
    }
    ::close(fd);
    throw McapError(path_ + ": cannot end the file even after its header: " + std::strerror(errno));
}

uint16_t Writer::addSchema(const std::string& name, const std::string& encoding, const std::string& data)
{
    if (schemas_.size() >= 65535) throw McapError(path_ + ": more than 65535 schemas");
    Schema s{uint16_t(schemas_.size() + 1), name, encoding, data}; // spec: id 0 is not a schema
    put(schemaRecord(s)); // before any channel that refers to it
    schemas_.push_back(s);
    stats_.schemaCount = uint16_t(schemas_.size());
    return s.id;
}

uint16_t Writer::addChannel(uint16_t schemaId, const std::string& topic, const std::string& messageEncoding,
                            const std::map<std::string, std::string>& metadata)
{
    if (schemaId > schemas_.size()) throw McapError(path_ + ": channel " + topic + ": no schema " + std::to_string(schemaId));
    if (channels_.size() >= 65535) throw McapError(path_ + ": more than 65535 channels");
    Channel c{uint16_t(channels_.size()), schemaId, topic, messageEncoding, metadata};
    put(channelRecord(c)); // before any chunk with its messages
    channels_.push_back(c);
    stats_.channelCount = uint32_t(channels_.size());
    return c.id;
}

void Writer::write(uint16_t channelId, uint32_t sequence, uint64_t logTime, uint64_t publishTime, const uint8_t* data,
                   size_t size)
{
    if (closed_) throw McapError(path_ + ": write after close");
    if (channelId >= channels_.size()) throw McapError(path_ + ": no channel " + std::to_string(channelId));
    if (chunk_.empty() || logTime < chunkStart_) chunkStart_ = logTime;
    if (chunk_.empty() || logTime > chunkEnd_) chunkEnd_ = logTime;
    chunkIndex_[channelId].emplace_back(logTime, chunk_.size());
    Out m;
    m.le<uint8_t>(kMessage);
    m.le<uint64_t>(2 + 4 + 8 + 8 + size);
    m.le<uint16_t>(channelId);
    m.le<uint32_t>(sequence);
    m.le<uint64_t>(logTime);
    m.le<uint64_t>(publishTime);
    chunk_ += m.b;
    chunk_.append(reinterpret_cast<const char*>(data), size);
    if (stats_.messageCount == 0 || logTime < stats_.messageStartTime) stats_.messageStartTime = logTime;
    if (stats_.messageCount == 0 || logTime > stats_.messageEndTime) stats_.messageEndTime = logTime;
    ++stats_.messageCount;
    ++stats_.channelMessageCounts[channelId];
    ++chunkMessages_;
    if (chunk_.size() >= options_.chunkSize) flushChunk();
}

void Writer::flushChunk()
{
    if (chunk_.empty()) return;
    ChunkIndex ci;
    ci.start = chunkStart_;
    ci.end = chunkEnd_;
    ci.offset = offset_;
    ci.size = chunk_.size();
    Out c; // spec, "Chunk": times, uncompressed size and CRC, compression "", records
    c.le<uint64_t>(chunkStart_);
    c.le<uint64_t>(chunkEnd_);
    c.le<uint64_t>(chunk_.size());
    c.le<uint32_t>(crc32Of(0, chunk_.data(), chunk_.size()));
    c.str("");
    c.le<uint64_t>(chunk_.size());
    std::string head = record(kChunk, c.b + chunk_);
    ci.length = head.size();
    put(head);
    flushedMessages_ += chunkMessages_;
    chunkMessages_ = 0;
    clean_.back().messages = flushedMessages_;
    const uint64_t indexStart = offset_;
    for (const auto& [channel, entries] : chunkIndex_) { // spec, "Message Index": one per channel, after the chunk
        ci.indexOffsets[channel] = offset_;
        Out e;
        for (const auto& [time, at] : entries) e.le<uint64_t>(time), e.le<uint64_t>(at);
        Out mi;
        mi.le<uint16_t>(channel);
        mi.str(e.b);
        put(record(kMessageIndex, mi.b));
    }
    ci.indexLength = offset_ - indexStart;
    chunks_.push_back(ci);
    ++stats_.chunkCount;
    chunk_.clear();
    chunkIndex_.clear();
}

void Writer::close()
{
    if (closed_ || failed_) return;
    closed_ = true;
    flushChunk();
    Out de;
    de.le<uint32_t>(crc_); // spec, "Data End": CRC32 of all bytes before it
    put(record(kDataEnd, de.b));

    // Summary section, grouped by opcode, with a Summary Offset per group.
    const uint64_t summaryStart = offset_;
    inSummary_ = true;
    summaryCrc_ = 0;
    std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;
    auto group = [&](uint8_t op, const std::vector<std::string>& records) {
        if (records.empty()) return;
        const uint64_t start = offset_;
        for (const std::string& r : records) put(r);
        groups.emplace_back(op, start, offset_ - start);
    };
    std::vector<std::string> rs;
    for (const Schema& s : schemas_) rs.push_back(schemaRecord(s));
    group(kSchema, rs);
    rs.clear();
    for (const Channel& c : channels_) rs.push_back(channelRecord(c));
    group(kChannel, rs);
    Out st; // spec, "Statistics"
    st.le<uint64_t>(stats_.messageCount);
    st.le<uint16_t>(stats_.schemaCount);
    st.le<uint32_t>(stats_.channelCount);
    st.le<uint32_t>(0); // attachments
    st.le<uint32_t>(0); // metadata
    st.le<uint32_t>(stats_.chunkCount);
    st.le<uint64_t>(stats_.messageStartTime);
    st.le<uint64_t>(stats_.messageEndTime);
    st.idMap(stats_.channelMessageCounts);
    group(kStatistics, {record(kStatistics, st.b)});
    rs.clear();
    for (const ChunkIndex& ci : chunks_) { // spec, "Chunk Index"
        Out o;
        o.le<uint64_t>(ci.start);
        o.le<uint64_t>(ci.end);
        o.le<uint64_t>(ci.offset);
        o.le<uint64_t>(ci.length);
        o.idMap(ci.indexOffsets);
        o.le<uint64_t>(ci.indexLength);
        o.str("");
        o.le<uint64_t>(ci.size);
        o.le<uint64_t>(ci.size);
        rs.push_back(record(kChunkIndex, o.b));
    }
    group(kChunkIndex, rs);
    const uint64_t summaryOffsetStart = offset_;
    for (const auto& [op, start, length] : groups) {
        Out so;
        so.le<uint8_t>(op);
        so.le<uint64_t>(start);
        so.le<uint64_t>(length);
        put(record(kSummaryOffset, so.b));
    }
    // Footer: its summary CRC covers the summary and summary offset sections and the footer up to
    // and including summary_offset_start.
    Out f;
    f.le<uint64_t>(summaryStart);
    f.le<uint64_t>(summaryOffsetStart);
    Out fh;
    fh.le<uint8_t>(kFooter);
    fh.le<uint64_t>(8 + 8 + 4);
    put(fh.b + f.b); // the summary CRC includes these
    Out tail;
    tail.le<uint32_t>(summaryCrc_);
    put(tail.b + kMagic);
    out_.flush();
    if (!out_) throw McapError(path_ + ": write failed at offset " + std::to_string(offset_));
}

namespace {

// Little-endian fields from a byte range; every read is bounds-checked.
struct In
{
    const char* p;
    const char* end;
    const std::string* file;
    uint64_t base; // file offset of p at construction, for messages
    const char* start;
    [[noreturn]] void fail(const std::string& what) const
    {
        throw McapError(fmt::format("{}: offset {}: {}", *file, base + uint64_t(p - start), what));
    }
    template <class T> T le()
    {
        if (size_t(end - p) < sizeof(T)) fail("record too short");
        uint64_t v = 0;
        for (size_t i = 0; i < sizeof(T); ++i) v |= uint64_t(uint8_t(p[i])) << (8 * i);
        p += sizeof(T);
        return T(v);
    }
    std::string bytes(uint64_t n)
    {
        if (uint64_t(end - p) < n) fail(fmt::format("field of {} bytes runs past its record", n));
        std::string s(p, size_t(n));
        p += n;
        return s;
    }
    std::string str() { return bytes(le<uint32_t>()); }
};

In in(const std::string& content, const std::string& file, uint64_t offset)
{
    return In{content.data(), content.data() + content.size(), &file, offset, content.data()};
}

Schema parseSchema(In r)
{
    Schema s;
    s.id = r.le<uint16_t>();
    s.name = r.str();
    s.encoding = r.str();
    s.data = r.str();
    return s;
}

Channel parseChannel(In r)
{
    Channel c;
    c.id = r.le<uint16_t>();
    c.schemaId = r.le<uint16_t>();
    c.topic = r.str();
    c.messageEncoding = r.str();
    const std::string m = r.str();
    In e{m.data(), m.data() + m.size(), r.file, r.base, m.data()};
    while (e.p < e.end) {
        std::string k = e.str();
        c.metadata[k] = e.str();
    }
    return c;
}

Message parseMessage(In r)
{
    Message m;
    m.channelId = r.le<uint16_t>();
    m.sequence = r.le<uint32_t>();
    m.logTime = r.le<uint64_t>();
    m.publishTime = r.le<uint64_t>();
    m.data.assign(r.p, r.end);
    return m;
}

} // namespace

FileSummary read(const std::string& path, const std::function<void(const Channel&, const Message&)>& onMessage)
{
    std::ifstream f(path, std::ios::binary);
    if (!f) throw McapError(path + ": cannot open: " + std::strerror(errno));
    f.seekg(0, std::ios::end);
    const uint64_t size = uint64_t(f.tellg());
    f.seekg(0);
    if (size < 2 * kMagic.size() + 9 + 9 + 20) throw McapError(fmt::format("{}: {} bytes: too short for an MCAP file", path, size));
    std::string magic(8, '\0');
    f.read(magic.data(), 8);
    if (magic != kMagic) throw McapError(path + ": offset 0: not an MCAP file (no magic)");
    f.seekg(std::streamoff(size - 8));
    f.read(magic.data(), 8);
    if (magic != kMagic) throw McapError(fmt::format("{}: offset {}: no trailing magic (file truncated?)", path, size - 8));

    FileSummary out;
    uint64_t offset = 8;
    uint32_t crc = crc32Of(0, kMagic.data(), kMagic.size());
    bool dataEnded = false;
    uint64_t summaryStart = 0;
    uint32_t summaryCrc = 0;
    f.seekg(8);
    auto deliver = [&](const Message& m, uint64_t at) {
        auto ch = out.channels.find(m.channelId);
        if (ch == out.channels.end())
            throw McapError(fmt::format("{}: offset {}: message on channel {}, which no Channel record defined before",
                                        path, at, m.channelId));
        ++out.messages;
        if (onMessage) onMessage(ch->second, m);
    };
    while (offset < size - 8) {
        char head[9];
        if (size - 8 - offset < 9 || !f.read(head, 9))
            throw McapError(fmt::format("{}: offset {}: record header runs past the end", path, offset));
        const uint8_t op = uint8_t(head[0]);
        uint64_t length = 0;
        for (int i = 0; i < 8; ++i) length |= uint64_t(uint8_t(head[1 + i])) << (8 * i);
        if (length > size - 8 - offset - 9)
            throw McapError(fmt::format("{}: offset {}: record 0x{:02x} of {} bytes runs past the end", path, offset, op, length));
        std::string content(size_t(length), '\0');
        f.read(content.data(), std::streamsize(length));
        const uint64_t at = offset;
        In r = in(content, path, at + 9);
        if (op == kDataEnd) {
            const uint32_t stored = r.le<uint32_t>();
            if (stored != 0 && stored != crc)
                throw McapError(fmt::format("{}: offset {}: data section CRC {:08x}, computed {:08x}", path, at, stored, crc));
            dataEnded = true;
        }
        if (dataEnded && op != kDataEnd && summaryStart == 0) {
            summaryStart = at;
            summaryCrc = 0;
        }
        if (summaryStart != 0) {
            // The summary CRC runs through the footer's summary_offset_start field.
            summaryCrc = crc32Of(summaryCrc, head, 9);
            summaryCrc = crc32Of(summaryCrc, content.data(), op == kFooter ? std::min<size_t>(16, content.size()) : content.size());
        }
        crc = crc32Of(crc32Of(crc, head, 9), content.data(), content.size());
        offset += 9 + length;
        switch (op) {
        case kHeader:
            out.profile = r.str();
            out.library = r.str();
            break;
        case kSchema:
            if (!dataEnded) {
                Schema s = parseSchema(r);
                if (s.id != 0) out.schemas[s.id] = s;
            }
            break;
        case kChannel:
            if (!dataEnded) {
                Channel c = parseChannel(r);
                out.channels[c.id] = c;
            }
            break;
        case kMessage: deliver(parseMessage(r), at); break;
        case kChunk: {
            r.le<uint64_t>(); // message start and end time
            r.le<uint64_t>();
            const uint64_t uncompressed = r.le<uint64_t>();
            const uint32_t chunkCrc = r.le<uint32_t>();
            const std::string compression = r.str();
            if (!compression.empty())
                r.fail("chunk compression '" + compression + "' is not supported (smx writes uncompressed chunks)");
            const uint64_t n = r.le<uint64_t>();
            const uint64_t recordsAt = at + 9 + uint64_t(r.p - content.data());
            const std::string records = r.bytes(n);
            if (n != uncompressed) r.fail(fmt::format("chunk records are {} bytes, its header says {}", n, uncompressed));
            if (chunkCrc != 0 && crc32Of(0, records.data(), records.size()) != chunkCrc)
                throw McapError(fmt::format("{}: offset {}: chunk CRC mismatch", path, at));
            In c = in(records, path, recordsAt);
            while (c.p < c.end) {
                const uint64_t innerAt = c.base + uint64_t(c.p - c.start);
                const uint8_t iop = c.le<uint8_t>();
                const uint64_t ilen = c.le<uint64_t>();
                const std::string inner = c.bytes(ilen);
                In ir = in(inner, path, innerAt + 9);
                if (iop == kSchema) {
                    Schema s = parseSchema(ir);
                    if (s.id != 0) out.schemas[s.id] = s;
                } else if (iop == kChannel) {
                    Channel ch = parseChannel(ir);
                    out.channels[ch.id] = ch;
                } else if (iop == kMessage) {
                    deliver(parseMessage(ir), innerAt);
                }
            }
            break;
        }
        case kStatistics: {
            Statistics& st = out.statistics;
            st.messageCount = r.le<uint64_t>();
            st.schemaCount = r.le<uint16_t>();
            st.channelCount = r.le<uint32_t>();
            r.le<uint32_t>(); // attachments
            r.le<uint32_t>(); // metadata
            st.chunkCount = r.le<uint32_t>();
            st.messageStartTime = r.le<uint64_t>();
            st.messageEndTime = r.le<uint64_t>();
            const std::string m = r.str();
            In e = in(m, path, 0);
            while (e.p < e.end) {
                const uint16_t id = e.le<uint16_t>();
                st.channelMessageCounts[id] = e.le<uint64_t>();
            }
            out.hasStatistics = true;
            break;
        }
        case kFooter: {
            const uint64_t start = r.le<uint64_t>();
            r.le<uint64_t>();
            const uint32_t stored = r.le<uint32_t>();
            if (start != 0 && start != summaryStart)
                r.fail(fmt::format("footer says the summary starts at {}, it starts at {}", start, summaryStart));
            if (stored != 0 && stored != summaryCrc)
                throw McapError(fmt::format("{}: offset {}: summary CRC {:08x}, computed {:08x}", path, at, stored, summaryCrc));
            if (offset != size - 8) throw McapError(fmt::format("{}: offset {}: data after the footer", path, offset));
            return out;
        }
        default: break; // Message Index, Chunk Index, Summary Offset and unknown records
        }
    }
    throw McapError(fmt::format("{}: offset {}: no footer record", path, offset));
}

} // namespace smx::mcap
