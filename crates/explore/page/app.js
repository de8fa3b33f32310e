// The PROOF explorer's page: it keeps the view (what the controls set), asks the server for
// frames, traces, maps and costs, and shows them. No framework, no build step.
"use strict";

const $ = (id) => document.getElementById(id);
const state = { view: null, scene: null, seq: 0, inflight: 0, queued: null, dragging: false,
  lastPixel: null, frames: 0, previews: 0, errors: 0 };
window.proof = state; // for the end-to-end test and the curious

async function post(path, body, opts = {}) {
  const r = await fetch(path, { method: "POST", headers: { "Content-Type": "application/json", ...(opts.headers || {}) },
    body: JSON.stringify(body) });
  return r;
}

function setStatus(s) { $("status").textContent = s; }
function showError(where, msg) { $(where).textContent = msg || ""; }

// ---- camera: orbit about the target, pan in the image plane, zoom along the view ----
const sub = (a, b) => a.map((x, i) => x - b[i]);
const add = (a, b) => a.map((x, i) => x + b[i]);
const mul = (a, k) => a.map((x) => x * k);
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => mul(a, 1 / Math.hypot(...a));
const round6 = (a) => a.map((x) => Math.round(x * 1e6) / 1e6);

function orbit(dx, dy) {
  const v = state.view, up = norm(v.up);
  const off = sub(v.eye, v.target), r = Math.hypot(...off);
  // Yaw about up, then pitch about the view's right axis, kept off the poles.
  let o = rotate(off, up, -dx * 0.008);
  const pitch = Math.asin(Math.max(-1, Math.min(1, dot(norm(o), up))));
  const dp = Math.max(-1.45 - pitch, Math.min(1.45 - pitch, dy * 0.008));
  o = rotate(o, norm(cross(up, o)), -dp);
  v.eye = round6(add(v.target, mul(norm(o), r)));
}
function rotate(p, axis, a) { // Rodrigues
  const c = Math.cos(a), s = Math.sin(a), k = axis;
  return add(add(mul(p, c), mul(cross(k, p), s)), mul(k, dot(k, p) * (1 - c)));
}
function pan(dx, dy) {
  const v = state.view, off = sub(v.eye, v.target), r = Math.hypot(...off);
  const fwd = norm(mul(off, -1)), right = norm(cross(fwd, v.up)), up = cross(right, fwd);
  const d = add(mul(right, -dx * r * 0.0015), mul(up, dy * r * 0.0015));
  v.eye = round6(add(v.eye, d)); v.target = round6(add(v.target, d));
}
function zoom(k) {
  const v = state.view, off = sub(v.eye, v.target);
  const r = Math.hypot(...off), r2 = Math.max(0.5, Math.min(200, r * k));
  v.eye = round6(add(v.target, mul(off, r2 / r)));
}

// ---- frames: one in flight, the newest queued; 1 subsample while dragging ----
function frameView() {
  const v = JSON.parse(JSON.stringify(state.view));
  // While dragging: 1 subsample at half the size (shown scaled), the full view at rest.
  if (state.dragging) {
    v.samples = 1;
    v.width = Math.max(1, Math.ceil(v.width / 2));
    v.height = Math.max(1, Math.ceil(v.height / 2));
  }
  return v;
}
function render() {
  state.queued = frameView();
  if (state.inflight === 0) send();
}
async function send() {
  const v = state.queued; state.queued = null;
  if (!v) return;
  state.inflight++;
  const seq = ++state.seq;
  const t0 = performance.now();
  try {
    const r = await post("/api/frame", { view: v }, { headers: { "X-Proof-Seq": String(seq) } });
    if (r.status === 200) {
      const blob = await r.blob();
      const old = $("view").src;
      $("view").src = URL.createObjectURL(blob);
      if (old.startsWith("blob:")) URL.revokeObjectURL(old);
      state.shown = v; state.frames++;
      if (v.samples === 1 && v.width < state.view.width) state.previews++;
      showError("error", "");
      showError("profile-error", "");
      setStatus(`${v.width}×${v.height}, ${v.samples} subsamples, ${v.choice}: ${(performance.now() - t0).toFixed(0)} ms`);
    } else if (r.status !== 409) {
      const e = await r.json();
      state.errors++;
      const where = v.custom_profile != null && /custom\.toml/.test(e.error) ? "profile-error" : "error";
      showError(where, e.error);
      setStatus("refused");
    }
  } catch (e) {
    showError("error", "the server did not answer: " + e);
  } finally {
    state.inflight--;
    if (state.queued) send();
    else if (!state.dragging && state.mapKind && state.shown === v) refreshMap();
  }
}
state.idle = () => state.inflight === 0 && !state.queued && !state.pendingAux;

// ---- mouse and keys ----
function setupPointer() {
  const img = $("view");
  let start = null, last = null, mode = null;
  img.addEventListener("contextmenu", (e) => e.preventDefault());
  img.addEventListener("mousedown", (e) => {
    e.preventDefault(); img.focus();
    start = last = [e.clientX, e.clientY];
    mode = e.button === 2 || e.shiftKey ? "pan" : "orbit";
  });
  window.addEventListener("mousemove", (e) => {
    if (!start) return;
    const dx = e.clientX - last[0], dy = e.clientY - last[1];
    if (!state.dragging && Math.hypot(e.clientX - start[0], e.clientY - start[1]) < 3) return;
    state.dragging = true; last = [e.clientX, e.clientY];
    if (mode === "pan") pan(dx, dy); else orbit(dx, dy);
    render();
  });
  window.addEventListener("mouseup", (e) => {
    if (!start) return;
    const wasDrag = state.dragging;
    start = null; state.dragging = false;
    if (wasDrag) { render(); return; }
    const rect = img.getBoundingClientRect();
    state.last = { clientX: e.clientX, clientY: e.clientY, rect: [rect.left, rect.top, rect.width, rect.height] };
    const x = Math.floor((e.clientX - rect.left) * state.view.width / rect.width);
    const y = Math.floor((e.clientY - rect.top) * state.view.height / rect.height);
    if (x >= 0 && y >= 0 && x < state.view.width && y < state.view.height) inspect(x, y);
  });
  img.addEventListener("wheel", (e) => { e.preventDefault(); zoom(Math.exp(e.deltaY * 0.001)); render(); }, { passive: false });
  img.addEventListener("keydown", (e) => {
    const k = { ArrowLeft: () => orbit(-20, 0), ArrowRight: () => orbit(20, 0), ArrowUp: () => orbit(0, -20),
      ArrowDown: () => orbit(0, 20), "+": () => zoom(0.9), "=": () => zoom(0.9), "-": () => zoom(1.1) }[e.key];
    if (k) { e.preventDefault(); k(); render(); }
  });
}

// ---- the pixel inspector ----
async function inspect(x, y) {
  state.pendingAux = true;
  try {
    const r = await post("/api/pixel", { view: state.view, x, y });
    const j = await r.json();
    if (j.error) { $("trace").textContent = j.error; return; }
    state.lastPixel = j;
    const per = j.cycles_per_processor;
    $("pixel-summary").textContent = `pixel ${x},${y}: ${j.objects.length} objects; ` +
      `${j.cycles_pixel} cycles in the busiest processor (timing model), per processor: ${per.join(" ")}`;
    $("trace").textContent = j.text;
  } finally { state.pendingAux = false; }
}

// ---- maps ----
async function refreshMap() {
  const kind = $("map-kind").value;
  state.mapKind = kind;
  $("map-figure").hidden = !kind;
  if (!kind) return;
  state.pendingAux = true;
  try {
    const r = await post("/api/map", { view: state.view, kind, other: $("map-other").value });
    if (r.status !== 200) { showError("error", (await r.json()).error); return; }
    const legend = JSON.parse(r.headers.get("X-Proof-Legend"));
    $("map").src = URL.createObjectURL(await r.blob());
    const stops = legend.stops.map((c, i) => `rgb(${c.join(",")}) ${(100 * i / (legend.stops.length - 1)).toFixed(0)}%`);
    $("legend-bar").style.background = `linear-gradient(to right, ${stops.join(",")})`;
    $("legend-text").textContent = `${legend.label}: 0 … ${+legend.max.toFixed(3)} ${legend.unit} (mean ${legend.mean.toFixed(3)})`;
    state.legend = legend;
  } finally { state.pendingAux = false; }
}

// ---- the cost panel ----
async function cost() {
  state.pendingAux = true;
  $("cost").textContent = "measuring…";
  try {
    const j = await (await post("/api/cost", { view: state.view })).json();
    if (j.error) { $("cost").textContent = j.error; return; }
    const t = j.table5, m = j.measured, f = (x, d = 1) => (+x).toFixed(d);
    const rows = [
      ["M (pixels)", t.M], ["R, P", `${t.R}, ${t.P}`], ["o (objects per pixel)", f(t.o, 3)],
      ["processor", `${t.version}, ${t.clock_mhz} MHz (Δt ${f(t.cycle_ns)} ns)`],
      ["Δt_pixel", `${t.pixel_formula} = ${f(t.pixel_ns)} ns`], ["Δt_tp", `${f(t.throughput_ns)} ns`],
      ["Δt_due (30 frames/s)", `${f(t.due_ns, 2)} ns`], ["pipelines p", `${f(t.pipelines_exact, 2)} → ${t.pipelines_min}`],
      ["processors per pipeline", t.processors_per_pipeline], ["processors L", t.processors_min],
      ["measured: cycles of the frame (1 pipeline)", `${m.cycles} (${f(m.frame_ms, 2)} ms)`],
      ["measured: cycles per pixel, mean / max", `${f(m.pixel_time_mean, 2)} / ${m.pixel_time_max}`],
    ];
    $("cost").innerHTML = "<table>" + rows.map(([a, b]) => `<tr><td>${a}</td><td>${b}</td></tr>`).join("") + "</table>" +
      "<div>utilisation per processor (busy / all cycles):</div>";
    $("util").innerHTML = m.utilisation.map((u, i) => `<div title="processor ${i}: ${(100 * u).toFixed(1)}%" style="height:${Math.max(1, 80 * u)}px"></div>`).join("");
  } finally { state.pendingAux = false; }
}

// ---- export ----
async function exportView() {
  const j = await (await post("/api/export", { view: state.view })).json();
  $("export-panel").hidden = false;
  if (j.error) { $("export-cmd").textContent = j.error; return; }
  $("export-cmd").textContent = `proof ${j.args.join(" ")}\n# ${j.note}`;
  $("export-toml").textContent = j.toml;
}

// ---- controls ----
function bindControls() {
  const v = state.view;
  const sel = (id, key, conv = (x) => x) => {
    $(id).value = String(v[key]);
    $(id).addEventListener("change", () => { v[key] = conv($(id).value); render(); });
  };
  sel("choice", "choice"); sel("highlight", "highlight"); sel("filter", "filter");
  // A local viewer takes the half vector (the scene loader refuses it with the printed one).
  $("viewer").value = v.viewer;
  $("viewer").addEventListener("change", () => {
    v.viewer = $("viewer").value;
    if (v.viewer === "local" && v.highlight === "printed") { v.highlight = "half"; $("highlight").value = "half"; }
    render();
  });
  sel("samples", "samples", Number);
  const chk = (id, key) => { $(id).checked = v[key]; $(id).addEventListener("change", () => { v[key] = $(id).checked; render(); }); };
  chk("perspective", "perspective"); chk("shadows", "shadows");
  $("size").addEventListener("change", () => {
    const s = Number($("size").value), k = s / Math.max(v.width, v.height);
    v.width = Math.max(1, Math.round(v.width * k)); v.height = Math.max(1, Math.round(v.height * k));
    layout(); render();
  });
  const prof = $("profile");
  for (const p of state.scene.profiles) prof.add(new Option(p.name, p.name));
  if (![...prof.options].some((o) => o.value === v.profile)) prof.add(new Option(v.profile, v.profile));
  prof.add(new Option("custom", "custom"));
  prof.value = v.profile;
  const text = (name) => (state.scene.profiles.find((p) => p.name === name) || state.scene.profiles[0]).text;
  $("profile-text").value = text(v.profile);
  prof.addEventListener("change", () => {
    if (prof.value === "custom") { $("custom").open = true; v.custom_profile = $("profile-text").value; }
    else { v.profile = prof.value; v.custom_profile = null; $("profile-text").value = text(prof.value); showError("profile-error", ""); }
    render();
  });
  $("profile-apply").addEventListener("click", () => {
    prof.value = "custom"; v.custom_profile = $("profile-text").value; render();
  });
  const lights = $("lights");
  state.scene.lights.forEach((l, i) => {
    const lab = document.createElement("label");
    lab.innerHTML = `<input type="checkbox" id="light-${i}"> ${i}: ${l.kind}`;
    lights.appendChild(lab);
    const c = $(`light-${i}`); c.checked = v.lights[i];
    c.addEventListener("change", () => { v.lights[i] = c.checked; render(); });
    // Its values: intensity, and direction or position (the scene loader checks them).
    const vals = v.light_values[i], row = document.createElement("div");
    row.className = "light-values";
    for (const key of ["intensity", "direction", "position"]) {
      if (!vals[key]) continue;
      const span = document.createElement("span");
      // A spot light's direction is D, the one it shines along; a directional light's L.
      span.textContent = key === "intensity" ? "I " : key === "direction" ? (l.kind === "spot" ? " D " : " L ") : " P ";
      row.appendChild(span);
      vals[key].forEach((x, k) => {
        const inp = document.createElement("input");
        Object.assign(inp, { type: "number", step: key === "intensity" ? "0.01" : "0.1", value: String(x), id: `light-${i}-${key}-${k}` });
        inp.addEventListener("change", () => { vals[key][k] = Number(inp.value); render(); });
        row.appendChild(inp);
      });
    }
    lights.appendChild(row);
  });
  $("map-kind").addEventListener("change", refreshMap);
  $("map-other").addEventListener("change", refreshMap);
  $("cost-run").addEventListener("click", cost);
  $("export").addEventListener("click", exportView);
}
function layout() {
  for (const id of ["view", "map"]) { $(id).width = state.view.width; $(id).height = state.view.height; }
}

async function main() {
  const scene = await (await fetch("/api/scene")).json();
  state.scene = scene; state.view = scene.view;
  $("file").textContent = scene.file;
  layout(); bindControls(); setupPointer(); render();
}
main();
