#pragma once
// `julia4d studio`: the HTTP server behind the page. Every request must carry the session token
// (?token=..., an X-Studio-Token header, or the cookie the first load sets), or it is answered
// 403; docs/studio-security.md lists the other checks.
//
//   GET  /                          the page (index.html, studio.js, studio.css are embedded)
//   GET  /api/state                 file names, fps, frames, tracks, key frames, the key registry
//   GET  /api/scene?frame=N         every key's value at frame N
//   POST /api/render?gen=G&quality=draft|first|full|steps[&frame=N]
//                                   a PNG (stored, unfiltered) of frame N, or (no frame) of the
//                                   scene the body's "key=value" lines describe: draft = the
//                                   --preview draft, first = full size at one ray a pixel (the
//                                   full frame's first step), full = antialiased; 204 when a
//                                   newer gen superseded it. steps = first and full from one
//                                   render, streamed: per image a line of JSON ({"step", "bytes",
//                                   "size", "renderMs", "encodeMs", "iterations", "camera"}) and
//                                   its PNG, or with &format=rgba its RGBA bytes (what the page
//                                   puts on its canvas); superseded, the answer ends early.
//                                   &wait=1: the refinement waits (up to 250 ms) for
//   POST /api/render/continue?gen=G     which the page sends once it has drawn the first step
//   POST /api/key?frame=F&interp=I  body "key=value" lines: set keys at frame F
//   POST /api/key/delete?frame=F, /api/key/move?from=A&to=B, /api/length?fps=R&frames=N
//   POST /api/save?path=P, /api/open?path=P, /api/video?save=P&output=V[&preview=1]
//   POST /api/video/cancel?job=N    cancel a queued or running video job
//   GET  /api/jobs, /files?path=P  (a finished video; paths stay inside the folder)
//   and the graph editor's, look panel's and track forms' routes (studio/http_editor.cpp)
// Security: docs/studio-security.md.

#include <atomic>
#include <string>

#include "studio/video_jobs.h"

namespace j4d::studio {

struct StudioOptions {
    std::string file;  // timeline or scene; "" = a new timeline in the current folder
    std::string host = "127.0.0.1";
    int port = 8080;  // 0 = any free port
    int threads = 0;
    std::string token;  // "" = a fresh random one
    VideoRenderer renderVideo;  // "Render video" (the CLI gives animate's pipeline)
};

/// Serves until `stop` becomes true, then stops the jobs and returns 0. Prints the page's URL
/// (with the token) on stdout.
int runStudio(const StudioOptions& options, const std::atomic<bool>& stop);

}  // namespace j4d::studio
