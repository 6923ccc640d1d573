// libjulia4d_studio.so: the studio's HTTP server (cpp-httplib, with OpenSSL, zlib and brotli
// behind it), loaded by `julia4d studio` only (studio/server_module.h). The session, the edits
// and the page's files it serves are the executable's.
#include "studio/server_module.h"
#include "studio/http_routes.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <httplib.h>
#include <iostream>
#include <thread>
#include <tuple>
#include <unistd.h>

#include "core/error.h"
#include "core/frame_limits.h"
#include "studio/assets.h"
#include "studio/edit_timeline.h"
#include "studio/http_guard.h"
#include "studio/request_guard.h"
#include "studio/security.h"
#include "studio/session.h"
#include "timeline/scene_doc.h"

namespace j4d::studio {

namespace fs = std::filesystem;

namespace {

constexpr size_t MAX_BODY = 64 * 1024;  // the largest body the page sends is ~2 KB of key=value lines

std::vector<std::pair<std::string, std::string>> bodyLines(const std::string& body) {
    std::vector<std::pair<std::string, std::string>> out;
    size_t start = 0;
    while (start < body.size()) {
        size_t end = body.find('\n', start);
        if (end == std::string::npos) end = body.size();
        std::string line = body.substr(start, end - start);
        start = end + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        size_t eq = line.find('=');
        if (eq == std::string::npos) throw InputError({"request", 0, 0}, line, "expected key=value");
        out.emplace_back(line.substr(0, eq), line.substr(eq + 1));
    }
    return out;
}

std::string param(const httplib::Request& req, const char* name, bool required = true) {
    if (!req.has_param(name)) {
        if (required) throw InputError({"request", 0, 0}, name, "missing parameter");
        return "";
    }
    return req.get_param_value(name);
}

double number(const httplib::Request& req, const char* name) {
    std::string v = param(req, name);
    try {
        size_t used = 0;
        double d = std::stod(v, &used);
        if (used == v.size() && std::isfinite(d)) return d;
    } catch (const std::exception&) {
    }
    throw InputError({"request", 0, 0}, name, "expected a number, got \"" + v + "\"");
}

std::string mimeOf(const fs::path& p) {
    std::string e = p.extension().string();
    if (e == ".mp4") return "video/mp4";
    if (e == ".webm") return "video/webm";
    if (e == ".mkv") return "video/x-matroska";
    if (e == ".mov") return "video/quicktime";
    if (e == ".png") return "image/png";
    if (e == ".jpg" || e == ".jpeg") return "image/jpeg";
    if (e == ".yaml" || e == ".yml") return "text/plain; charset=utf-8";
    return "application/octet-stream";
}

/// Runs a handler; user errors become 400 (403 for refused paths) with a one-line message.
template <class F>
void guarded(httplib::Response& res, F&& f) {
    try {
        f();
    } catch (const PathRefused& e) {
        res.status = 403;
        res.set_content(std::string("refused: ") + e.what() + "\n", "text/plain");
    } catch (const InputError& e) {
        res.status = 400;
        res.set_content(std::string(e.what()) + "\n", "text/plain");
    } catch (const std::exception& e) {
        res.status = 500;
        res.set_content(std::string("error: ") + e.what() + "\n", "text/plain");
    }
}

/// One image of a streamed answer: a line of JSON (its step, size, timings, camera and byte
/// count), then the image's bytes, handed over in slices: a whole image in one write would be
/// copied into a fresh buffer of its size, mapped and faulted in anew every request.
bool writeStep(httplib::DataSink& sink, const char* step, const ViewImage& v) {
    const auto& bytes = v.rgba.empty() ? v.png : v.rgba;
    const std::string head = fmt::format(
        "{{\"step\":\"{}\",\"format\":\"{}\",\"bytes\":{},\"size\":\"{}x{}\",\"renderMs\":{:.2f},"
        "\"encodeMs\":{:.2f},\"iterations\":{},\"camera\":{}}}\n",
        step, v.rgba.empty() ? "png" : "rgba", bytes.size(), v.width, v.height, v.renderMs, v.encodeMs,
        v.iterations, cameraJson(v.camera));
    if (!sink.write(head.data(), head.size())) return false;
    constexpr size_t SLICE = size_t(64) << 10;  // under glibc's smallest mmap threshold
    for (size_t i = 0; i < bytes.size(); i += SLICE)
        if (!sink.write(reinterpret_cast<const char*>(bytes.data()) + i, std::min(SLICE, bytes.size() - i)))
            return false;
    return true;
}

/// quality=steps: the full frame in its two steps, one render and one answer. The counter is
/// checked before the headers go out (a stale one is still a 400); the render runs as the body
/// is written: the one-ray-a-pixel image as soon as the render's centre pass is shaded, then
/// the antialiased one. A view superseded on the way ends the body early (nothing, or the first
/// step only), and a page gone away cancels the render at the first step.
void streamSteps(httplib::Response& res, Session& session, const std::string& client, uint64_t gen,
                 const Scene& scene, const Session::SceneAt& sceneAt, Session::Encoding encoding, int waitMs) {
    session.claimView(client, gen);
    res.set_header("X-Gen", std::to_string(gen));
    res.set_chunked_content_provider(
        "application/octet-stream", [&session, client, gen, scene, sceneAt, encoding, waitMs](size_t, httplib::DataSink& sink) {
            try {
                auto first = [&](const ViewImage& f) {
                    if (!writeStep(sink, "first", f)) throw Interrupted();
                };
                ViewImage v = session.renderView(client, gen, scene, Session::Quality::Full, first, encoding, waitMs, sceneAt);
                if (!v.stale) {
                    if (!writeStep(sink, "full", v)) return false;
                }
            } catch (const InputError&) {
                // superseded between the headers and the render: an empty answer, as stale
            } catch (const std::exception& e) {
                std::string part = "{\"error\":" + jsonString(std::string("error: ") + e.what()) + "}\n";
                sink.write(part.data(), part.size());
            }
            sink.done();
            return true;
        });
}

/// 409: the page asks the user, then sends overwrite=1.
void askOverwrite(httplib::Response& res, const std::string& name) {
    std::string text = "\"";
    text += name;
    text += "\" exists: overwrite it?\n";
    res.status = 409;
    res.set_content(text, "text/plain");
}

}  // namespace

void addStudioRoutes(httplib::Server& svr, Session& session, const Access& access) {
    svr.set_payload_max_length(MAX_BODY);
    svr.set_tcp_nodelay(true);  // no Nagle delay between a response's headers and its image
    svr.set_read_timeout(10, 0);
    svr.set_write_timeout(10, 0);
    svr.set_pre_routing_handler([access](const httplib::Request& req, httplib::Response& res) {
        auto refuse = [&](int status, const std::string& why) {
            res.status = status;
            res.set_content(why + "\n", "text/plain");
            return httplib::Server::HandlerResponse::Handled;
        };
        const std::string host = req.get_header_value("Host");
        if (!hostAllowed(host, access.host, req.local_addr))
            return refuse(421, "misdirected: this studio answers to localhost, 127.0.0.1 and [::1] only");
        const std::string cookie = cookieValue(req.get_header_value("Cookie"), tokenCookieName(access.port));
        std::string given =
            req.has_param("token") ? req.get_param_value("token") : req.get_header_value("X-Studio-Token");
        const bool inCookie = given.empty() && tokenMatches(cookie, access.token);
        if (!inCookie && !tokenMatches(given, access.token))
            return refuse(403, "forbidden: this studio needs its token (open the URL julia4d studio printed)");
        std::string why = crossSiteRefusal(req.method, req.path, host, req.get_header_value("Origin"),
                                           req.get_header_value("Sec-Fetch-Site"));
        if (!why.empty()) return refuse(403, "forbidden: " + why);
        // The page's first load moves the token into a cookie the page's scripts cannot read;
        // the page then drops it from the address bar.
        if (!inCookie && req.path == "/") res.set_header("Set-Cookie", tokenCookie(access.port, access.token));
        return httplib::Server::HandlerResponse::Unhandled;
    });
    svr.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-store");
        res.set_header("X-Content-Type-Options", "nosniff");
        res.set_header("Referrer-Policy", "no-referrer");
        // Only this server's own files run in the page, and no other site may frame it.
        res.set_header("Content-Security-Policy",
                       "default-src 'self'; img-src 'self' blob: data:; frame-ancestors 'none'; base-uri 'none'");
    });

    auto serveAsset = [](const std::string& name, httplib::Response& res) {
        const Asset* a = findAsset(name);
        if (!a) {
            res.status = 404;
            return;
        }
        res.set_content(std::string(reinterpret_cast<const char*>(a->data), a->size), a->mime);
    };
    for (const char* name : {"index.html", "studio.js", "studio.css", "jobs.js", "canvas.js", "keying.js", "undo.js", "shortcuts.js"})
        svr.Get(name == std::string("index.html") ? "/" : std::string("/") + name,
                [serveAsset, name](const httplib::Request&, httplib::Response& res) { serveAsset(name, res); });

    svr.Get("/api/state", [&session](const httplib::Request&, httplib::Response& res) {
        guarded(res, [&] { res.set_content(session.stateJson(), "application/json"); });
    });
    svr.Get("/api/scene", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] { res.set_content(session.sceneJson(int(number(req, "frame"))), "application/json"); });
    });
    svr.Post("/api/render", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            // Each page load names itself (a random id) and counts its requests from 1.
            const double g = number(req, "gen");
            if (g != std::floor(g) || g < 1 || g > 9007199254740992.0)
                throw InputError({"request", 0, 0}, "gen", "expected a whole number from 1");
            const uint64_t gen = uint64_t(g);
            const std::string client = param(req, "client", false);
            static const char* const ID_CHARS = "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ-_";
            if (client.size() > 64 || client.find_first_not_of(ID_CHARS) != std::string::npos)
                throw InputError({"request", 0, 0}, "client", "expected up to 64 letters, digits, - or _");
            std::string quality = param(req, "quality");
            if (quality != "draft" && quality != "first" && quality != "full" && quality != "steps")
                throw InputError({"request", 0, 0}, "quality", "expected draft, first, full or steps");
            Scene scene;
            Session::SceneAt sceneAt;  // a timeline frame's shutter; an edited view has none
            if (req.has_param("frame")) {
                std::tie(scene, sceneAt) = session.frameScenes(int(number(req, "frame")));
            } else {
                SceneDoc doc;
                doc.file = "studio";
                auto lines = bodyLines(req.body);
                for (size_t i = 0; i < lines.size(); ++i)
                    applyRequestLine(doc, lines[i].first, lines[i].second, int(i + 1));
                doc.validate();
                scene = doc.scene;
            }
            const std::string format = param(req, "format", false);
            if (!format.empty() && format != "png" && format != "rgba")
                throw InputError({"request", 0, 0}, "format", "expected png or rgba");
            if (quality == "steps") {
                // wait=1: the refinement waits (up to 250 ms) for /api/render/continue, which the
                // page sends once it has drawn the first step.
                streamSteps(res, session, client, gen, scene, sceneAt,
                            format == "rgba" ? Session::Encoding::Rgba : Session::Encoding::Png,
                            param(req, "wait", false) == "1" ? 250 : 0);
                return;
            }
            ViewImage v = session.renderView(client, gen, scene,
                                             quality == "draft"   ? Session::Quality::Draft
                                             : quality == "first" ? Session::Quality::First
                                                                  : Session::Quality::Full,
                                             {}, Session::Encoding::Png, 0, sceneAt);
            if (v.stale) {
                res.status = 204;
                return;
            }
            res.set_header("X-Gen", std::to_string(gen));
            res.set_header("X-Render-Ms", fmt::format("{:.2f}", v.renderMs));
            res.set_header("X-Encode-Ms", fmt::format("{:.2f}", v.encodeMs));
            res.set_header("X-Iterations", std::to_string(v.iterations));
            res.set_header("X-Size", fmt::format("{}x{}", v.width, v.height));
            res.set_header("X-Camera", cameraJson(v.camera));
            res.set_content(std::string(v.png.begin(), v.png.end()), "image/png");
        });
    });
    svr.Post("/api/render/continue", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            const double g = number(req, "gen");
            if (g != std::floor(g) || g < 1 || g > 9007199254740992.0)
                throw InputError({"request", 0, 0}, "gen", "expected a whole number from 1");
            session.continueView(param(req, "client", false), uint64_t(g));
            res.status = 204;
        });
    });
    auto stateReply = [&session](httplib::Response& res) { res.set_content(session.stateJson(), "application/json"); };
    svr.Post("/api/key", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            auto skipped =
                session.setKeys(number(req, "frame"), bodyLines(req.body), parseInterpName(param(req, "interp")));
            std::string state = session.stateJson();
            state.pop_back();
            state += ",\"skipped\":[";
            for (size_t i = 0; i < skipped.size(); ++i) {
                if (i) state += ',';
                state += jsonString(skipped[i]);
            }
            res.set_content(state + "]}", "application/json");
        });
    });
    svr.Post("/api/key/delete", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            session.deleteKeys(number(req, "frame"));
            stateReply(res);
        });
    });
    svr.Post("/api/key/move", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            session.moveKeys(number(req, "from"), number(req, "to"));
            stateReply(res);
        });
    });
    svr.Post("/api/length", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            double frames = number(req, "frames");
            if (frames != std::floor(frames) || frames < 1 || frames > MAX_FRAMES)
                throw InputError({"request", 0, 0}, "frames", "expected a whole number >= 1");
            session.setLength(number(req, "fps"), int(frames));
            stateReply(res);
        });
    });
    svr.Post("/api/undo", [=, &session](const httplib::Request&, httplib::Response& res) {
        guarded(res, [&] {
            if (!session.undo()) throw InputError({"request", 0, 0}, "undo", "nothing to undo");
            stateReply(res);
        });
    });
    svr.Post("/api/redo", [=, &session](const httplib::Request&, httplib::Response& res) {
        guarded(res, [&] {
            if (!session.redo()) throw InputError({"request", 0, 0}, "redo", "nothing to redo");
            stateReply(res);
        });
    });
    svr.Post("/api/save", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            // Another existing file is overwritten only when the page says so (after asking).
            if (param(req, "overwrite", false) != "1" && session.wouldOverwrite(param(req, "path"))) {
                askOverwrite(res, param(req, "path"));
                return;
            }
            std::string saved = session.save(param(req, "path"));
            res.set_content("{\"saved\":" + jsonString(saved) + "}", "application/json");
        });
    });
    svr.Post("/api/open", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            session.open(param(req, "path"));
            stateReply(res);
        });
    });
    svr.Post("/api/video", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            // The video saves first: over another existing file only when the page says so.
            if (param(req, "overwrite", false) != "1" && session.wouldOverwrite(param(req, "save"))) {
                askOverwrite(res, param(req, "save"));
                return;
            }
            int id = session.startVideo(param(req, "save"), param(req, "output"), param(req, "preview", false) == "1");
            res.set_content(fmt::format("{{\"job\":{}}}", id), "application/json");
        });
    });
    svr.Post("/api/video/cancel", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            session.cancelVideo(int(number(req, "job")));
            res.set_content(session.jobsJson(), "application/json");
        });
    });
    svr.Get("/api/jobs", [&session](const httplib::Request&, httplib::Response& res) {
        guarded(res, [&] { res.set_content(session.jobsJson(), "application/json"); });
    });
    svr.Get("/files", [=, &session](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            fs::path full = resolveServable(session.root(), param(req, "path"));
            if (!fs::is_regular_file(full)) {
                res.status = 404;
                res.set_content("no such file\n", "text/plain");
                return;
            }
            auto size = fs::file_size(full);
            auto in = std::make_shared<std::ifstream>(full, std::ios::binary);
            res.set_content_provider(size_t(size), mimeOf(full),
                                     [in](size_t offset, size_t length, httplib::DataSink& sink) {
                                         char buf[64 * 1024];
                                         in->seekg(std::streamoff(offset));
                                         in->read(buf, std::streamsize(std::min(length, sizeof buf)));
                                         auto got = in->gcount();
                                         if (got <= 0) return false;
                                         sink.write(buf, size_t(got));
                                         return true;
                                     });
        });
    });
    addEditorRoutes(svr, session);
}

int serveStudio(const StudioOptions& o, const std::atomic<bool>& stop) {
    fs::path root = fs::current_path();
    if (!o.file.empty()) {
        if (!fs::is_regular_file(o.file)) throw InputError({o.file, 0, 0}, "", "no such file");
        root = fs::canonical(o.file).parent_path();
    }
    char self[4096];
    ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    std::string exe = n > 0 ? std::string(self, size_t(n)) : "/proc/self/exe";
    // A page that abandons a request closes its socket; writing the answer must not kill us.
    std::signal(SIGPIPE, SIG_IGN);
    Session session(root, o.file, exe, o.threads);
    session.setVideoRenderer(o.renderVideo);
    const std::string token = o.token.empty() ? makeToken() : o.token;

    GuardedServer svr;

    int port = o.port;
    if (port == 0)
        port = svr.bind_to_any_port(o.host);
    else if (!svr.bind_to_port(o.host, port))
        port = -1;
    if (port < 0)
        throw InputError(
            {"command line", 0, 0}, "--port",
            fmt::format(
                "cannot listen on {}:{} (in use, or not an address of this machine; --port 0 takes any free port)",
                o.host, o.port));
    svr.widenBacklog();
    addStudioRoutes(svr, session, Access{token, o.host, port});
    if (!isLoopback(o.host))
        std::cerr << fmt::format(
            "julia4d studio: warning: --host {} is not a loopback address: anyone who can reach this machine and "
            "learns the token can read and write files in {}\n",
            o.host, root.string());
    std::string shown = o.host == "0.0.0.0" || o.host == "::" ? "127.0.0.1" : o.host;
    std::cout << fmt::format("http://{}:{}/?token={}", shown.find(':') != std::string::npos ? "[" + shown + "]" : shown,
                             port, token)
              << std::endl;
    std::cerr << fmt::format("julia4d studio: serving {} (Ctrl-C stops)\n", root.string());

    std::atomic<bool> listenReturned{false};
    std::thread server([&] {
        svr.listen_after_bind();
        listenReturned = true;
    });
    while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    // cpp-httplib's stop() does nothing until the listening loop has started: a Ctrl-C that
    // came right after the address was printed would otherwise leave the loop running for good.
    while (!svr.is_running() && !listenReturned) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    svr.stop();
    server.join();
    svr.shutdownConnections();
    session.stopJobs();
    std::cerr << "julia4d studio: stopped\n";
    return 0;
}

}  // namespace j4d::studio

extern "C" __attribute__((visibility("default"))) const j4d::ModuleHeader* julia4d_studio_module() {
    static const j4d::studio::detail::StudioModule table = {{j4d::MODULE_ABI, JULIA4D_VERSION},
                                                            j4d::studio::serveStudio};
    return &table.header;
}
