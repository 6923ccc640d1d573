// julia4d studio: the keyboard shortcuts. Loaded before studio.js.
"use strict";

// ---- keyboard shortcuts ----

const SHORTCUTS = "Space play/pause · ←/→ a frame (Shift: 10) · Home/End · I add key · Delete delete key · " +
  "Ctrl+Z undo · Ctrl+Shift+Z redo · Ctrl+S save";

function onKey(ev) {
  const typing = ev.target.closest && ev.target.closest("input:not([type=range]):not([type=radio]):not([type=checkbox]), select, textarea");
  const ctrl = ev.ctrlKey || ev.metaKey;
  const k = ev.key;
  let act = null;
  if (typing && !(ctrl && (k === "s" || k === "S"))) return;  // a field's own keys (its text's undo too)
  if (ctrl && (k === "z" || k === "Z")) act = ev.shiftKey ? redo : undo;
  else if (ctrl && (k === "y" || k === "Y")) act = redo;
  else if (ctrl && (k === "s" || k === "S")) act = save;
  else if (ctrl || ev.altKey) return;
  else if (k === " ") act = play;
  else if (k === "ArrowLeft" || k === "ArrowRight") {
    const step = (k === "ArrowLeft" ? -1 : 1) * (ev.shiftKey ? 10 : 1);
    act = () => { stopPlaying(); return gotoFrame(studio.frame + step); };
  } else if (k === "Home") act = () => { stopPlaying(); return gotoFrame(0); };
  else if (k === "End") act = () => { stopPlaying(); return gotoFrame(studio.state.frames - 1); };
  else if (k === "i" || k === "I") act = addKey;
  else if (k === "Delete" || k === "Backspace") act = deleteKey;
  if (!act) return;
  ev.preventDefault();
  Promise.resolve(act()).catch(fail);
}
