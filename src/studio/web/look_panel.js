// julia4d studio: the look panel, generated from the key registry (/api/registry, the table
// `julia4d keys` prints): every key the hand-made controls do not show gets a control of its
// kind (a slider where its range is bounded, number fields for vectors such as the lights' 4D
// directions and the colours, a list for a choice, "auto" for keys that take it), grouped by
// section, so a key a new issue adds appears here without changing the page.
"use strict";

(function () {
  const hooks = (window.studioHooks = window.studioHooks || {});
  const look = { registry: [], autos: [] };
  window.look = look;

  /// The group a key is shown in: its section, with the next part for the bigger ones
  /// ("shading.fog", "cut.plane1").
  function group(p) {
    const parts = p.path.split(".");
    return parts.length > 2 ? parts[0] + "." + parts[1] : parts[0];
  }

  function stepOf(p) {
    if (p.kind === "integer") return 1;
    const r = p.range;
    if (r && r.lo !== null && r.hi !== null) return Number(((r.hi - r.lo) / 1000).toPrecision(1));
    return 0.01;
  }

  function row(parent, p, cls) {
    const r = document.createElement("div");
    r.className = cls;
    const label = document.createElement("label");
    label.textContent = p.path.split(".").slice(group(p).split(".").length).join(".") || p.path;
    label.title = p.path + ": " + p.doc + " (default " + JSON.stringify(p.default) + ")";
    r.append(label);
    parent.append(r);
    return r;
  }

  function numberControl(parent, p) {
    const r = row(parent, p, "ctl");
    const bounded = p.range && p.range.lo !== null && p.range.hi !== null && p.range.hi - p.range.lo <= 1e5;
    const step = stepOf(p);
    const inputs = [];
    if (bounded) {
      const range = Object.assign(document.createElement("input"), { type: "range", min: p.range.lo, max: p.range.hi, step });
      // A slider drag is one undo step (as the page's own sliders).
      range.addEventListener("pointerdown", () => beginEdit());
      range.addEventListener("input", () => onEdit(p.path, undefined, range.value, true, true));
      range.addEventListener("change", () => endEdit());
      r.append(range);
      inputs.push(range);
    } else {
      r.append(document.createElement("span"));
    }
    const num = Object.assign(document.createElement("input"), { type: "number", step });
    num.dataset.key = p.path;
    num.addEventListener("change", () => onEdit(p.path, undefined, num.value, true));
    if (p.kind === "number_or_auto") {
      const box = document.createElement("span");
      box.className = "auto";
      const auto = Object.assign(document.createElement("input"), { type: "checkbox", title: "auto" });
      auto.dataset.key = p.path + ":auto";
      auto.addEventListener("change", () => {
        if (auto.checked) onEdit(p.path, undefined, "auto", false);
        else onEdit(p.path, undefined, num.value || p.range?.lo || 0, true);
      });
      look.autos.push({ path: p.path, auto, num });
      box.append(num, auto);
      r.append(box);
    } else {
      r.append(num);
    }
    inputs.push(num);
    studio.fields.push({ path: p.path, component: undefined, inputs, row: r });
  }

  function vectorControl(parent, p) {
    const r = row(parent, p, "vec");
    p.components.forEach((n, i) => {
      const num = Object.assign(document.createElement("input"), { type: "number", step: stepOf(p), title: p.path + "." + n });
      num.dataset.key = p.path + "." + n;
      num.placeholder = n;
      num.addEventListener("change", () => onEdit(p.path, i, num.value, true));
      r.append(num);
      studio.fields.push({ path: p.path, component: i, inputs: [num], row: r });
    });
  }

  function choiceControl(parent, p) {
    const r = row(parent, p, "ctl");
    const sel = document.createElement("select");
    for (const c of p.choices) sel.add(new Option(c, c));
    sel.dataset.key = p.path;
    sel.addEventListener("change", () => onEdit(p.path, undefined, sel.value, false));
    r.append(sel, document.createElement("span"));
    studio.fields.push({ path: p.path, component: undefined, inputs: [sel], row: r });
  }

  /// "auto" keys: the box is ticked and the number field empty while the value is auto.
  function syncAutos() {
    for (const a of look.autos) {
      const isAuto = studio.values[a.path] === "auto";
      a.auto.checked = isAuto;
      if (isAuto && document.activeElement !== a.num) a.num.value = "";
    }
  }
  look.sync = syncAutos;

  async function build() {
    look.registry = await (await api("/api/registry")).json();
    const box = document.getElementById("look");
    box.innerHTML = "";
    look.autos = [];
    const shown = new Set(studio.fields.map((f) => f.path));
    const groups = new Map();
    for (const p of look.registry) {
      if (shown.has(p.path)) continue;
      const g = group(p);
      if (!groups.has(g)) groups.set(g, []);
      groups.get(g).push(p);
    }
    for (const [g, keys] of groups) {
      const d = document.createElement("details");
      d.dataset.group = g;
      const s = document.createElement("summary");
      s.textContent = g + " (" + keys.length + ")";
      d.append(s);
      for (const p of keys) {
        if (p.kind === "enum") choiceControl(d, p);
        else if (p.kind.startsWith("vector")) vectorControl(d, p);
        else numberControl(d, p);
      }
      box.append(d);
    }
    document.body.dataset.lookKeys = String(look.registry.length - shown.size);
  }

  (hooks.controls = hooks.controls || []).push(build);
  (hooks.frame = hooks.frame || []).push(syncAutos);
})();
