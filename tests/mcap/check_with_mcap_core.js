// Reads an MCAP file with @mcap/core, the MCAP project's own reader: the stream reader with CRC
// validation, then the indexed reader (summary, chunk and message indexes). Prints one JSON line:
// {"records": {...}, "stream_messages": {topic: n}, "indexed_messages": {topic: n}, "statistics": n}.
// Exits 1 with the reader's error on any problem.
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");

async function main() {
  const buf = fs.readFileSync(process.argv[2]);
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(new Uint8Array(buf));
  const records = {};
  const topics = {};
  const streamMessages = {};
  let rec;
  while ((rec = stream.nextRecord()) !== undefined) {
    records[rec.type] = (records[rec.type] || 0) + 1;
    if (rec.type === "Channel") topics[rec.id] = rec.topic;
    if (rec.type === "Message") streamMessages[topics[rec.channelId]] = (streamMessages[topics[rec.channelId]] || 0) + 1;
  }
  if (!stream.done()) throw new Error("the stream reader did not reach the end of the file");
  const readable = {
    size: async () => BigInt(buf.length),
    read: async (offset, length) => new Uint8Array(buf.subarray(Number(offset), Number(offset + length))),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const indexedMessages = {};
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    indexedMessages[topic] = (indexedMessages[topic] || 0) + 1;
  }
  const statistics = reader.statistics ? Number(reader.statistics.messageCount) : -1;
  console.log(JSON.stringify({ records, stream_messages: streamMessages, indexed_messages: indexedMessages, statistics }));
}

main().catch((e) => {
  console.error("@mcap/core: " + (e && e.message ? e.message : e));
  process.exit(1);
});
