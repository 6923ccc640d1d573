#pragma once
// The studio's routes (studio/server.h lists them) on a cpp-httplib server: serveStudio() adds
// them to the server it listens with, and fuzz/fuzz_studio.cpp to one it feeds requests to
// in-process.

#include <httplib.h>
#include <string>

namespace j4d::studio {

class Session;

/// Who may talk to the server: the token, the address it is bound to and its port.
struct Access {
    std::string token;
    std::string host = "127.0.0.1";
    int port = 8080;
};

/// Every route, answering for `session`. Before any route: a Host that does not name this
/// server is answered 421, a request without the token (query, X-Studio-Token header or the
/// cookie) 403, a cross-site write 403 (studio/request_guard.h).
void addStudioRoutes(httplib::Server& svr, Session& session, const Access& access);

/// The graph editor's, look panel's and track forms' routes (studio/http_editor.cpp); called by
/// addStudioRoutes, behind its pre-routing checks (Host, token, Origin and Sec-Fetch-Site on
/// every state-changing request).
void addEditorRoutes(httplib::Server& svr, Session& session);

}  // namespace j4d::studio
