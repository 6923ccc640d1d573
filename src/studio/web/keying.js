// julia4d studio: keying sets, what "Add key" keys (docs/studio.md). Loaded before studio.js.
"use strict";

// ---- keying sets (as in Blender): "Add key" keys every key of the chosen set ----

const KEYING_SETS = {
  camera: (p) => p.startsWith("camera."),
  fractal: (p) => p.startsWith("fractal."),
  look: (p) => !/^(camera|fractal|march|image|render)\./.test(p),
  "camera+fractal": (p) => p.startsWith("camera.") || p.startsWith("fractal."),
  animated: () => false,  // only the keys that already have tracks
};

/// A value the timeline can key: a number, numbers, or one of an enum's choices ("auto" cannot).
function keyable(path) {
  const p = studio.params[path], v = studio.values[path];
  if (!p || path === "shading.preset" || v === undefined) return false;
  if (p.kind === "enum") return p.choices.includes(v);
  return typeof v === "number" || Array.isArray(v);
}

function trackDriven(path) {
  return studio.state.tracks.some((t) => t.path === path && t.driven);
}

/// The key=value lines "Add key" sends: every key of the set, untouched ones included, every
/// touched key (so the saved frame is what the page shows), and the component tracks of those
/// keys (they override the whole key). "animated" keys every track that exists. The server
/// pins a track it creates at the frames keyed before, so they keep what they showed.
function keyingLines() {
  const set = $("keyingSet").value, inSet = KEYING_SETS[set] || KEYING_SETS.camera;
  const paths = new Set();
  for (const p of Object.keys(studio.values)) if (inSet(p) && keyable(p)) paths.add(p);
  for (const p of studio.touched) if (keyable(p)) paths.add(p);
  const lines = [];
  for (const p of paths) lines.push(p + "=" + valueText(studio.values[p]));
  for (const t of studio.state.tracks) {
    if (paths.has(t.path) || t.driven) continue;
    if (studio.values[t.path] !== undefined) {
      if (set === "animated") lines.push(t.path + "=" + valueText(studio.values[t.path]));
      continue;
    }
    const dot = t.path.lastIndexOf(".");
    const whole = t.path.slice(0, dot), comp = componentNames(whole).indexOf(t.path.slice(dot + 1));
    if (comp >= 0 && (set === "animated" || paths.has(whole)))
      lines.push(t.path + "=" + valueText(studio.values[whole][comp]));
  }
  return lines.join("\n") + "\n";
}
