// julia4d studio: "Render video" jobs. The server saves the timeline and queues the job; one
// job renders at a time, in the server, through animate's pipeline. Each job shows its state,
// a progress bar and a Cancel button (a running job stops after the frame in hand and closes a
// playable video); a finished one links its file. Uses studio.js's api(), $, loadState, message
// and fail.
"use strict";

let jobsTimer = null;

async function pollJobs() {
  const jobs = await (await api("/api/jobs")).json();
  const box = $("jobs");
  box.innerHTML = "";
  let active = false;
  for (const j of jobs) {
    const div = document.createElement("div");
    div.className = "job";
    div.dataset.state = j.state;
    const name = document.createElement("span");
    name.textContent = j.output + ": ";
    div.append(name);
    if (j.state === "queued" || j.state === "running") {
      active = true;
      const bar = document.createElement("progress");
      bar.max = j.total;
      bar.value = j.done;
      const cancel = document.createElement("button");
      cancel.textContent = "Cancel";
      cancel.dataset.cancel = String(j.id);
      cancel.addEventListener("click", () => cancelJob(j.id).catch(fail));
      div.append(j.state === "queued" ? "queued " : "", bar, ` ${j.done}/${j.total} `, cancel);
    } else if (j.state === "done") {
      const a = document.createElement("a");
      a.href = "/files?path=" + encodeURIComponent(j.output);
      a.target = "_blank";
      a.dataset.job = String(j.id);
      a.textContent = "open";
      div.append(a, ` done (${j.total} frames)`);
    } else {
      div.append(`${j.state} after ${j.done} of ${j.total} frames ${j.message || ""}`);
    }
    box.append(div);
  }
  clearTimeout(jobsTimer);
  if (active) jobsTimer = setTimeout(() => pollJobs().catch(fail), 300);
}

async function renderVideo() {
  const q = "save=" + encodeURIComponent($("saveName").value) + "&output=" + encodeURIComponent($("videoName").value) +
    ($("videoPreview").checked ? "&preview=1" : "");
  // It saves first: over another existing file it asks, as Save does (409 until overwrite=1).
  const res = await api("/api/video?" + q, { method: "POST", allow: [409] });
  if (res.status === 409) {
    if (!window.confirm(`${$("saveName").value} exists. Overwrite it?`)) return message("not saved, no video");
    await api("/api/video?overwrite=1&" + q, { method: "POST" });
  }
  await loadState();
  message("saved " + $("saveName").value + "; " + $("videoName").value + " is queued");
  await pollJobs();
}

async function cancelJob(id) {
  await api("/api/video/cancel?job=" + id, { method: "POST" });
  await pollJobs();
}

$("video").addEventListener("click", () => renderVideo().catch(fail));
pollJobs().catch(fail);
