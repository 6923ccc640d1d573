// julia4d studio: the track list. Each track with its keys' values, formula tracks as text
// (a syntax error is shown at its column), audio tracks drawn over the soundtrack's waveform
// and their band's envelope; and the soundtrack itself, played in sync when the timeline plays
// (playback then follows the sound's clock).
"use strict";

(function () {
  const hooks = (window.studioHooks = window.studioHooks || {});
  const tracks = { audio: null, list: [], audioTracks: [] };
  window.tracksView = tracks;
  const $ = (id) => document.getElementById(id);

  function fmt(v) {
    if (Array.isArray(v) && v.length === 1) return fmtNum(v[0]);
    if (Array.isArray(v)) return "[" + v.map((x) => fmtNum(x)).join(", ") + "]";
    return fmtNum(v);
  }

  function span(text, cls) {
    const s = document.createElement("span");
    s.textContent = text;
    if (cls) s.className = cls;
    return s;
  }

  /// Sends the formulas of a track; a syntax error comes back with its formula and column.
  async function setFormulas(path, form, formulas, inputs, errorBox) {
    errorBox.textContent = "";
    const res = await recordedEdit(() => fetch(`/api/formula?path=${encodeURIComponent(path)}&form=${form}`, {
      method: "POST", body: formulas.join("\n") + "\n", credentials: "same-origin",
      headers: { "Content-Type": "text/plain" },
    }));
    if (!res.ok) {
      const text = await res.text();
      let err = null;
      try { err = JSON.parse(text); } catch (e) { /* a plain one-line error */ }
      if (!err) throw new Error(text.trim());
      showError(err, formulas, inputs, errorBox);
      return false;
    }
    message(`${path}: ${form} set`);
    return true;
  }

  /// The formula with a caret under the bad character, and the character selected in its field.
  function showError(err, formulas, inputs, box) {
    const f = formulas[err.component] || "";
    box.dataset.column = String(err.column);
    box.dataset.component = String(err.component);
    box.textContent = `${f}\n${" ".repeat(Math.max(0, err.column - 1))}^ column ${err.column}: ${err.error}`;
    const input = inputs[Math.min(err.component, inputs.length - 1)];
    if (input) {
      input.classList.add("bad");
      input.focus();
      input.setSelectionRange(err.column - 1, err.column);
    }
    message(`formula, column ${err.column}: ${err.error}`, true);
  }

  function formulaEditor(parent, t, form) {
    const names = t.width > 1 ? t.components : [null];
    const list = form === "expr" ? t.expr : t.add;
    const wrap = document.createElement("div");
    wrap.className = "formulas";
    const inputs = names.map((n, i) => {
      const inp = Object.assign(document.createElement("input"), { value: list[i] || "", spellcheck: false, size: 28 });
      inp.dataset.formula = t.path + (n ? "." + n : "") + ":" + form;
      inp.title = (n ? n + ": " : "") + "a formula of t, f, T, fps (Enter sets it)";
      inp.addEventListener("input", () => inp.classList.remove("bad"));
      wrap.append(span((n ? n + " " : "") + (form === "add" ? "+ " : "= ")), inp);
      return inp;
    });
    const err = document.createElement("pre");
    err.className = "formula-error";
    err.dataset.formulaError = t.path + ":" + form;
    const apply = () => setFormulas(t.path, form, inputs.map((i) => i.value), inputs, err).catch(fail);
    for (const i of inputs) i.addEventListener("keydown", (ev) => { if (ev.key === "Enter") apply(); });
    const b = Object.assign(document.createElement("button"), { textContent: "Set" });
    b.dataset.setFormula = t.path + ":" + form;
    b.addEventListener("click", apply);
    wrap.append(b);
    parent.append(wrap, err);
  }

  /// An audio track's band (Hz), attack and release (s) and range (what the band's 0 and 1 map
  /// to, a component each), typed and set as one undo step; the loader judges them on the server.
  function audioEditor(parent, t) {
    const a = t.audio;
    const wrap = document.createElement("div");
    wrap.className = "formulas";
    const list = (v) => [].concat(v).map((x) => String(x)).join(", ");
    const field = (name, value, size) => {
      const inp = Object.assign(document.createElement("input"), { value, size, spellcheck: false });
      inp.dataset.audioField = t.path + ":" + name;
      wrap.append(span(name + " "), inp, " ");
      return inp;
    };
    const lo = field("band", a.band[0], 5), hi = field("to", a.band[1], 5);
    wrap.append(span("Hz "));
    const attack = field("attack", a.attack, 4), release = field("release", a.release, 4);
    const rlo = field("range", list(a.range[0]), 12), rhi = field("to", list(a.range[1]), 12);
    const b = Object.assign(document.createElement("button"), { textContent: "Set" });
    b.dataset.setAudio = t.path;
    const apply = () => (async () => {
      const lines = [`band=[${lo.value}, ${hi.value}]`, "attack=" + attack.value, "release=" + release.value,
        `lo=[${rlo.value}]`, `hi=[${rhi.value}]`];
      await recordedEdit(() => api("/api/audio/track?path=" + encodeURIComponent(t.path), {
        method: "POST", body: lines.join("\n") + "\n", headers: { "Content-Type": "text/plain" },
      }));
      message(`${t.path}: audio band set`);
    })().catch(fail);
    b.addEventListener("click", apply);
    for (const i of [lo, hi, attack, release, rlo, rhi]) i.addEventListener("keydown", (ev) => { if (ev.key === "Enter") apply(); });
    wrap.append(b);
    parent.append(wrap);
  }

  function removeButton(t) {
    const b = Object.assign(document.createElement("button"), { textContent: "×", title: "remove the track " + t.path });
    b.className = "small";
    b.addEventListener("click", () => (async () => {
      await recordedEdit(() => api("/api/track/delete?path=" + encodeURIComponent(t.path), { method: "POST" }));
    })().catch(fail));
    return b;
  }

  function render(list) {
    const box = $("tracks");
    box.innerHTML = "";
    tracks.audioTracks = [];
    for (const t of list) {
      const r = document.createElement("div");
      r.className = "track";
      r.dataset.track = t.path;
      r.append(span(t.path, "path"), span(" " + t.form + " ", "form"), removeButton(t));
      if (t.form === "keys" || t.form === "choice") {
        const keys = document.createElement("div");
        keys.className = "keys";
        for (const k of t.keys) {
          const s = span(`${k.frame}: ${fmt(k.value)} ${k.interp}`, "key");
          s.dataset.frame = k.frame;
          s.title = "go to frame " + k.frame;
          s.addEventListener("click", () => gotoFrame(k.frame).catch(fail));
          keys.append(s);
        }
        r.append(keys);
        if (t.form === "keys") formulaEditor(r, t, "add");
      } else if (t.form === "expr") {
        formulaEditor(r, t, "expr");
        formulaEditor(r, t, "add");
      } else if (t.form === "audio") {
        audioEditor(r, t);
        const cv = Object.assign(document.createElement("canvas"), { width: 760, height: 64 });
        cv.className = "audiotrack";
        cv.dataset.audioTrack = t.path;
        r.append(cv);
        tracks.audioTracks.push({ track: t, canvas: cv });
      }
      box.append(r);
    }
    const add = document.createElement("div");
    add.className = "track newformula";
    const path = Object.assign(document.createElement("input"), { placeholder: "key, e.g. camera.rotate.xw", size: 22, spellcheck: false });
    path.id = "newFormulaPath";
    const text = Object.assign(document.createElement("input"), { placeholder: "formula (vectors: one per component, separated by ;)", size: 34, spellcheck: false });
    text.id = "newFormula";
    const err = document.createElement("pre");
    err.className = "formula-error";
    err.id = "newFormulaError";
    const b = Object.assign(document.createElement("button"), { textContent: "Formula track" });
    b.id = "addFormula";
    b.addEventListener("click", () => setFormulas(path.value.trim(), "expr", text.value.split(";").map((x) => x.trim()), [text], err).catch(fail));
    add.append(span("new "), path, text, b);
    box.append(add, err);
  }

  // ---- the soundtrack ----

  function drawAudio() {
    const a = tracks.audio;
    if (!a || !a.audio) return;
    const curves = window.graph ? window.graph.curves : {};
    for (const { track, canvas } of tracks.audioTracks) {
      const ctx = canvas.getContext("2d");
      const w = canvas.width, h = canvas.height, n = a.waveMin.length;
      const last = Math.max(1, a.frames - 1);
      const x = (f) => (f / last) * (w - 1);
      ctx.fillStyle = "#111317";
      ctx.fillRect(0, 0, w, h);
      // the waveform, min to max over each piece of time
      ctx.fillStyle = "#3b4452";
      for (let i = 0; i < n; i++) {
        const y0 = h / 2 - (a.waveMax[i] * h) / 2, y1 = h / 2 - (a.waveMin[i] * h) / 2;
        const x0 = x(i * a.waveSeconds * a.fps), x1 = x((i + 1) * a.waveSeconds * a.fps);
        ctx.fillRect(Math.floor(x0), y0, Math.max(1, Math.ceil(x1) - Math.floor(x0)), Math.max(1, y1 - y0));
      }
      // the band's envelope, 0..1
      const env = a.envelopes[track.path];
      if (env) {
        ctx.strokeStyle = "#f0b030";
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        env.envelope.forEach((e, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, x(a.envFrames[i]), h - 2 - e * (h - 4)));
        ctx.stroke();
      }
      // the track's value (range low to high) as the timeline evaluates it, where added
      // formulas take it off the envelope
      const c = curves[track.path];
      if (c && track.add.length) {
        const lo = [].concat(track.audio.range[0]), hi = [].concat(track.audio.range[1]);
        ctx.strokeStyle = "#6fa8ff";
        ctx.lineWidth = 1;
        c.forEach((vals, comp) => {
          const span = hi[comp] - lo[comp] || 1;
          ctx.beginPath();
          window.graph.frames.forEach((f, i) => {
            if (vals[i] === null) return;
            (i ? ctx.lineTo : ctx.moveTo).call(ctx, x(f), h - 2 - ((vals[i] - lo[comp]) / span) * (h - 4));
          });
          ctx.stroke();
        });
      }
      ctx.strokeStyle = "#ffffff";
      ctx.beginPath(); ctx.moveTo(x(studio.frame), 0); ctx.lineTo(x(studio.frame), h); ctx.stroke();
      canvas.dataset.drawn = String(studio.frame);
    }
  }

  async function loadAudio(name) {
    const el = $("soundtrack");
    if (!name) {
      tracks.audio = null;
      el.removeAttribute("src");
      delete el.dataset.file;
      return;
    }
    tracks.audio = await (await api("/api/audio")).json();
    if (el.dataset.file !== name) {
      el.src = "/api/audio/file?v=" + encodeURIComponent(name);
      el.dataset.file = name;
    }
  }

  async function onTimeline() {
    // graph.js's timeline hook ran first and fetched the tracks (and the curves drawn here).
    const full = window.graph.data;
    tracks.list = full.tracks;
    render(full.tracks);
    await loadAudio(full.audio);
    drawAudio();
  }

  function seconds(f) { return f / studio.state.fps; }

  const sound = () => $("soundtrack");
  tracks.playing = false;

  async function onPlay(playing) {
    const el = sound();
    tracks.playing = playing && !!tracks.audio;
    if (!tracks.audio) return;
    if (!playing) {
      el.pause();
      return;
    }
    el.currentTime = seconds(studio.frame);
    try {
      await el.play();
    } catch (e) {
      tracks.playing = false;
      message("the soundtrack cannot play here (" + e.message + "); playing the frames alone", true);
    }
  }

  /// While the sound plays, the frame shown is the one at its clock; past its end, the timeline loops.
  hooks.nextFrame = function (f) {
    const n = studio.state.frames;
    const el = sound();
    if (!tracks.playing || el.paused && !el.ended) return (f + 1) % n;
    let g = Math.floor(el.currentTime * studio.state.fps + 1e-6);
    if (el.ended || g >= n) {
      el.currentTime = 0;
      el.play().catch(() => {});
      g = 0;
    }
    return g;
  };

  function onFrame(f) {
    const el = sound();
    if (tracks.audio && !studio.playing && el.readyState > 0) el.currentTime = seconds(f);
    drawAudio();
  }

  (hooks.timeline = hooks.timeline || []).push(onTimeline);
  (hooks.play = hooks.play || []).push(onPlay);
  (hooks.frame = hooks.frame || []).push(onFrame);
})();
