// julia4d studio: the graph editor. Every numeric track's components as curves over the frames,
// drawn from the server's samples (/api/curves: what the timeline evaluates at each frame, so
// the page never interpolates by itself); keys dragged in time and value, bezier controls
// dragged in value, each key's interpolation and values shown and typed.
"use strict";

(function () {
  const COLORS = ["#ff7a6b", "#7fd67f", "#6fa8ff", "#f0c050", "#d08cff", "#50d0d0"];
  const graph = {
    tracks: [],   // /api/tracks' tracks
    curves: {},   // path -> [component][sample index] (null where undefined)
    frames: [],   // the frames sampled
    show: "all",  // the curve shown: "all" or "path#component"
    selected: null,  // {path, c, frame}
    drag: null,   // {kind: "key"|"in"|"out", path, c, frame, x, y}
    box: null,    // {f0, f1, v0, v1}: the visible frame and value ranges
  };
  window.graph = graph;
  const hooks = (window.studioHooks = window.studioHooks || {});
  /// The curves the graph can show: every component of every keyed (or formula, audio) numeric track.
  function series() {
    const out = [];
    for (const t of graph.tracks) {
      if (t.form === "choice" || !graph.curves[t.path]) continue;
      const names = t.width > 1 ? t.components : [null];
      names.forEach((n, c) => out.push({ track: t, c, id: t.path + "#" + c, label: n ? t.path + "." + n : t.path }));
    }
    return out;
  }

  function visible() {
    const all = series();
    return graph.show === "all" ? all : all.filter((s) => s.id === graph.show);
  }

  function keyValue(k, c) { return Array.isArray(k.value) ? k.value[c] : k.value; }

  /// A bezier control as the timeline reads it: the key's own, or a third of the way along.
  function control(t, i, c, which) {
    const k = t.keys[i];
    if (which === "out") {
      const b = t.keys[i + 1];
      return k.out.length ? k.out[c] : keyValue(k, c) + (keyValue(b, c) - keyValue(k, c)) / 3;
    }
    const a = t.keys[i - 1];
    return k.in.length ? k.in[c] : keyValue(k, c) - (keyValue(k, c) - keyValue(a, c)) / 3;
  }

  /// The handles a key shows: out when its segment is bezier, in when the one before it is.
  function handles(t, i) {
    const h = [];
    const k = t.keys[i];
    if (k.interp === "bezier" && i + 1 < t.keys.length)
      h.push({ which: "out", frame: k.frame + (t.keys[i + 1].frame - k.frame) / 3 });
    if (i > 0 && t.keys[i - 1].interp === "bezier")
      h.push({ which: "in", frame: k.frame - (k.frame - t.keys[i - 1].frame) / 3 });
    return h;
  }

  function fitBox() {
    let v0 = Infinity, v1 = -Infinity;
    let f1 = Math.max(1, (studio.state ? studio.state.frames : 2) - 1);
    for (const s of visible()) {
      for (const v of graph.curves[s.track.path][s.c]) if (v !== null) (v0 = Math.min(v0, v)), (v1 = Math.max(v1, v));
      s.track.keys.forEach((k, i) => {
        f1 = Math.max(f1, k.frame);
        const vs = [keyValue(k, s.c)].concat(handles(s.track, i).map((h) => control(s.track, i, s.c, h.which)));
        for (const v of vs) (v0 = Math.min(v0, v)), (v1 = Math.max(v1, v));
      });
    }
    if (!Number.isFinite(v0)) (v0 = 0), (v1 = 1);
    if (v1 - v0 < 1e-9) (v0 -= 0.5), (v1 += 0.5);
    const m = (v1 - v0) * 0.12;
    graph.box = { f0: 0, f1, v0: v0 - m, v1: v1 + m };
  }

  const PAD = { l: 54, r: 10, t: 8, b: 18 };
  function canvas() { return document.getElementById("graphCanvas"); }
  function toX(f) {
    const w = canvas().width, b = graph.box;
    return PAD.l + ((f - b.f0) / (b.f1 - b.f0 || 1)) * (w - PAD.l - PAD.r);
  }
  function toY(v) {
    const h = canvas().height, b = graph.box;
    return PAD.t + (1 - (v - b.v0) / (b.v1 - b.v0)) * (h - PAD.t - PAD.b);
  }
  function toFrame(x) {
    const w = canvas().width, b = graph.box;
    return b.f0 + ((x - PAD.l) / (w - PAD.l - PAD.r)) * (b.f1 - b.f0);
  }
  function toValue(y) {
    const h = canvas().height, b = graph.box;
    return b.v0 + (1 - (y - PAD.t) / (h - PAD.t - PAD.b)) * (b.v1 - b.v0);
  }

  /// The canvas point (client coordinates) of a key, for the browser test and the inspector.
  graph.keyPoint = function (path, c, frame) {
    const t = graph.tracks.find((x) => x.path === path);
    const k = t.keys.find((x) => x.frame === frame);
    const r = canvas().getBoundingClientRect();
    const sx = r.width / canvas().width, sy = r.height / canvas().height;
    return [r.left + toX(k.frame) * sx, r.top + toY(keyValue(k, c)) * sy];
  };
  graph.toClient = function (frame, value) {
    const r = canvas().getBoundingClientRect();
    return [r.left + (toX(frame) * r.width) / canvas().width, r.top + (toY(value) * r.height) / canvas().height];
  };

  function draw() {
    const cv = canvas();
    if (!cv || !graph.box) return;
    const ctx = cv.getContext("2d");
    ctx.fillStyle = "#111317";
    ctx.fillRect(0, 0, cv.width, cv.height);
    const b = graph.box;
    ctx.font = "10px ui-monospace, monospace";
    ctx.strokeStyle = "#262a31";
    ctx.fillStyle = "#7d8594";
    for (let i = 0; i <= 4; i++) {
      const v = b.v0 + ((b.v1 - b.v0) * i) / 4, y = toY(v);
      ctx.beginPath(); ctx.moveTo(PAD.l, y); ctx.lineTo(cv.width - PAD.r, y); ctx.stroke();
      ctx.fillText(String(Number(v.toPrecision(4))), 2, y + 3);
    }
    const step = Math.max(1, Math.pow(10, Math.floor(Math.log10((b.f1 - b.f0) / 4 || 1))));
    for (let f = 0; f <= b.f1; f += step * (((b.f1 - b.f0) / step) > 12 ? 5 : 1)) {
      const x = toX(f);
      ctx.beginPath(); ctx.moveTo(x, PAD.t); ctx.lineTo(x, cv.height - PAD.b); ctx.stroke();
      ctx.fillText(String(f), x - 4, cv.height - 5);
    }
    if (studio.state && studio.state.frames - 1 < b.f1) {  // keys past the last frame
      ctx.fillStyle = "rgba(255,255,255,0.04)";
      ctx.fillRect(toX(studio.state.frames - 1), PAD.t, cv.width - PAD.r - toX(studio.state.frames - 1), cv.height - PAD.t - PAD.b);
    }
    visible().forEach((s, n) => {
      const color = COLORS[(graph.show === "all" ? n : series().findIndex((x) => x.id === s.id)) % COLORS.length];
      const vals = graph.curves[s.track.path][s.c];
      ctx.strokeStyle = color;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      let pen = false;
      graph.frames.forEach((f, i) => {
        if (vals[i] === null) return (pen = false);
        const x = toX(f), y = toY(vals[i]);
        if (pen) ctx.lineTo(x, y);
        else ctx.moveTo(x, y);
        pen = true;
      });
      ctx.stroke();
      s.track.keys.forEach((k, i) => {
        const sel = graph.selected && graph.selected.path === s.track.path && graph.selected.c === s.c && graph.selected.frame === k.frame;
        let f = k.frame, v = keyValue(k, s.c);
        const d = graph.drag;
        if (d && d.kind === "key" && d.path === s.track.path && d.frame === k.frame && d.c === s.c) (f = d.toFrame), (v = d.toValue);
        if (sel)
          for (const h of handles(s.track, i)) {
            const hv = d && d.kind === h.which && d.path === s.track.path && d.frame === k.frame ? d.toValue : control(s.track, i, s.c, h.which);
            ctx.strokeStyle = "#aeb5c1";
            ctx.lineWidth = 1;
            ctx.beginPath(); ctx.moveTo(toX(f), toY(v)); ctx.lineTo(toX(h.frame), toY(hv)); ctx.stroke();
            ctx.fillStyle = "#aeb5c1";
            ctx.beginPath(); ctx.arc(toX(h.frame), toY(hv), 3.5, 0, 2 * Math.PI); ctx.fill();
          }
        ctx.fillStyle = sel ? "#ffffff" : color;
        const x = toX(f), y = toY(v), r = sel ? 5.5 : 4.5;
        ctx.beginPath(); ctx.moveTo(x, y - r); ctx.lineTo(x + r, y); ctx.lineTo(x, y + r); ctx.lineTo(x - r, y); ctx.closePath(); ctx.fill();
      });
    });
    const x = toX(studio.frame);
    ctx.strokeStyle = "#f0b030";
    ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(x, PAD.t); ctx.lineTo(x, cv.height - PAD.b); ctx.stroke();
  }
  graph.draw = draw;

  /// What lies under a canvas point: a handle of the selected key, else the nearest key.
  function hit(x, y) {
    const near = (px, py) => Math.hypot(px - x, py - y) < 8;
    const sel = graph.selected;
    if (sel) {
      const t = graph.tracks.find((tr) => tr.path === sel.path);
      const i = t ? t.keys.findIndex((k) => k.frame === sel.frame) : -1;
      if (i >= 0)
        for (const h of handles(t, i))
          if (near(toX(h.frame), toY(control(t, i, sel.c, h.which)))) return { kind: h.which, path: t.path, c: sel.c, frame: sel.frame };
    }
    for (const s of visible())
      for (const k of s.track.keys)
        if (near(toX(k.frame), toY(keyValue(k, s.c)))) return { kind: "key", path: s.track.path, c: s.c, frame: k.frame };
    return null;
  }

  function point(ev) {
    const r = canvas().getBoundingClientRect();
    return [((ev.clientX - r.left) * canvas().width) / r.width, ((ev.clientY - r.top) * canvas().height) / r.height];
  }

  async function send(path, frame, lines) {
    // One undo step; loading the state again makes the timeline hook fetch the tracks and curves.
    await recordedEdit(() => api(`/api/key/edit?path=${encodeURIComponent(path)}&frame=${frame}`, {
      method: "POST", body: lines.join("\n") + "\n", headers: { "Content-Type": "text/plain" },
    }));
  }

  /// The whole value (every component) of a key with component c replaced.
  function withComponent(list, c, v) {
    if (!Array.isArray(list)) return v;
    const a = list.slice();
    a[c] = v;
    return a;
  }

  function controlVector(t, i, which, c, v) {
    const k = t.keys[i];
    const n = Array.isArray(k.value) ? k.value.length : 1;
    const full = [];
    for (let j = 0; j < n; j++) full.push(j === c ? v : control(t, i, j, which));
    return full;
  }

  async function finishDrag(d) {
    const t = graph.tracks.find((x) => x.path === d.path);
    const i = t.keys.findIndex((k) => k.frame === d.frame);
    const k = t.keys[i];
    if (d.kind === "key") {
      const lines = [];
      if (d.toFrame !== d.frame) lines.push("frame=" + d.toFrame);
      if (d.toValue !== keyValue(k, d.c)) lines.push("value=" + valueText(withComponent(k.value, d.c, d.toValue)));
      if (!lines.length) return;
      graph.selected = { path: d.path, c: d.c, frame: d.toFrame };
      await send(d.path, d.frame, lines);
      message(`moved the ${d.path} key to frame ${d.toFrame}, value ${fmtNum(d.toValue)}`);
    } else {
      await send(d.path, d.frame, [d.kind + "=" + valueText(controlVector(t, i, d.kind, d.c, d.toValue))]);
    }
  }

  function setup(box) {
    box.innerHTML = `
      <div class="row graphbar"><strong>Graph</strong>
        <label>curve <select id="graphShow"></select></label>
        <span id="graphKey" class="grow"></span></div>
      <canvas id="graphCanvas" width="760" height="190"></canvas>`;
    const cv = canvas();
    const show = document.getElementById("graphShow");
    show.addEventListener("change", () => { graph.show = show.value; fitBox(); draw(); });
    cv.addEventListener("pointerdown", (ev) => {
      const [x, y] = point(ev);
      const h = hit(x, y);
      if (!h) return;
      if (h.kind === "key") graph.selected = { path: h.path, c: h.c, frame: h.frame };
      const t = graph.tracks.find((tr) => tr.path === h.path);
      const i = t.keys.findIndex((k) => k.frame === h.frame);
      graph.drag = Object.assign(h, {
        x, y, toFrame: h.frame,
        toValue: h.kind === "key" ? keyValue(t.keys[i], h.c) : control(t, i, h.c, h.kind),
        startValue: h.kind === "key" ? keyValue(t.keys[i], h.c) : control(t, i, h.c, h.kind),
      });
      try { cv.setPointerCapture(ev.pointerId); } catch (e) { /* synthetic pointers */ }
      inspector();
      draw();
    });
    cv.addEventListener("pointermove", (ev) => {
      const d = graph.drag;
      if (!d) return;
      const [x, y] = point(ev);
      d.toValue = d.startValue + toValue(y) - toValue(d.y);
      if (d.kind === "key") d.toFrame = Math.max(0, Math.round(d.frame + toFrame(x) - toFrame(d.x)));
      draw();
      inspector();
    });
    const end = () => {
      const d = graph.drag;
      graph.drag = null;
      if (d) finishDrag(d).catch((e) => { fail(e); refreshGraph().catch(fail); });
    };
    cv.addEventListener("pointerup", end);
    cv.addEventListener("pointercancel", end);
  }

  /// The selected key's frame, value, interpolation and controls, shown and typed.
  function inspector() {
    const box = document.getElementById("graphKey");
    const sel = graph.selected;
    const t = sel && graph.tracks.find((x) => x.path === sel.path);
    const i = t ? t.keys.findIndex((k) => k.frame === sel.frame) : -1;
    if (i < 0) {
      box.textContent = "click a key to select it; drag it in time and value";
      return;
    }
    const k = t.keys[i], d = graph.drag;
    const name = t.width > 1 ? t.path + "." + t.components[sel.c] : t.path;
    if (d) {
      box.textContent = `${name}: frame ${d.toFrame}, ${d.kind === "key" ? "value" : d.kind} ${fmtNum(d.toValue)}`;
      return;
    }
    box.innerHTML = "";
    const field = (label, value, key, onChange) => {
      const inp = Object.assign(document.createElement("input"), { type: "number", value, className: "n4", step: "any" });
      inp.dataset.graph = key;
      inp.addEventListener("change", () => Promise.resolve(onChange(Number(inp.value))).catch(fail));
      const l = document.createElement("label");
      l.append(label + " ", inp);
      box.append(l, " ");
    };
    box.append(name + " ");
    field("frame", k.frame, "frame", (v) => {
      graph.selected.frame = v;
      return send(t.path, k.frame, ["frame=" + v]);
    });
    field("value", fmtNum(keyValue(k, sel.c)), "value", (v) => send(t.path, k.frame, ["value=" + valueText(withComponent(k.value, sel.c, v))]));
    const interp = document.createElement("select");
    for (const n of ["smooth", "linear", "ease", "step", "bezier"]) interp.add(new Option(n, n, false, n === k.interp));
    interp.dataset.graph = "interp";
    interp.addEventListener("change", () => send(t.path, k.frame, ["interp=" + interp.value]).catch(fail));
    const l = document.createElement("label");
    l.append("interp ", interp);
    box.append(l, " ");
    for (const h of handles(t, i))
      field(h.which, fmtNum(control(t, i, sel.c, h.which)), h.which,
        (v) => send(t.path, k.frame, [h.which + "=" + valueText(controlVector(t, i, h.which, sel.c, v))]));
    // This key of this track only ("Delete key" under the view takes every key at the frame).
    const del = Object.assign(document.createElement("button"), { textContent: "delete key", title: `delete the ${t.path} key at frame ${k.frame}` });
    del.dataset.graph = "delete";
    del.addEventListener("click", () => {
      graph.selected = null;
      send(t.path, k.frame, ["delete=1"]).then(() => message(`deleted the ${t.path} key at frame ${k.frame}`)).catch(fail);
    });
    box.append(del);
  }

  async function refreshGraph() {
    const box = document.getElementById("graph");
    if (!box.firstChild) setup(box);
    const [tracks, curves] = await Promise.all([
      api("/api/tracks").then((r) => r.json()), api("/api/curves").then((r) => r.json()),
    ]);
    graph.data = tracks;
    graph.tracks = tracks.tracks;
    graph.curves = curves.curves;
    graph.frames = curves.frames;
    const show = document.getElementById("graphShow");
    const all = series();
    show.innerHTML = "";
    show.add(new Option("all", "all"));
    for (const s of all) show.add(new Option(s.label, s.id));
    if (graph.show !== "all" && !all.some((s) => s.id === graph.show)) graph.show = "all";
    show.value = graph.show;
    if (graph.selected && !graph.tracks.some((t) => t.path === graph.selected.path && t.keys.some((k) => k.frame === graph.selected.frame)))
      graph.selected = null;
    fitBox();
    draw();
    inspector();
    document.body.dataset.graphDrawn = String((Number(document.body.dataset.graphDrawn) || 0) + 1);
    return tracks;
  }
  graph.refresh = refreshGraph;

  (hooks.timeline = hooks.timeline || []).push(() => refreshGraph());
  (hooks.frame = hooks.frame || []).push(() => draw());
})();
