// julia4d studio: the live view, the controls and the timeline editor. Plain JavaScript, no
// build step; the server embeds this file. The session token came in the address once: the
// server moved it into an HttpOnly cookie that every request carries, and it leaves the address
// bar (and the history) here.
"use strict";

if (new URLSearchParams(location.search).has("token")) history.replaceState(null, "", location.pathname);
const $ = (id) => document.getElementById(id);

const studio = {
  state: null,       // /api/state: file names, fps, frames, tracks, key frames, key registry
  params: {},        // path -> {kind, choices, doc}
  values: {},        // path -> number | [numbers] | "auto" | choice name: the scene on screen
  touched: new Set(),
  frame: 0,
  fromFrame: true,   // the view is exactly timeline frame `frame` (nothing changed since)
  camera: null,      // the frame of the last image (right, up, forward), for panning
  gen: 0,
  drawnGen: 0,
  drawnFull: 0,
  draws: 0,          // images drawn so far
  pending: null,      // {t0}: the view changed since the last request went out
  pumping: null,      // the promise of the request loop while it runs
  fullController: null,
  draftController: null,
  draftStart: 0,
  pendingInteraction: null,  // {gen, t0}: a drag or wheel whose latency is measured
  latency: { draft: [], first: [], full: [] },  // ms from the interaction to the image on the canvas
  serverMs: { draft: [], first: [], full: [] }, // the server's render + PNG ms for those images
  stages: { draft: [], first: [], full: [] },   // {toRequest, http, draw} ms of those images
  playTimes: [],     // performance.now() of each frame drawn while playing
  lastStats: {},
  playing: false,
  fields: [],        // [{path, component, inputs}] refreshed from values
};
window.studio = studio;

async function api(path, options = {}) {
  const res = await fetch(path, Object.assign({ credentials: "same-origin" }, options));
  if (!res.ok && res.status !== 204) {
    const text = (await res.text()).trim();
    throw new Error(text || res.status + " " + res.statusText);
  }
  return res;
}

function message(text, isError) {
  const m = $("message");
  m.textContent = text;
  m.className = isError ? "error" : "";
}

function fail(e) {
  if (e && e.name === "AbortError") return;
  message(String(e && e.message ? e.message : e), true);
}

// ---- values <-> the key=value lines the server parses like --set ----

function valueText(v) {
  if (Array.isArray(v)) return "[" + v.map((x) => String(x)).join(", ") + "]";
  return String(v);
}

function sceneLines() {
  return Object.keys(studio.values).map((p) => p + "=" + valueText(studio.values[p])).join("\n") + "\n";
}

// ---- rendering ----

/// full: a full-size image; final: the antialiased one (the first step, one ray a pixel, is
/// full-size but not final).
async function drawBlob(blob, gen, full, final = full) {
  const bmp = await createImageBitmap(blob, { colorSpaceConversion: "none", premultiplyAlpha: "none" });
  if (gen < studio.drawnGen || (gen === studio.drawnGen && studio.drawnFull === gen && !full)) return false;
  const canvas = $("canvas");
  const ctx = canvas.getContext("2d", { alpha: false });
  if (full && (canvas.width !== bmp.width || canvas.height !== bmp.height)) {
    canvas.width = bmp.width;
    canvas.height = bmp.height;
  }
  ctx.imageSmoothingEnabled = !full;
  ctx.drawImage(bmp, 0, 0, canvas.width, canvas.height);
  studio.drawnGen = gen;
  studio.draws++;
  if (final) studio.drawnFull = gen;
  return true;
}

function showStats() {
  const s = studio.lastStats;
  const part = (k) => (s[k] ? `${k} ${s[k].render} ms + png ${s[k].encode} ms (${s[k].size})` : "");
  const lat = studio.latency;
  const last = (a) => (a.length ? a[a.length - 1].toFixed(1) + " ms" : "–");
  $("stats").textContent = [part("draft"), part("first"), part("full"),
    `drag→draft ${last(lat.draft)}, →1 sample ${last(lat.first)}, →full ${last(lat.full)}`]
    .filter((x) => x).join(" | ");
}

async function fetchView(gen, quality, signal) {
  const query = `gen=${gen}&quality=${quality}` + (studio.fromFrame ? `&frame=${studio.frame}` : "");
  const res = await api("/api/render?" + query, {
    method: "POST", body: studio.fromFrame ? "" : sceneLines(), signal,
    headers: { "Content-Type": "text/plain" },
  });
  if (res.status === 204) return null;  // a newer view superseded this one
  const cam = res.headers.get("X-Camera");
  if (cam) studio.camera = JSON.parse(cam);
  studio.lastStats[quality] = {
    render: res.headers.get("X-Render-Ms"), encode: res.headers.get("X-Encode-Ms"), size: res.headers.get("X-Size"),
  };
  return res.blob();
}

const DRAFT_PATIENCE_MS = 250;  // a draft slower than this is abandoned for a newer view

/// Asks for the view to be redrawn: a draft first, then the full frame. A draft in flight is
/// not abandoned (during a fast drag every draft would be, and nothing would show) unless it
/// is slower than DRAFT_PATIENCE_MS: changes that come meanwhile wait for it and go out
/// together in the next one. A full frame in flight is abandoned; the next request's newer
/// generation cancels its render on the server.
function refresh(interactionT0) {
  studio.pending = { t0: interactionT0 === undefined ? null : interactionT0 };
  if (studio.fullController) studio.fullController.abort();
  if (studio.draftController && performance.now() - studio.draftStart > DRAFT_PATIENCE_MS) studio.draftController.abort();
  if (!studio.pumping) studio.pumping = pump();
  return studio.pumping;
}

function record(quality, t0, tRequest, tBlob) {
  if (t0 === null) return;
  const now = performance.now();
  studio.latency[quality].push(now - t0);
  const st = studio.lastStats[quality];
  studio.serverMs[quality].push(Number(st.render) + Number(st.encode));
  studio.stages[quality].push({ toRequest: tRequest - t0, http: tBlob - tRequest, draw: now - tBlob });
}

async function pump() {
  try {
    while (studio.pending) {
      const t0 = studio.pending.t0;
      studio.pending = null;
      const gen = ++studio.gen;
      let tRequest = performance.now();
      studio.draftController = new AbortController();
      studio.draftStart = tRequest;
      let draft = null;
      try {
        draft = await fetchView(gen, "draft", studio.draftController.signal);
      } catch (e) {
        if (e.name !== "AbortError") throw e;
      }
      studio.draftController = null;
      let tBlob = performance.now();
      if (draft && (await drawBlob(draft, gen, false))) record("draft", t0, tRequest, tBlob);
      showStats();
      // The full frame comes in two steps: one ray a pixel first, then antialiased.
      const steps = Number(studio.values["image.samples"]) > 1 ? ["first", "full"] : ["full"];
      for (const quality of steps) {
        if (studio.pending) break;
        const controller = new AbortController();
        studio.fullController = controller;
        tRequest = performance.now();
        let full = null;
        try {
          full = await fetchView(gen, quality, controller.signal);
        } catch (e) {
          if (e.name !== "AbortError") throw e;
        }
        studio.fullController = null;
        tBlob = performance.now();
        if (full && !studio.pending && (await drawBlob(full, gen, true, quality === "full"))) {
          record(quality, t0, tRequest, tBlob);
          if (quality === "full") document.body.dataset.renderedGen = String(gen);
        }
        showStats();
      }
    }
  } catch (e) {
    studio.pending = null;
    fail(e);
  } finally {
    studio.pumping = null;
  }
}

// ---- controls ----

function componentNames(path) {
  const p = studio.params[path];
  return p && p.choices && p.kind !== "enum" ? p.choices : [];
}

function getValue(path, component) {
  const v = studio.values[path];
  return component === undefined ? v : v[component];
}

function setValue(path, component, v) {
  if (component === undefined) studio.values[path] = v;
  else {
    const a = studio.values[path].slice();
    a[component] = v;
    studio.values[path] = a;
  }
  studio.touched.add(path);
  studio.fromFrame = false;
}

function fmtNum(v) {
  if (typeof v !== "number") return String(v);
  return String(Number(v.toPrecision(6)));
}

function syncFields() {
  for (const f of studio.fields) {
    const v = getValue(f.path, f.component);
    for (const input of f.inputs) {
      if (document.activeElement === input) continue;
      input.value = input.type === "range" || input.tagName === "SELECT" ? v : fmtNum(v);
    }
    if (f.row) f.row.classList.toggle("touched", studio.touched.has(f.path));
  }
}

function onEdit(path, component, raw, isNumber) {
  let v = raw;
  if (isNumber) {
    v = Number(raw);
    if (!Number.isFinite(v)) return;
  }
  setValue(path, component, v);
  syncFields();
  refresh();
}

/// A labelled slider + number field for a number or one component of a vector.
function slider(parent, label, path, component, min, max, step) {
  const row = document.createElement("div");
  row.className = "ctl";
  row.innerHTML = `<label title="${path}${component === undefined ? "" : "." + componentNames(path)[component]}">${label}</label>`;
  const range = document.createElement("input");
  Object.assign(range, { type: "range", min, max, step });
  const num = document.createElement("input");
  Object.assign(num, { type: "number", step });
  num.dataset.key = path + (component === undefined ? "" : "." + componentNames(path)[component]);
  range.addEventListener("input", () => onEdit(path, component, range.value, true));
  num.addEventListener("change", () => onEdit(path, component, num.value, true));
  row.append(range, num);
  parent.append(row);
  studio.fields.push({ path, component, inputs: [range, num], row });
}

function choice(parent, label, path) {
  const row = document.createElement("div");
  row.className = "ctl";
  row.innerHTML = `<label title="${path}">${label}</label>`;
  const sel = document.createElement("select");
  for (const c of studio.params[path].choices) sel.add(new Option(c, c));
  sel.dataset.key = path;
  sel.addEventListener("change", () => onEdit(path, undefined, sel.value, false));
  row.append(sel, document.createElement("span"));
  parent.append(row);
  studio.fields.push({ path, component: undefined, inputs: [sel], row });
}

/// A row of number fields for a 4D vector (the camera values).
function vector(parent, label, path) {
  const row = document.createElement("div");
  row.className = "vec";
  row.innerHTML = `<label title="${path}">${label}</label>`;
  const names = componentNames(path);
  names.forEach((n, i) => {
    const num = document.createElement("input");
    Object.assign(num, { type: "number", step: 0.01, title: path + "." + n });
    num.dataset.key = path + "." + n;
    num.addEventListener("change", () => onEdit(path, i, num.value, true));
    row.append(num);
    studio.fields.push({ path, component: i, inputs: [num], row });
  });
  parent.append(row);
}

function number(parent, label, path, step) {
  const row = document.createElement("div");
  row.className = "ctl";
  row.innerHTML = `<label title="${path}">${label}</label><span></span>`;
  const num = document.createElement("input");
  Object.assign(num, { type: "number", step });
  num.dataset.key = path;
  num.addEventListener("change", () => onEdit(path, undefined, num.value, true));
  row.append(num);
  parent.append(row);
  studio.fields.push({ path, component: undefined, inputs: [num], row });
}

function buildControls() {
  studio.fields = [];
  const cam = $("camera");
  cam.innerHTML = "";
  vector(cam, "position", "camera.position");
  vector(cam, "target", "camera.target");
  vector(cam, "up", "camera.up");
  vector(cam, "limbo", "camera.limbo");
  slider(cam, "target w", "camera.target", 3, -2, 2, 0.001);
  slider(cam, "fov", "camera.fov", undefined, 5, 120, 0.1);
  for (const p of ["xy", "xz", "xw", "yz", "yw", "zw"]) number(cam, "rotate " + p, "camera.rotate." + p, 1);
  const c = $("controls");
  c.innerHTML = "";
  ["r", "i", "j", "k"].forEach((n, i) => slider(c, "mu." + n, "fractal.mu", i, -1.5, 1.5, 0.001));
  slider(c, "max iterations", "fractal.max_iterations", undefined, 1, 32, 1);
  choice(c, "algebra", "fractal.algebra");
  choice(c, "method", "march.method");
  slider(c, "z resolution", "march.z_resolution", undefined, 50, 4000, 10);
  choice(c, "normals", "shading.normals");
  slider(c, "ambient", "shading.ambient", undefined, 0, 1, 0.01);
  slider(c, "specular", "shading.specular", undefined, 0, 1, 0.01);
  slider(c, "shininess", "shading.shininess", undefined, 1, 128, 1);
}

// ---- interaction on the canvas ----

function dragPlanes(ev) {
  if (ev.shiftKey) return ["xw", "yw"];
  if (ev.altKey) return ["zw", "xy"];
  return $("planes").value.split(",");
}

function sub(a, b) { return a.map((x, i) => x - b[i]); }
function add(a, b) { return a.map((x, i) => x + b[i]); }
function scale(a, s) { return a.map((x) => x * s); }
function norm(a) { return Math.hypot(...a); }

function orbit(dx, dy, ev) {
  const [h, v] = dragPlanes(ev);
  const degPerPx = 0.4;
  setValue("camera.rotate." + h, undefined, studio.values["camera.rotate." + h] + dx * degPerPx);
  setValue("camera.rotate." + v, undefined, studio.values["camera.rotate." + v] + dy * degPerPx);
}

function pan(dx, dy) {
  if (!studio.camera) return;
  const pos = studio.values["camera.position"], tgt = studio.values["camera.target"];
  const canvas = $("canvas");
  const px = canvas.getBoundingClientRect().height || canvas.height;
  const unitsPerPx = (2 * norm(sub(pos, tgt)) * Math.tan((studio.values["camera.fov"] * Math.PI) / 360)) / px;
  const d = add(scale(studio.camera.right, -dx * unitsPerPx), scale(studio.camera.up, dy * unitsPerPx));
  setValue("camera.position", undefined, add(pos, d));
  setValue("camera.target", undefined, add(tgt, d));
}

function dolly(deltaY) {
  const pos = studio.values["camera.position"], tgt = studio.values["camera.target"];
  const f = Math.exp(deltaY * 0.001);
  setValue("camera.position", undefined, add(tgt, scale(sub(pos, tgt), f)));
}

function setupCanvas() {
  const canvas = $("canvas");
  let last = null;
  canvas.addEventListener("pointerdown", (ev) => {
    last = { x: ev.clientX, y: ev.clientY };
    try {
      canvas.setPointerCapture(ev.pointerId);
    } catch (e) {
      // a synthetic pointer (tests) cannot be captured
    }
    canvas.classList.add("dragging");
    stopPlaying();
  });
  canvas.addEventListener("pointermove", (ev) => {
    if (!last) return;
    const t0 = performance.now();
    const dx = ev.clientX - last.x, dy = ev.clientY - last.y;
    if (!dx && !dy) return;
    last = { x: ev.clientX, y: ev.clientY };
    const mode = document.querySelector("input[name=mode]:checked").value;
    if (mode === "pan") pan(dx, dy);
    else orbit(dx, dy, ev);
    syncFields();
    refresh(t0);
  });
  const end = () => {
    last = null;
    canvas.classList.remove("dragging");
  };
  canvas.addEventListener("pointerup", end);
  canvas.addEventListener("pointercancel", end);
  canvas.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const t0 = performance.now();
    dolly(ev.deltaY);
    syncFields();
    refresh(t0);
  }, { passive: false });
}

// ---- timeline ----

function showTimeline() {
  const st = studio.state;
  const scrub = $("scrub");
  scrub.max = String(st.frames - 1);
  $("frame").max = String(st.frames - 1);
  $("fps").value = st.fps;
  $("frames").value = st.frames;
  $("file").textContent = (st.file || "(new timeline)") + " in " + st.folder;
  if (!$("saveName").value) $("saveName").value = st.save;
  if (!$("videoName").value) $("videoName").value = st.save.replace(/\.ya?ml$/, "") + ".mp4";
  const marks = $("marks");
  marks.innerHTML = "";
  for (const f of st.keyFrames) {
    const m = document.createElement("div");
    m.className = "mark";
    m.style.left = (st.frames > 1 ? (100 * Math.min(f, st.frames - 1)) / (st.frames - 1) : 0) + "%";
    m.title = "key at frame " + f;
    m.dataset.frame = f;
    marks.append(m);
  }
  $("tracks").textContent = st.tracks
    .map((t) => t.path + ": " + t.keys.map((k) => `${k.frame}(${k.interp})`).join(" "))
    .join("\n");
  for (const w of st.warnings) message(w, false);
}

async function loadState(stateJson) {
  studio.state = stateJson || (await (await api("/api/state")).json());
  studio.params = {};
  for (const p of studio.state.params) studio.params[p.path] = p;
  showTimeline();
}

/// Shows timeline frame f exactly as `julia4d sample --frame f` + `render` would.
async function gotoFrame(f) {
  f = Math.max(0, Math.min(studio.state.frames - 1, Math.round(f)));
  studio.frame = f;
  $("scrub").value = String(f);
  $("frame").value = String(f);
  const scene = await (await api("/api/scene?frame=" + f)).json();
  if (studio.frame !== f) return;
  studio.values = scene.values;
  studio.fromFrame = true;
  syncFields();
  await refresh();
}

/// The keys "add key" captures: the camera, mu, every touched key and every animated one.
function capturedKeys() {
  const paths = new Set(["camera.position", "camera.target", "camera.up", "camera.limbo", "camera.fov", "fractal.mu"]);
  for (const p of ["xy", "xz", "xw", "yz", "yw", "zw"]) {
    const k = "camera.rotate." + p;
    if (studio.values[k] !== 0 || studio.touched.has(k)) paths.add(k);
  }
  for (const p of studio.touched) paths.add(p);
  const lines = [];
  for (const p of paths) lines.push(p + "=" + valueText(studio.values[p]));
  for (const t of studio.state.tracks) {
    if (paths.has(t.path)) continue;
    if (studio.values[t.path] !== undefined) {
      lines.push(t.path + "=" + valueText(studio.values[t.path]));
      continue;
    }
    const dot = t.path.lastIndexOf(".");
    const whole = t.path.slice(0, dot), comp = componentNames(whole).indexOf(t.path.slice(dot + 1));
    if (comp >= 0 && !paths.has(whole)) lines.push(t.path + "=" + valueText(studio.values[whole][comp]));
  }
  return lines.join("\n") + "\n";
}

async function addKey() {
  const f = studio.frame;
  const res = await api(`/api/key?frame=${f}&interp=${$("interp").value}`, {
    method: "POST", body: capturedKeys(), headers: { "Content-Type": "text/plain" },
  });
  await loadState(await res.json());
  message(`key at frame ${f}`);
}

async function deleteKey() {
  const res = await api(`/api/key/delete?frame=${studio.frame}`, { method: "POST" });
  await loadState(await res.json());
  message(`deleted the keys at frame ${studio.frame}`);
  await gotoFrame(studio.frame);
}

async function moveKey() {
  const to = Number($("moveTo").value);
  const res = await api(`/api/key/move?from=${studio.frame}&to=${to}`, { method: "POST" });
  await loadState(await res.json());
  message(`moved the keys at frame ${studio.frame} to ${to}`);
  await gotoFrame(to);
}

async function setLength() {
  const res = await api(`/api/length?fps=${$("fps").value}&frames=${$("frames").value}`, { method: "POST" });
  await loadState(await res.json());
  await gotoFrame(Math.min(studio.frame, studio.state.frames - 1));
}

async function save() {
  const res = await api("/api/save?path=" + encodeURIComponent($("saveName").value), { method: "POST" });
  const j = await res.json();
  message("saved " + j.saved);
  document.body.dataset.saved = j.saved;
}

async function openFile() {
  const res = await api("/api/open?path=" + encodeURIComponent($("openName").value), { method: "POST" });
  $("saveName").value = "";
  $("videoName").value = "";
  studio.touched.clear();
  await loadState(await res.json());
  await gotoFrame(0);
}

function stopPlaying() {
  studio.playing = false;
  $("play").textContent = "▶";
}

/// Plays the timeline as drafts, as fast as they come but no faster than its fps.
async function play() {
  if (studio.playing) return stopPlaying();
  studio.playing = true;
  document.body.dataset.playing = "1";
  $("play").textContent = "■";
  studio.fromFrame = true;
  let f = studio.frame;
  // Frames are due on the timeline's clock (start + n / fps), so a slow one does not slow the rest.
  const start = performance.now();
  studio.playTimes = [];
  for (let n = 1; studio.playing; n++) {
    f = (f + 1) % studio.state.frames;
    studio.frame = f;
    $("scrub").value = String(f);
    $("frame").value = String(f);
    const gen = ++studio.gen;
    try {
      const blob = await fetchView(gen, "draft", undefined);
      if (blob && (await drawBlob(blob, gen, false))) studio.playTimes.push(performance.now());
      showStats();
    } catch (e) {
      fail(e);
      break;
    }
    const wait = start + (n * 1000) / studio.state.fps - performance.now();
    if (wait > 0) await new Promise((r) => setTimeout(r, wait));
  }
  stopPlaying();
  await gotoFrame(studio.frame);
  document.body.dataset.playing = "0";
}

// ---- start ----

function on(id, ev, f) {
  $(id).addEventListener(ev, (e) => Promise.resolve(f(e)).catch(fail));
}

async function main() {
  await loadState();
  buildControls();
  setupCanvas();
  on("scrub", "input", () => gotoFrame(Number($("scrub").value)));
  on("frame", "change", () => gotoFrame(Number($("frame").value)));
  on("addKey", "click", addKey);
  on("deleteKey", "click", deleteKey);
  on("moveKey", "click", moveKey);
  on("setLength", "click", setLength);
  on("save", "click", save);
  on("open", "click", openFile);
  on("play", "click", play);
  await gotoFrame(0);
  document.body.dataset.ready = "1";
}

main().catch(fail);
