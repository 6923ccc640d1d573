// julia4d studio: dragging, panning and dollying the 4D camera on the canvas (studio.js calls
// setupCanvas). Loaded before studio.js; its functions use studio.js's state when called.
"use strict";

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
    beginEdit();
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
    if (last) endEdit();
    last = null;
    canvas.classList.remove("dragging");
  };
  canvas.addEventListener("pointerup", end);
  canvas.addEventListener("pointercancel", end);
  canvas.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const t0 = performance.now();
    // A run of wheel steps is one undo step.
    if (!studio.wheelTimer) beginEdit();
    clearTimeout(studio.wheelTimer);
    studio.wheelTimer = setTimeout(() => { studio.wheelTimer = null; endEdit(); }, 400);
    dolly(ev.deltaY);
    syncFields();
    refresh(t0);
  }, { passive: false });
}
