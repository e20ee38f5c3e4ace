// Reads an MCAP file as Foxglove would: every schema parsed with @foxglove/omgidl-parser, every message
// of every channel decoded with @foxglove/omgidl-serialization (the libraries Foxglove decodes omgidl
// channels with). The Foxglove view channels (metadata smx_foxglove_of) must carry a schema name that
// Foxglove's 3D and image panels draw, and each view must show its smx message: a foxglove::PointCloud
// the finite points of the cloud in order with their colours (a LabeledPointCloud's label also as the
// field `label`, one colour per label, label 0 grey), a foxglove::RawImage the image, a
// foxglove::PoseInFrame the pose. Prints one JSON line: {"schemas": n, "decoded": {topic: n},
// "views": {topic: {"of", "schema", "compared"}}, "points_compared": n, "dropped": n}.
// Exits 1 with what is wrong on the first problem.
const fs = require("fs");
const { McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

// The names Foxglove's panels match for the OMG IDL variant of a Foxglove schema (foxglove.X -> foxglove::X).
const PANEL_SCHEMAS = {
  "smx::msg::PointCloud": "foxglove::PointCloud",
  "smx::msg::LabeledPointCloud": "foxglove::PointCloud",
  "smx::msg::Image": "foxglove::RawImage",
  "smx::msg::HandPose": "foxglove::PoseInFrame",
  "smx::msg::ObjectPose": "foxglove::PoseInFrame",
};
const NUMERIC = { UINT8: 1, UINT32: 5, FLOAT32: 7 };

function fail(what) {
  throw new Error(what);
}

function expectTime(view, smx, where) {
  const ns = BigInt(smx.header.stamp_ns) < 0n ? 0n : BigInt(smx.header.stamp_ns);
  const sec = Number(ns / 1000000000n), nsec = Number(ns % 1000000000n);
  if (view.timestamp.sec !== sec || view.timestamp.nsec !== nsec)
    fail(`${where}: timestamp ${view.timestamp.sec}.${view.timestamp.nsec}, header.stamp_ns ${smx.header.stamp_ns}`);
  if (view.frame_id !== smx.header.frame_id) fail(`${where}: frame_id '${view.frame_id}', header '${smx.header.frame_id}'`);
}

function expectPose(view, p, where) {
  const a = [view.position.x, view.position.y, view.position.z, view.orientation.x, view.orientation.y, view.orientation.z, view.orientation.w];
  const b = [p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w];
  for (let i = 0; i < 7; ++i) if (a[i] !== b[i]) fail(`${where}: pose value ${i} is ${a[i]}, the smx message has ${b[i]}`);
}

// Returns [points compared, points dropped].
function compareCloud(view, smx, labeled, where, labelColours) {
  expectTime(view, smx, where);
  const stride = labeled ? 20 : 16;
  if (view.point_stride !== stride) fail(`${where}: point_stride ${view.point_stride}, expected ${stride}`);
  const want = [["x", 0, NUMERIC.FLOAT32], ["y", 4, NUMERIC.FLOAT32], ["z", 8, NUMERIC.FLOAT32], ["red", 12, NUMERIC.UINT8],
    ["green", 13, NUMERIC.UINT8], ["blue", 14, NUMERIC.UINT8], ["alpha", 15, NUMERIC.UINT8]];
  if (labeled) want.push(["label", 16, NUMERIC.UINT32]);
  const got = view.fields.map((f) => [f.name, f.offset, f.type]);
  if (JSON.stringify(got) !== JSON.stringify(want)) fail(`${where}: fields ${JSON.stringify(got)}, expected ${JSON.stringify(want)}`);
  const data = view.data;
  const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const n = smx.width * smx.height;
  if (smx.xyz.length !== 3 * n) fail(`${where}: the smx cloud has ${smx.xyz.length} floats for ${n} points`);
  let k = 0, dropped = 0;
  for (let i = 0; i < n; ++i) {
    const x = smx.xyz[3 * i], y = smx.xyz[3 * i + 1], z = smx.xyz[3 * i + 2];
    if (!Number.isFinite(x) || !Number.isFinite(y) || !Number.isFinite(z)) {
      ++dropped;
      continue;
    }
    const at = k * stride;
    if (at + stride > data.length) fail(`${where}: the view ends after ${k} points; the cloud has more finite points`);
    const vx = dv.getFloat32(at, true), vy = dv.getFloat32(at + 4, true), vz = dv.getFloat32(at + 8, true);
    if (vx !== x || vy !== y || vz !== z) fail(`${where}: view point ${k} is (${vx}, ${vy}, ${vz}), cloud point ${i} is (${x}, ${y}, ${z})`);
    const rgb = [data[at + 12], data[at + 13], data[at + 14]];
    if (data[at + 15] !== 255) fail(`${where}: view point ${k}: alpha ${data[at + 15]}`);
    if (!labeled) {
      const s = [smx.rgb[3 * i], smx.rgb[3 * i + 1], smx.rgb[3 * i + 2]];
      if (rgb[0] !== s[0] || rgb[1] !== s[1] || rgb[2] !== s[2]) fail(`${where}: view point ${k} colour ${rgb}, cloud point ${i} ${s}`);
    } else {
      const label = dv.getUint32(at + 16, true);
      if (label !== smx.labels[i]) fail(`${where}: view point ${k} label ${label}, cloud point ${i} label ${smx.labels[i]}`);
      const key = rgb.join(",");
      if (label === 0 && key !== "128,128,128") fail(`${where}: view point ${k}: label 0 coloured ${key}, not grey`);
      if (label !== 0) {
        if (key === "128,128,128") fail(`${where}: view point ${k}: label ${label} coloured grey, as label 0`);
        const seen = labelColours.byLabel.get(label);
        if (seen === undefined) {
          const other = labelColours.byColour.get(key);
          if (other !== undefined) fail(`${where}: labels ${other} and ${label} have the same colour ${key}`);
          labelColours.byLabel.set(label, key);
          labelColours.byColour.set(key, label);
        } else if (seen !== key) fail(`${where}: label ${label} coloured ${key} here, ${seen} before`);
      }
    }
    ++k;
  }
  if (k * stride !== data.length) fail(`${where}: the view has ${data.length / stride} points, the cloud ${k} finite ones`);
  return [k, dropped];
}

function compareImage(view, smx, where) {
  expectTime(view, smx, where);
  for (const f of ["width", "height", "encoding", "step"])
    if (view[f] !== smx[f]) fail(`${where}: ${f} ${view[f]}, the smx image has ${smx[f]}`);
  if (view.data.length !== smx.data.length) fail(`${where}: ${view.data.length} data bytes, the smx image has ${smx.data.length}`);
  for (let i = 0; i < view.data.length; ++i) if (view.data[i] !== smx.data[i]) fail(`${where}: data byte ${i} differs`);
}

function main() {
  const file = process.argv[2];
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(new Uint8Array(fs.readFileSync(file)));
  const schemas = new Map(), channels = new Map(), readers = new Map();
  const decoded = {}, views = {};
  const pending = new Map(); // "<smx topic> <sequence>" -> the decoded smx message, until its view comes
  const labelColours = { byLabel: new Map(), byColour: new Map() };
  let points = 0, dropped = 0, rec;
  while ((rec = stream.nextRecord()) !== undefined) {
    if (rec.type === "Schema") {
      if (rec.encoding !== "omgidl") fail(`schema ${rec.id} (${rec.name}): encoding '${rec.encoding}', not omgidl`);
      try {
        schemas.set(rec.id, { name: rec.name, definitions: parseIDL(new TextDecoder().decode(rec.data)) });
      } catch (e) {
        fail(`schema ${rec.id} (${rec.name}): @foxglove/omgidl-parser: ${e.message}`);
      }
    } else if (rec.type === "Channel") {
      const s = schemas.get(rec.schemaId);
      if (!s) fail(`channel ${rec.topic}: schema ${rec.schemaId} not defined before it`);
      if (rec.messageEncoding !== "cdr") fail(`channel ${rec.topic}: message encoding '${rec.messageEncoding}', not cdr`);
      channels.set(rec.id, { topic: rec.topic, schema: s.name, of: rec.metadata.get("smx_foxglove_of"), smxType: rec.metadata.get("smx_type") });
      try {
        readers.set(rec.id, new MessageReader(s.name, s.definitions));
      } catch (e) {
        fail(`channel ${rec.topic} (${s.name}): @foxglove/omgidl-serialization: ${e.message}`);
      }
      const c = channels.get(rec.id);
      if (c.of !== undefined) {
        const smx = [...channels.values()].find((x) => x.topic === c.of);
        if (!smx) fail(`view ${c.topic}: no channel ${c.of} before it`);
        if (PANEL_SCHEMAS[smx.smxType] !== c.schema)
          fail(`view ${c.topic}: schema ${c.schema}; Foxglove's panels draw ${smx.smxType} as ${PANEL_SCHEMAS[smx.smxType]}`);
        c.ofType = smx.smxType;
        if (!views[c.topic]) views[c.topic] = { of: c.of, schema: c.schema, compared: 0 }; // again in the summary
      }
    } else if (rec.type === "Message") {
      const c = channels.get(rec.channelId);
      const where = `${c.topic} message ${rec.sequence}`;
      let m;
      try {
        m = readers.get(rec.channelId).readMessage(rec.data);
      } catch (e) {
        fail(`${where} (${c.schema}): @foxglove/omgidl-serialization: ${e.message}`);
      }
      decoded[c.topic] = (decoded[c.topic] || 0) + 1;
      if (c.of === undefined) {
        if (Object.keys(PANEL_SCHEMAS).includes(c.smxType)) pending.set(`${c.topic} ${rec.sequence}`, m);
        continue;
      }
      const key = `${c.of} ${rec.sequence}`;
      const smx = pending.get(key);
      if (!smx) fail(`${where}: no ${c.of} message ${rec.sequence} before it`);
      pending.delete(key);
      if (c.schema === "foxglove::PointCloud") {
        const [k, d] = compareCloud(m, smx, c.ofType === "smx::msg::LabeledPointCloud", where, labelColours);
        points += k;
        dropped += d;
      } else if (c.schema === "foxglove::RawImage") {
        compareImage(m, smx, where);
      } else {
        expectTime(m, smx, where);
        expectPose(m.pose, c.ofType === "smx::msg::HandPose" ? smx.palm : smx.placement, where);
      }
      ++views[c.topic].compared;
    }
  }
  if (!stream.done()) fail("the stream reader did not reach the end of the file");
  const viewed = new Set(Object.values(views).map((v) => v.of));
  for (const [key] of pending)
    if (viewed.has(key.split(" ")[0])) fail(`${key.replace(" ", " message ")}: no Foxglove view after it`);
  // --expect-views N: exactly N view channels, each with a view of every message of its smx topic.
  const expect = process.argv.indexOf("--expect-views");
  if (expect > 0) {
    const n = Number(process.argv[expect + 1]);
    if (Object.keys(views).length !== n) fail(`${Object.keys(views).length} view channels, expected ${n}`);
    for (const [topic, v] of Object.entries(views))
      if (!(v.compared > 0) || v.compared !== decoded[v.of]) fail(`${topic}: ${v.compared} views of ${decoded[v.of] || 0} ${v.of} messages`);
  }
  console.log(JSON.stringify({ schemas: schemas.size, decoded, views, points_compared: points, dropped }));
}

try {
  main();
} catch (e) {
  console.error("check_foxglove: " + process.argv[2] + ": " + (e && e.message ? e.message : e));
  process.exit(1);
}
