// julia4d studio: the live view, the controls and the timeline editor (over 500 lines: the state
// every other script hooks into, and its start-up). Plain JavaScript, no build step; the server
// embeds this file. The session token came in the address once: the server moved it into an
// HttpOnly cookie that every request carries, and it leaves the address bar (and the history) here.
"use strict";

if (new URLSearchParams(location.search).has("token")) history.replaceState(null, "", location.pathname);
const $ = (id) => document.getElementById(id);
// Each page load is its own client with its own request counter: a reload or a second tab
// draws at once instead of waiting for a counter the server saw from another page.
const CLIENT = Array.from(crypto.getRandomValues(new Uint8Array(12)), (b) => b.toString(16).padStart(2, "0")).join("");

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
  undo: [],          // [{server, before, after}]: view snapshots around each edit (server: a timeline edit too)
  redo: [],
  client: CLIENT,
};
window.studio = studio;

// The page's other parts (graph.js, look_panel.js, tracks.js, loaded first) register functions
// in window.studioHooks: controls (after the controls are built), timeline (the state changed),
// frame (the scrubber moved), play (playback started or stopped); nextFrame(f) picks the frame
// playback shows next (the soundtrack's clock when there is one).
const hooks = window.studioHooks || {};
async function hook(name, ...args) {
  for (const f of hooks[name] || []) await f(...args);
}

async function api(path, options = {}) {
  const res = await fetch(path, Object.assign({ credentials: "same-origin" }, options));
  if (!res.ok && res.status !== 204 && !(options.allow || []).includes(res.status)) {
    const text = (await res.text()).trim();
    const err = new Error(text || res.status + " " + res.statusText);
    err.status = res.status;
    throw err;
  }
  if (res.ok) clearError();  // an old error goes once something succeeds
  return res;
}

function clearError() {
  const m = $("message");
  if (m.className === "error") message("", false);
}

function message(text, isError) {
  const m = $("message");
  m.textContent = text;
  m.title = text;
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
  const part = (k) => (s[k] ? `${k} ${s[k].render} ms + ${s[k].format || "png"} ${s[k].encode} ms (${s[k].size})` : "");
  const lat = studio.latency;
  const last = (a) => (a.length ? a[a.length - 1].toFixed(1) + " ms" : "–");
  $("stats").textContent = [part("draft"), part("first"), part("full"),
    `drag→draft ${last(lat.draft)}, →1 sample ${last(lat.first)}, →full ${last(lat.full)}`]
    .filter((x) => x).join(" | ");
}

/// POSTs a render of the view (the timeline frame's, or the edited scene's lines) with `params`;
/// null when the page's counter was overtaken on the way (400 stale counter).
async function postRender(gen, params, signal) {
  const query = `client=${CLIENT}&gen=${gen}&${params}` + (studio.fromFrame ? `&frame=${studio.frame}` : "");
  try {
    return await api("/api/render?" + query, {
      method: "POST", body: studio.fromFrame ? "" : sceneLines(), signal,
      headers: { "Content-Type": "text/plain" },
    });
  } catch (e) {
    if (e.status === 400 && /stale counter/.test(e.message)) return null;  // overtaken on the way
    throw e;
  }
}

async function fetchView(gen, quality, signal) {
  const res = await postRender(gen, `quality=${quality}`, signal);
  if (!res || res.status === 204) return null;  // a newer view superseded this one
  const cam = res.headers.get("X-Camera");
  if (cam) studio.camera = JSON.parse(cam);
  studio.lastStats[quality] = {
    render: res.headers.get("X-Render-Ms"), encode: res.headers.get("X-Encode-Ms"), size: res.headers.get("X-Size"),
  };
  return res.blob();
}

/// Puts a full-size image's own pixels (RGBA, from a steps answer) on the canvas: no decode, no
/// blob. Same rules as drawBlob.
function drawPixels(head, bytes, gen, final) {
  if (gen < studio.drawnGen || (gen === studio.drawnGen && studio.drawnFull === gen)) return false;
  const [w, h] = head.size.split("x").map(Number);
  const canvas = $("canvas");
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  canvas.getContext("2d", { alpha: false }).putImageData(new ImageData(new Uint8ClampedArray(bytes.buffer), w, h), 0, 0);
  studio.drawnGen = gen;
  studio.draws++;
  if (final) studio.drawnFull = gen;
  return true;
}

/// The full frame's two steps in one streamed answer (quality=steps, format=rgba): each image is
/// a line of JSON (step, format, bytes, size, timings, camera) and then its pixels. onImage(head,
/// bytes) runs as each arrives; the antialiased image comes from the same render as the first
/// step, whose one-ray-a-pixel pass it goes on from. Ends early (no error) when superseded.
async function fetchSteps(gen, signal, onImage) {
  const res = await postRender(gen, "quality=steps&format=rgba&wait=1", signal);
  if (!res || res.status === 204) return;
  const reader = res.body.getReader();
  let line = [], head = null, png = null, got = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) return;
    for (let i = 0; i < value.length;) {
      if (!head) {
        const nl = value.indexOf(10, i);
        line.push(value.subarray(i, nl < 0 ? value.length : nl));
        if (nl < 0) break;
        i = nl + 1;
        const text = new Uint8Array(line.reduce((n, a) => n + a.length, 0));
        line.reduce((at, a) => (text.set(a, at), at + a.length), 0);
        head = JSON.parse(new TextDecoder().decode(text));
        line = [];
        if (head.error) throw new Error(head.error);
        png = new Uint8Array(head.bytes);
        got = 0;
      }
      const n = Math.min(png.length - got, value.length - i);
      png.set(value.subarray(i, i + n), got);
      got += n;
      i += n;
      if (got === png.length) {
        if (head.camera) studio.camera = head.camera;
        studio.lastStats[head.step] = { render: head.renderMs, encode: head.encodeMs, size: head.size, format: head.format };
        onImage(head, png);
        head = null;
      }
    }
  }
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
      // The full frame comes in two steps, one ray a pixel first, then antialiased: one render
      // on the server, streamed in one answer, each image drawn as it arrives.
      if (studio.pending) continue;
      const controller = new AbortController();
      studio.fullController = controller;
      const tFull = performance.now();
      const shown = (quality, tGot) => {
        record(quality, t0, tFull, tGot);
        if (quality === "full") document.body.dataset.renderedGen = String(gen);
        showStats();
      };
      try {
        if (Number(studio.values["image.samples"]) > 1) {
          await fetchSteps(gen, controller.signal, (head, bytes) => {
            const tGot = performance.now();
            if (!studio.pending && drawPixels(head, bytes, gen, head.step === "full")) shown(head.step, tGot);
            // The refinement waits for this (up to 250 ms), so the first step had both cores.
            if (head.step === "first")
              fetch(`/api/render/continue?client=${CLIENT}&gen=${gen}`, { method: "POST", credentials: "same-origin" }).catch(() => {});
          });
        } else {
          const full = await fetchView(gen, "full", controller.signal);
          const tGot = performance.now();
          if (full && !studio.pending && (await drawBlob(full, gen, true))) shown("full", tGot);
        }
      } catch (e) {
        if (e.name !== "AbortError") throw e;
      }
      studio.fullController = null;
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
      if (input.type === "range" && f.span) centre(input, v, f.span);
      input.value = input.type === "range" || input.tagName === "SELECT" ? v : fmtNum(v);
    }
    if (f.row) f.row.classList.toggle("touched", studio.touched.has(f.path));
  }
}

/// A change typed or chosen in a field; `inGesture`: part of a slider drag (one undo step for
/// the whole drag, begun by beginEdit()).
function onEdit(path, component, raw, isNumber, inGesture) {
  let v = raw;
  if (isNumber) {
    if (String(raw).trim() === "") return;
    v = Number(raw);
    if (!Number.isFinite(v)) return;
  }
  if (!inGesture) beginEdit();
  setValue(path, component, v);
  if (!inGesture) endEdit();
  syncFields();
  refresh();
}

/// A fine slider covers value ± span around where it was let go (not the whole range): the
/// mu sliders move about 0.0015 a pixel instead of 0.024.
function centre(range, v, span) {
  range.min = String(v - span);
  range.max = String(v + span);
}

/// A labelled slider + number field for a number or one component of a vector; with `span`,
/// a fine slider (centre()).
function slider(parent, label, path, component, min, max, step, span) {
  const row = document.createElement("div");
  row.className = "ctl";
  row.innerHTML = `<label title="${path}${component === undefined ? "" : "." + componentNames(path)[component]}">${label}</label>`;
  const range = document.createElement("input");
  Object.assign(range, { type: "range", min, max, step });
  const num = document.createElement("input");
  Object.assign(num, { type: "number", step });
  num.dataset.key = path + (component === undefined ? "" : "." + componentNames(path)[component]);
  range.addEventListener("pointerdown", () => beginEdit());
  range.addEventListener("input", () => onEdit(path, component, range.value, true, true));
  range.addEventListener("change", () => {
    endEdit();
    if (span) centre(range, Number(range.value), span);
  });
  num.addEventListener("change", () => onEdit(path, component, num.value, true));
  row.append(range, num);
  parent.append(row);
  studio.fields.push({ path, component, inputs: [range, num], row, span });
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
  ["r", "i", "j", "k"].forEach((n, i) => slider(c, "mu." + n, "fractal.mu", i, -1.5, 1.5, 0.0001, 0.1));
  slider(c, "max iterations", "fractal.max_iterations", undefined, 1, 32, 1);
  choice(c, "algebra", "fractal.algebra");
  choice(c, "method", "march.method");
  slider(c, "z resolution", "march.z_resolution", undefined, 50, 4000, 10);
  choice(c, "normals", "shading.normals");
  slider(c, "ambient", "shading.ambient", undefined, 0, 1, 0.01);
  slider(c, "specular", "shading.specular", undefined, 0, 1, 0.01);
  slider(c, "shininess", "shading.shininess", undefined, 1, 128, 1);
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
  $("unsaved").hidden = !st.dirty;
  document.title = (st.dirty ? "* " : "") + "julia4d studio";
  document.body.dataset.dirty = st.dirty ? "1" : "0";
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
    m.addEventListener("click", () => gotoFrame(Math.min(f, st.frames - 1)).catch(fail));
    marks.append(m);
  }
  hook("timeline", st).catch(fail);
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
  hook("frame", f).catch(fail);
  await refresh();
}

// ---- keys ----

/// The key the key buttons act on at the scrubber's frame: one there, or on the last frame a
/// key past the end (w-sweep's 180 is drawn at 179).
function keyAtFrame(f) {
  const keys = studio.state.keyFrames;
  if (keys.includes(f)) return f;
  const near = keys.filter((k) => Math.round(k) === f || (f === studio.state.frames - 1 && k > f));
  return near.length ? near[near.length - 1] : null;
}

async function addKey() {
  const f = studio.frame;
  const commit = await timelineEdit(() => api(`/api/key?frame=${f}&interp=${$("interp").value}`, {
    method: "POST", body: keyingLines(), headers: { "Content-Type": "text/plain" },
  }));
  commit();
  const skipped = studio.state.skipped || [];
  message(`key at frame ${f}` + (skipped.length ? ` (not keyed, driven by a formula or audio: ${skipped.join(", ")})` : ""));
}

async function deleteKey() {
  const k = keyAtFrame(studio.frame);
  if (k === null) return message(`no key at frame ${studio.frame}`, true);
  const commit = await timelineEdit(() => api(`/api/key/delete?frame=${k}`, { method: "POST" }));
  await gotoFrame(studio.frame);
  commit();
  message(`deleted the keys at frame ${k}`);
}

async function moveKey() {
  const raw = $("moveTo").value.trim();
  const to = Number(raw);
  if (raw === "" || !Number.isInteger(to) || to < 0) return message("Move key to: type the frame to move the key to", true);
  const k = keyAtFrame(studio.frame);
  if (k === null) return message(`no key at frame ${studio.frame}`, true);
  const commit = await timelineEdit(() => api(`/api/key/move?from=${k}&to=${to}`, { method: "POST" }));
  await gotoFrame(to);
  commit();
  message(`moved the keys at frame ${k} to ${to}`);
}

async function setLength() {
  const commit = await timelineEdit(() => api(`/api/length?fps=${$("fps").value}&frames=${$("frames").value}`, { method: "POST" }));
  await gotoFrame(Math.min(studio.frame, studio.state.frames - 1));
  commit();
}

/// Saves; another existing file is overwritten only after the user says so.
async function save() {
  const name = $("saveName").value;
  let res = await api("/api/save?path=" + encodeURIComponent(name), { method: "POST", allow: [409] });
  if (res.status === 409) {
    if (!window.confirm(`${name} exists. Overwrite it?`)) return message("not saved");
    res = await api("/api/save?overwrite=1&path=" + encodeURIComponent(name), { method: "POST" });
  }
  const j = await res.json();
  await loadState();
  message("saved " + j.saved);
  document.body.dataset.saved = j.saved;
}

async function openFile() {
  const res = await api("/api/open?path=" + encodeURIComponent($("openName").value), { method: "POST" });
  if (studio.state.dirty && !window.confirm("The timeline has unsaved changes. Open another file anyway?")) return;
  $("saveName").value = "";
  $("videoName").value = "";
  studio.touched.clear();
  studio.undo = [];
  studio.redo = [];
  showUndo();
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
  await hook("play", true);
  // Frames are due on the timeline's clock (start + n / fps), so a slow one does not slow the
  // rest; with a soundtrack, tracks.js's nextFrame picks the frame the sound has reached.
  const start = performance.now();
  studio.playTimes = [];
  for (let n = 1; studio.playing; n++) {
    f = hooks.nextFrame ? hooks.nextFrame(f) : (f + 1) % studio.state.frames;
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
  await hook("play", false);
  await gotoFrame(studio.frame);
  document.body.dataset.playing = "0";
}

// ---- video jobs: web/jobs.js ----

// ---- start ----

function on(id, ev, f) {
  $(id).addEventListener(ev, (e) => Promise.resolve(f(e)).catch(fail));
}

async function main() {
  await loadState();
  showUndo();
  document.addEventListener("keydown", onKey);
  $("shortcuts").title = SHORTCUTS;
  // Leaving with unsaved timeline edits asks first (the browser's own prompt).
  window.addEventListener("beforeunload", (ev) => {
    if (!studio.state || !studio.state.dirty) return;
    ev.preventDefault();
    ev.returnValue = "";
  });
  buildControls();
  await hook("controls");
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
  on("undo", "click", undo);
  on("redo", "click", redo);
  await gotoFrame(0);
  document.body.dataset.ready = "1";
}

main().catch(fail);
