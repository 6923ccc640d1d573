#pragma once
// The studio's routes (studio/server.h lists them) on a cpp-httplib server: serveStudio() adds
// them to the server it listens with, and fuzz/fuzz_studio.cpp to one it feeds requests to
// in-process.

#include <httplib.h>
#include <string>

namespace j4d::studio {

class Session;

/// Every route, answering for `session`; requests without `token` are answered 403.
void addStudioRoutes(httplib::Server& svr, Session& session, const std::string& token);

/// The graph editor's, look panel's and track forms' routes (studio/http_editor.cpp); called by
/// addStudioRoutes, behind its token check.
void addEditorRoutes(httplib::Server& svr, Session& session);

}  // namespace j4d::studio
