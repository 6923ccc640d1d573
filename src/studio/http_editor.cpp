// The editor's routes (part of libjulia4d_studio.so, added by addStudioRoutes):
//
//   GET  /api/registry                 every scene key: kind, components or choices, default, range
//   GET  /api/tracks                   every track in full (keys with bezier controls, formulas, bands)
//   GET  /api/curves                   each numeric track's value at every frame, as rendered
//   POST /api/key/edit?path=P&frame=F  body "frame=", "value=", "interp=", "in=", "out=" lines,
//                                      or "delete=1" (that key alone; a track's last takes the track)
//   POST /api/audio/track?path=P       body "band=[lo, hi]", "attack=", "release=", "lo=", "hi=" lines
//   POST /api/formula?path=P&form=expr|add   body: one formula a line, one per component;
//                                      a syntax error is 400 {"error", "component", "column"}
//   POST /api/track/delete?path=P
//   GET  /api/audio, /api/audio/file   the soundtrack's waveform and envelopes; the sound itself
//   GET  /graph.js, /look_panel.js, /tracks.js
#include "studio/http_routes.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/error.h"
#include "studio/assets.h"
#include "studio/edit_timeline.h"
#include "studio/security.h"
#include "studio/session.h"
#include "studio/track_edits.h"

namespace j4d::studio {

namespace fs = std::filesystem;

namespace {

const SourceLoc REQUEST{"request", 0, 0};

std::string param(const httplib::Request& req, const char* name) {
    if (!req.has_param(name)) throw InputError(REQUEST, name, "missing parameter");
    return req.get_param_value(name);
}

double toNumber(const std::string& v, const std::string& name) {
    try {
        size_t used = 0;
        double d = std::stod(v, &used);
        if (used == v.size() && std::isfinite(d)) return d;
    } catch (const std::exception&) {
    }
    throw InputError(REQUEST, name, "expected a number, got \"" + v + "\"");
}

/// "0.5" or "[1, 2, 3]"; "" or "[]" is the empty list.
std::vector<double> toNumbers(std::string v, const std::string& name) {
    std::vector<double> out;
    if (!v.empty() && v.front() == '[') {
        if (v.back() != ']') throw InputError(REQUEST, name, "expected [a, b, ...]");
        v = v.substr(1, v.size() - 2);
    }
    std::stringstream in(v);
    for (std::string item; std::getline(in, item, ',');) {
        item.erase(0, item.find_first_not_of(" \t"));
        item.erase(item.find_last_not_of(" \t") + 1);
        if (item.empty() && out.empty() && in.eof()) break;
        out.push_back(toNumber(item, name));
    }
    return out;
}

std::vector<std::string> lines(const std::string& body) {
    std::vector<std::string> out;
    std::stringstream in(body);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        out.push_back(line);
    }
    while (!out.empty() && out.back().empty()) out.pop_back();
    return out;
}

std::string jsonQuote(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\')
            out += '\\', out += char(c);
        else if (c < 0x20)
            out += "\\u00" + std::string{"0123456789abcdef"[c >> 4], "0123456789abcdef"[c & 15]};
        else
            out += char(c);
    }
    return out + "\"";
}

template <class F>
void answer(httplib::Response& res, F&& f) {
    try {
        f();
    } catch (const FormulaError& e) {
        res.status = 400;
        res.set_content("{\"error\":" + jsonQuote(e.what()) + ",\"component\":" + std::to_string(e.component) +
                            ",\"column\":" + std::to_string(e.column) + "}",
                        "application/json");
    } catch (const InputError& e) {
        res.status = 400;
        res.set_content(std::string(e.what()) + "\n", "text/plain");
    } catch (const PathRefused& e) {
        res.status = 403;
        res.set_content(std::string("forbidden: ") + e.what() + "\n", "text/plain");
    } catch (const std::exception& e) {
        res.status = 500;
        res.set_content(std::string("error: ") + e.what() + "\n", "text/plain");
    }
}

const char* soundMime(const fs::path& p) {
    std::string e = p.extension().string();
    if (e == ".wav") return "audio/wav";
    if (e == ".flac") return "audio/flac";
    if (e == ".mp3") return "audio/mpeg";
    if (e == ".ogg" || e == ".opus") return "audio/ogg";
    if (e == ".m4a") return "audio/mp4";
    return "application/octet-stream";
}

}  // namespace

void addEditorRoutes(httplib::Server& svr, Session& session) {
    for (const char* name : {"graph.js", "look_panel.js", "tracks.js"})
        svr.Get(std::string("/") + name, [name](const httplib::Request&, httplib::Response& res) {
            const Asset* a = findAsset(name);
            if (!a) {
                res.status = 404;
                return;
            }
            res.set_content(std::string(reinterpret_cast<const char*>(a->data), a->size), a->mime);
        });
    svr.Get("/api/registry", [](const httplib::Request&, httplib::Response& res) {
        answer(res, [&] { res.set_content(registryJson(), "application/json"); });
    });
    svr.Get("/api/tracks", [&session](const httplib::Request&, httplib::Response& res) {
        answer(res, [&] { res.set_content(session.tracksJson(), "application/json"); });
    });
    svr.Get("/api/curves", [&session](const httplib::Request&, httplib::Response& res) {
        answer(res, [&] { res.set_content(session.curvesJson(), "application/json"); });
    });
    svr.Post("/api/key/edit", [&session](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] {
            const std::string path = param(req, "path");
            const double frame = toNumber(param(req, "frame"), "frame");
            KeyChange c;
            for (const std::string& line : lines(req.body)) {
                size_t eq = line.find('=');
                if (eq == std::string::npos) throw InputError(REQUEST, line, "expected field=value");
                std::string k = line.substr(0, eq), v = line.substr(eq + 1);
                if (k == "frame")
                    c.frame = toNumber(v, k);
                else if (k == "value")
                    c.value = toNumbers(v, k);
                else if (k == "interp")
                    c.interp = parseInterpName(v);
                else if (k == "in")
                    c.in = toNumbers(v, k);
                else if (k == "out")
                    c.out = toNumbers(v, k);
                else if (k == "delete" && v == "1")
                    c.remove = true;
                else
                    throw InputError(REQUEST, k, "expected frame, value, interp, in, out or delete=1");
            }
            session.edit([&](EditTimeline& e) { editKey(e, path, frame, c); });
            res.set_content(session.tracksJson(), "application/json");
        });
    });
    svr.Post("/api/audio/track", [&session](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] {
            const std::string path = param(req, "path");
            AudioChange c;
            for (const std::string& line : lines(req.body)) {
                size_t eq = line.find('=');
                if (eq == std::string::npos) throw InputError(REQUEST, line, "expected field=value");
                std::string k = line.substr(0, eq), v = line.substr(eq + 1);
                if (k == "band")
                    c.band = toNumbers(v, k);
                else if (k == "attack")
                    c.attack = toNumber(v, k);
                else if (k == "release")
                    c.release = toNumber(v, k);
                else if (k == "lo")
                    c.lo = toNumbers(v, k);
                else if (k == "hi")
                    c.hi = toNumbers(v, k);
                else
                    throw InputError(REQUEST, k, "expected band, attack, release, lo or hi");
            }
            session.edit([&](EditTimeline& e) { editAudio(e, path, c); });
            res.set_content(session.tracksJson(), "application/json");
        });
    });
    svr.Post("/api/formula", [&session](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] {
            const std::string path = param(req, "path");
            const std::string form = req.has_param("form") ? req.get_param_value("form") : "expr";
            const std::vector<std::string> formulas = lines(req.body);
            session.edit([&](EditTimeline& e) { setFormulas(e, path, form, formulas); });
            res.set_content(session.tracksJson(), "application/json");
        });
    });
    svr.Post("/api/track/delete", [&session](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] {
            const std::string path = param(req, "path");
            session.edit([&](EditTimeline& e) {
                if (!removeTrack(e, path)) throw InputError(REQUEST, "tracks." + path, "no such track");
            });
            res.set_content(session.tracksJson(), "application/json");
        });
    });
    svr.Get("/api/audio", [&session](const httplib::Request&, httplib::Response& res) {
        answer(res, [&] { res.set_content(session.audioJson(), "application/json"); });
    });
    // The timeline's own soundtrack only, behind /files' wall: inside the folder, no hidden file
    // or folder on the way, a kind of sound (403 otherwise; a request-opened timeline's
    // soundtrack was checked so before the loader opened it).
    svr.Get("/api/audio/file", [&session](const httplib::Request&, httplib::Response& res) {
        answer(res, [&] {
            std::string file = session.soundtrack();
            if (!file.empty())
                file = resolveServable(session.root(),
                                       fs::relative(fs::weakly_canonical(file), fs::canonical(session.root())).string())
                           .string();
            if (file.empty() || !fs::is_regular_file(file)) {  // never open a FIFO: it would block
                res.status = 404;
                res.set_content("no soundtrack\n", "text/plain");
                return;
            }
            std::ifstream in(file, std::ios::binary);
            if (!in) {
                res.status = 404;
                res.set_content("no soundtrack\n", "text/plain");
                return;
            }
            std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            res.set_content(std::move(body), soundMime(file));
        });
    });
}

}  // namespace j4d::studio
