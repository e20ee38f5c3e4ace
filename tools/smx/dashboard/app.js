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
