// The dashboard page: status events (2 Hz by default) and log events from /api/events.
"use strict";

const $ = (id) => document.getElementById(id);
let latest = { components: [] };
const logs = [];
const kMaxLogs = 500;

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === "class") e.className = v;
    else if (k.startsWith("data-")) e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

function mb(bytes) { return (bytes / 1e6).toFixed(1) + " MB"; }
function num(v, digits) { return Number(v).toFixed(digits); }
function shortType(t) { const i = t.lastIndexOf("::"); return i < 0 ? t : t.slice(i + 2); }

// What the page shows as the state: stale statuses are "disconnected" (as smx monitor says).
function stateOf(c) { return c.shown_state || c.state; }

function renderTree(doc) {
  const tree = $("tree");
  if (!doc.components.length) {
    tree.replaceChildren(el("p", { class: "empty" }, "No component has published a status yet."));
    return;
  }
  const scenarios = new Map();
  for (const c of doc.components) {
    const s = c.scenario || "(none)";
    if (!scenarios.has(s)) scenarios.set(s, new Map());
    const key = c.process + " on " + c.hostname + " pid " + c.pid;
    const procs = scenarios.get(s);
    if (!procs.has(key)) procs.set(key, []);
    procs.get(key).push(c);
  }
  const out = [];
  for (const [scenario, procs] of scenarios) {
    const sdiv = el("div", { class: "scenario", "data-scenario": scenario }, el("h3", {}, "scenario " + scenario));
    for (const [key, comps] of procs) {
      const p = comps[0];
      const pdiv = el("div", { class: "process", "data-process": p.process },
        el("div", { class: "process-head" },
          "process " + key + ": cpu " + num(p.cpu_percent, 1) + " %, rss " + mb(p.rss_bytes)));
      for (const c of comps) pdiv.append(renderComponent(c));
      sdiv.append(pdiv);
    }
    out.push(sdiv);
  }
  tree.replaceChildren(...out);
}

function renderComponent(c) {
  const state = stateOf(c);
  const div = el("div", { class: "component", "data-component": c.name, "data-state": state },
    el("div", {},
      el("strong", {}, c.name), " ", shortType(c.type), " ",
      el("span", { class: "state " + state, "data-role": "state" }, state),
      " build " + c.build_id + (c.swaps ? " (swapped " + c.swaps + "x, was " + c.previous_build_id + ")" : "")));
  if (c.last_error) div.append(el("div", { class: "error" }, "error: " + c.last_error));
  if (c.ports.length) {
    const rows = c.ports.map((p) => el("tr", { "data-port": p.name },
      el("td", {}, p.direction), el("td", {}, p.name), el("td", {}, p.topic), el("td", {}, shortType(p.type)),
      el("td", { class: "num" }, p.count), el("td", { class: "num" }, num(p.rate_hz, 1) + " Hz"),
      el("td", { class: "num" }, p.direction === "in" ? num(p.latency_ms, 2) + " ms" : ""),
      el("td", { class: "num" }, p.direction === "in" ? p.drops : ""),
      el("td", { class: "num" }, p.matched + (p.zero_copy_matched ? " (zero-copy " + p.zero_copy_matched + ")" : ""))));
    div.append(el("table", { class: "ports" },
      el("thead", {}, el("tr", {}, ...["", "port", "topic", "type", "msgs", "rate", "latency", "drops", "matched"]
        .map((h) => el("th", {}, h)))),
      el("tbody", {}, ...rows)));
  }
  const metrics = Object.entries(c.metrics || {});
  if (metrics.length) div.append(el("div", { class: "metrics" }, metrics.map(([k, v]) => k + " " + v).join(", ")));
  return div;
}

function renderSummary(doc) {
  const counts = {};
  for (const c of doc.components) counts[stateOf(c)] = (counts[stateOf(c)] || 0) + 1;
  $("summary").textContent = doc.components.length + " components: " +
    Object.entries(counts).map(([s, n]) => n + " " + s).join(", ");
  $("domain").textContent = "domain " + doc.domain;
}

function renderControl(doc) {
  $("control").hidden = !doc.control;
  if (!doc.control) return;
  const sel = $("ctl-target");
  const names = doc.components.map((c) => c.name).sort();
  const have = Array.from(sel.options).map((o) => o.value);
  if (names.join("\n") !== have.join("\n")) {
    const keep = sel.value;
    sel.replaceChildren(...names.map((n) => el("option", { value: n }, n)));
    if (names.includes(keep)) sel.value = keep;
  }
}

function renderLogs() {
  const min = Number($("log-level").value);
  const comp = $("log-component").value.trim();
  const shown = logs.filter((l) => l.level_value >= min && (!comp || l.component === comp));
  const rows = shown.slice(-200).reverse().map((l) => el("tr", { class: l.level },
    el("td", {}, new Date(l.stamp_ns / 1e6).toLocaleTimeString()), el("td", {}, l.level),
    el("td", {}, l.component), el("td", {}, l.message)));
  $("log-table").tBodies[0].replaceChildren(...rows);
  $("log-count").textContent = shown.length + " of " + logs.length + " records";
}

function addLog(l) {
  logs.push(l);
  if (logs.length > kMaxLogs) logs.shift();
}

async function control(body) {
  $("ctl-result").textContent = body.command + " " + body.target + " ...";
  try {
    const r = await fetch("/api/control", {
      method: "POST",
      headers: { "Content-Type": "application/json", "Authorization": "Bearer " + $("token").value.trim() },
      body: JSON.stringify(body),
    });
    const j = await r.json();
    $("ctl-result").textContent = r.ok ? "done: " + j.message : "refused (" + r.status + "): " + (j.error || j.message);
  } catch (e) {
    $("ctl-result").textContent = "failed: " + e;
  }
}

$("ctl-swap").onclick = () => control({ target: $("ctl-target").value, command: "swap" });
$("ctl-set").onclick = () => {
  const args = {};
  args[$("ctl-prop").value.trim()] = $("ctl-value").value;
  control({ target: $("ctl-target").value, command: "set", args });
};
$("log-level").onchange = renderLogs;
$("log-component").oninput = renderLogs;

// Topics a picture can be drawn of (by `smx view` on the server), from the ports of the statuses.
const kPictureTypes = ["smx::msg::PointCloud", "smx::msg::LabeledPointCloud", "smx::msg::Image"];
function renderPictureTopics(doc) {
  const topics = new Set();
  for (const c of doc.components)
    for (const p of c.ports) if (p.direction === "out" && kPictureTypes.includes(p.type)) topics.add(p.topic);
  const sel = $("pic-topic");
  const want = [""].concat(Array.from(topics).sort());
  const have = Array.from(sel.options).map((o) => o.value);
  if (want.join("\n") === have.join("\n")) return;
  const keep = sel.value;
  sel.replaceChildren(...want.map((t) => el("option", { value: t }, t || "(none)")));
  if (want.includes(keep)) sel.value = keep;
}

// The chosen topic's newest picture, once a second.
let picTimer = null;
async function refreshPicture() {
  const topic = $("pic-topic").value;
  const img = $("pic");
  if (!topic) { img.hidden = true; $("pic-note").textContent = ""; return; }
  const url = "/api/picture?topic=" + encodeURIComponent(topic) + "&what=" + $("pic-what").value + "&t=" + Date.now();
  try {
    const r = await fetch(url, { cache: "no-store" });
    if (r.status === 200) {
      const blob = await r.blob();
      const old = img.src;
      img.src = URL.createObjectURL(blob);
      if (old.startsWith("blob:")) URL.revokeObjectURL(old);
      await img.decode();  // counted, and shown, once it can be drawn (a picture that does not decode: the catch)
      img.hidden = false;
      window.smxPictures = (window.smxPictures || 0) + 1;  // for tests
      $("pic-note").textContent = new Date().toLocaleTimeString();
    } else {
      const j = await r.json();
      $("pic-note").textContent = j.error;
    }
  } catch (e) {
    $("pic-note").textContent = "failed: " + e;
  }
}
function pictureChanged() {
  if (picTimer) clearInterval(picTimer);
  refreshPicture();
  picTimer = setInterval(refreshPicture, 1000);
}
$("pic-topic").onchange = pictureChanged;
$("pic-what").onchange = pictureChanged;

// SEC learning: tau and similarity over the samples (an SVG plot per SecLabel topic) and each
// model's chain as a coloured table (A: touching, N: not touching, T: absent), every 2 s.
const kSvg = "http://www.w3.org/2000/svg";
function svg(tag, attrs) {
  const e = document.createElementNS(kSvg, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
}

function tauPlot(topic, samples) {
  const W = 600, H = 180, L = 40, B = 24;
  const n = samples.length;
  const x = (i) => L + (W - L - 10) * (n > 1 ? i / (n - 1) : 0.5);
  const y = (v) => H - B - (H - B - 10) * Math.max(0, Math.min(100, v)) / 100;
  const plot = svg("svg", { width: W, height: H, class: "tau-plot", "data-topic": topic });
  plot.append(svg("line", { x1: L, y1: y(0), x2: W - 10, y2: y(0), stroke: "#999" }));
  plot.append(svg("line", { x1: L, y1: y(0), x2: L, y2: y(100), stroke: "#999" }));
  for (const v of [0, 50, 100]) {
    const t = svg("text", { x: 4, y: y(v) + 4, "font-size": 11 });
    t.textContent = v;
    plot.append(t);
  }
  const tau = samples.map((s, i) => x(i) + "," + y(s.tau)).join(" ");
  plot.append(svg("polyline", { points: tau, fill: "none", stroke: "#c22", "stroke-width": 2 }));
  samples.forEach((s, i) => plot.append(svg("circle", { cx: x(i), cy: y(s.similarity), r: 2.5,
    fill: s.new_model ? "#26c" : "#2a6" })));
  const cap = svg("text", { x: L + 4, y: H - 6, "font-size": 11 });
  cap.textContent = n + " samples; red: tau, dots: similarity to the closest model (blue: a new model); " +
    (n ? samples[n - 1].models + " models" : "");
  plot.append(cap);
  return el("div", {}, el("h3", {}, "tau over samples, " + topic), plot);
}

function chainTable(m) {
  const rows = m.relations.map((r, i) => el("tr", {},
    el("th", {}, m.segment_a[i] + "–" + m.segment_b[i]),
    ...Array.from(r).map((c) => el("td", { class: "rel rel-" + c }, c))));
  const title = m.label ? "model " + m.label + " (" + m.samples + " samples)" : "recording " + m.recording;
  return el("div", { class: "chain", "data-label": m.label },
    el("div", {}, title + ", " + m.rows + " x " + m.cols),
    el("table", { class: "sec" }, el("tbody", {}, ...rows)));
}

async function refreshSec() {
  try {
    const doc = await (await fetch("/api/sec", { cache: "no-store" })).json();
    const plots = Object.entries(doc.labels).map(([t, samples]) => tauPlot(t, samples));
    const models = Object.entries(doc.matrices).map(([t, ms]) =>
      el("div", {}, el("h3", {}, "event chains, " + t),
        el("div", { class: "chains" }, ...ms.slice().sort((a, b) => a.label - b.label).map(chainTable))));
    $("sec").hidden = plots.length + models.length === 0;
    $("sec-plots").replaceChildren(...plots);
    $("sec-models").replaceChildren(...models);
  } catch (e) { /* the next refresh tries again */ }
}
setInterval(refreshSec, 2000);
refreshSec();

// The evaluation report (--report DIR): its values as tables, the push curve as a plot, its pictures.
function valueTable(obj, top) {
  const rows = [];
  for (const [k, v] of Object.entries(obj)) {
    if (Array.isArray(v) && v.length && typeof v[0] === "object") continue;  // tables of their own
    if (top && v && typeof v === "object" && !Array.isArray(v)) continue;     // so are objects at the top
    rows.push(el("tr", {}, el("th", {}, k),
      el("td", {}, typeof v === "number" ? (Number.isInteger(v) ? v : v.toFixed(3)) :
        typeof v === "object" ? JSON.stringify(v) : String(v))));
  }
  return el("table", { class: "report" }, el("tbody", {}, ...rows));
}

function arrayTable(name, items) {
  const keys = Array.from(new Set(items.flatMap((o) => Object.keys(o))));
  return el("div", {}, el("h3", {}, name),
    el("table", { class: "report", "data-table": name },
      el("thead", {}, el("tr", {}, ...keys.map((k) => el("th", {}, k)))),
      el("tbody", {}, ...items.map((o) => el("tr", {}, ...keys.map((k) => {
        const v = o[k];
        return el("td", { class: "num" }, typeof v === "number" ? (Number.isInteger(v) ? v : v.toFixed(3)) : String(v));
      }))))));
}

function curvePlot(curve) {
  const W = 420, H = 180, L = 40, B = 24;
  const n = curve.length;
  const x = (i) => L + (W - L - 10) * (n > 1 ? i / (n - 1) : 0.5);
  const y = (v) => H - B - (H - B - 10) * Math.max(0, Math.min(1, v));
  const plot = svg("svg", { width: W, height: H, class: "tau-plot", "data-plot": "push_curve" });
  plot.append(svg("line", { x1: L, y1: y(0), x2: W - 10, y2: y(0), stroke: "#999" }));
  plot.append(svg("line", { x1: L, y1: y(0), x2: L, y2: y(1), stroke: "#999" }));
  for (const [key, colour] of [["mean_coverage", "#2a6"], ["mean_false_positive_ratio", "#c22"]]) {
    plot.append(svg("polyline", { points: curve.map((c, i) => x(i) + "," + y(c[key] || 0)).join(" "),
      fill: "none", stroke: colour, "stroke-width": 2 }));
  }
  const cap = svg("text", { x: L + 4, y: H - 6, "font-size": 11 });
  cap.textContent = "after push 1.." + n + ": green coverage, red false positives (0..1)";
  plot.append(cap);
  return plot;
}

let reportShown = "";
async function refreshReport() {
  try {
    const r = await fetch("/api/report", { cache: "no-store" });
    const doc = await r.json();
    if (r.status === 404 && !doc.error.includes("no report yet")) { $("report").hidden = true; return; }
    $("report").hidden = false;
    if (!r.ok) { $("report-note").textContent = doc.error; return; }
    $("report-note").textContent = doc.dir + "/report.json, written " + doc.modified_s_ago.toFixed(0) + " s ago";
    const key = JSON.stringify(doc.report) + doc.pictures.join();
    if (key === reportShown) return;
    reportShown = key;
    const rep = doc.report;
    const tables = [valueTable(rep, true)];
    for (const [k, v] of Object.entries(rep)) {
      if (Array.isArray(v) && v.length && typeof v[0] === "object") tables.push(arrayTable(k, v));
      else if (v && typeof v === "object" && !Array.isArray(v)) tables.push(el("div", {}, el("h3", {}, k), valueTable(v)));
    }
    $("report-tables").replaceChildren(...tables);
    $("report-plots").replaceChildren(...(Array.isArray(rep.push_curve) && rep.push_curve.length ? [curvePlot(rep.push_curve)] : []));
    $("report-pictures").replaceChildren(...doc.pictures.map((p) => el("figure", {},
      el("img", { src: "/api/report/picture?name=" + encodeURIComponent(p) + "&t=" + Date.now(), width: 320 }),
      el("figcaption", {}, p))));
  } catch (e) { /* the next refresh tries again */ }
}
setInterval(refreshReport, 3000);
refreshReport();

function onStatus(doc) {
  latest = doc;
  renderSummary(doc);
  renderTree(doc);
  renderControl(doc);
  renderPictureTopics(doc);
  window.smxStatusUpdates = (window.smxStatusUpdates || 0) + 1;  // for tests and benchmarks
}

function connect() {
  const es = new EventSource("/api/events");
  es.onopen = () => { $("link").textContent = "live"; $("link").className = "link up"; };
  es.onerror = () => { $("link").textContent = "reconnecting"; $("link").className = "link down"; };
  es.addEventListener("status", (e) => onStatus(JSON.parse(e.data)));
  es.addEventListener("log", (e) => { addLog(JSON.parse(e.data)); renderLogs(); });
}

fetch("/api/logs").then((r) => r.json()).then((past) => { past.forEach(addLog); renderLogs(); }).catch(() => {});
fetch("/api/status").then((r) => r.json()).then(onStatus).catch(() => {});
connect();
