// julia4d studio: undo and redo of every edit, the page's snapshots beside the server's
// timeline history. Loaded before studio.js.
"use strict";

// ---- undo and redo: snapshots of the view around each edit ----

function snapshot() {
  return {
    values: JSON.parse(JSON.stringify(studio.values)), touched: [...studio.touched],
    fromFrame: studio.fromFrame, frame: studio.frame,
  };
}

async function restore(snap) {
  studio.touched = new Set(snap.touched);
  if (snap.fromFrame) return gotoFrame(snap.frame);
  studio.frame = snap.frame;
  $("scrub").value = String(snap.frame);
  $("frame").value = String(snap.frame);
  studio.values = JSON.parse(JSON.stringify(snap.values));
  studio.fromFrame = false;
  syncFields();
  return refresh();
}

/// beginEdit() before a change of the view's values, endEdit() after: one undo step.
function beginEdit() {
  if (!studio.editBefore) studio.editBefore = snapshot();
}

function endEdit() {
  const before = studio.editBefore;
  studio.editBefore = null;
  if (!before || JSON.stringify(before.values) === JSON.stringify(studio.values)) return;
  pushUndo({ server: false, before, after: snapshot() });
}

function pushUndo(entry) {
  studio.undo.push(entry);
  if (studio.undo.length > 200) studio.undo.shift();
  studio.redo = [];
  showUndo();
}

/// Runs a timeline edit on the server as one undo step (the view around it is restored too).
async function timelineEdit(request) {
  const before = snapshot(), version = studio.state.version;
  const res = await request();
  await loadState(await res.json());
  // No step when the server changed nothing (the same length set again).
  if (studio.state.version === version) return () => {};
  return (after) => pushUndo({ server: true, before, after: after || snapshot() });
}

/// A timeline edit sent by another part of the page (graph.js, tracks.js): `request` returns the
/// response; when it succeeded the state and the frame are loaded again and, when the timeline
/// changed, it is one undo step, as the key buttons' edits are.
async function recordedEdit(request) {
  const before = snapshot(), version = studio.state.version;
  const res = await request();
  if (!res.ok) return res;
  await loadState();
  await gotoFrame(studio.frame);
  if (studio.state.version !== version) pushUndo({ server: true, before, after: snapshot() });
  return res;
}

async function undo() {
  const e = studio.undo.pop();
  if (!e) return message("nothing to undo");
  try {
    if (e.server) await loadState(await (await api("/api/undo", { method: "POST" })).json());
  } catch (err) {
    studio.undo.push(e);
    throw err;
  }
  studio.redo.push(e);
  showUndo();
  await restore(e.before);
  message("undone");
}

async function redo() {
  const e = studio.redo.pop();
  if (!e) return message("nothing to redo");
  try {
    if (e.server) await loadState(await (await api("/api/redo", { method: "POST" })).json());
  } catch (err) {
    studio.redo.push(e);
    throw err;
  }
  studio.undo.push(e);
  showUndo();
  await restore(e.after);
  message("redone");
}

function showUndo() {
  $("undo").disabled = !studio.undo.length;
  $("redo").disabled = !studio.redo.length;
}
