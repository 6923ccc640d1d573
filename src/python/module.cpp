// The Python module `julia4d` (docs/python.md): scenes and timelines from files or dicts, keys
// set by name through the registry `--set` uses, renders as NumPy arrays over the frame's own
// buffers, and animations through the pipeline `julia4d animate` runs (cli/animate.cpp), with
// the GIL released and Ctrl-C raised as KeyboardInterrupt after the frame in hand. Over 500
// lines because pybind11 defines a module in one PYBIND11_MODULE block.

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>
#include <filesystem>
#include <fmt/format.h>
#include <mutex>
#include <optional>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/audio_decode.h"
#include "io/image_io.h"
#include "io/image_memory.h"
#include "io/modules.h"
#include "pipeline/animation.h"
#include "python/interruptible.h"
#include "render/renderer.h"
#include "scene/params.h"
#include "timeline/scene_doc.h"
#include "timeline/timeline.h"
#include "timeline/yaml_writer.h"

namespace py = pybind11;
using namespace py::literals;

namespace j4d::python {
namespace {

PyObject* g_inputError = nullptr;  // julia4d.InputError (a ValueError)
PyObject* g_error = nullptr;       // julia4d.Error (a RuntimeError)

struct PyScene {
    SceneDoc doc;
    int sets = 0;  // set() calls so far: their errors are located at "--set N", as the flag's
};

struct PyTimeline {
    Timeline tl;
    int sets = 0;
};

struct PyFrame {
    Image image;
    RenderStats stats;
    Scene scene;
    std::vector<std::string> passes;  // the pass groups shown ("N", "diffuse", ...)
};

/// A dict (or list) as YAML text the loaders read: JSON, indented, so that an error's line and
/// column point at one key.
std::string dictText(const py::handle& obj) {
    return py::module_::import("json").attr("dumps")(obj, "indent"_a = 2, "allow_nan"_a = false).cast<std::string>();
}

bool isPath(const py::handle& obj) {
    return py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__");
}

std::string pathOf(const py::handle& obj) {
    return py::module_::import("os").attr("fspath")(obj).cast<std::string>();
}

/// A Python value as the YAML text of a `--set` value: a str as written, None as auto, numbers
/// and sequences (NumPy arrays too) as JSON.
std::string valueText(const py::handle& v) {
    if (v.is_none()) return "auto";
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    py::object o = py::reinterpret_borrow<py::object>(v);
    if (py::hasattr(o, "tolist")) o = o.attr("tolist")();
    return py::module_::import("json").attr("dumps")(o, "allow_nan"_a = false).cast<std::string>();
}

/// `key=value` through the registry and errors of --set, then the whole scene checked; on an
/// error the scene is left as it was.
void setKey(SceneDoc& doc, int& sets, const std::string& key, const py::handle& value) {
    SceneDoc next = doc;
    applyOverride(next, key + "=" + valueText(value), ++sets);
    next.validate();
    doc = std::move(next);
}

ParamTarget target(const std::string& key) {
    auto t = resolveParam(key);
    if (!t) {
        std::string guess = didYouMean(key, allParamPaths());
        throw InputError({"get()", 0, 0}, key,
                         "unknown key" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)"));
    }
    return *t;
}

py::object getKey(const Scene& s, const std::string& key) {
    ParamTarget t = target(key);
    const ParamInfo& p = *t.param;
    if (p.kind == ParamKind::Enum) return py::str(getEnum(s, p));
    if (p.kind == ParamKind::NumberOrAuto && isAuto(s, p)) return py::none();
    std::vector<double> v = getNumeric(s, t);
    if (v.size() == 1) return p.kind == ParamKind::Integer ? py::object(py::int_(int64_t(v[0]))) : py::float_(v[0]);
    return py::cast(v);
}

const char* kindName(ParamKind k) {
    switch (k) {
        case ParamKind::Number: return "number";
        case ParamKind::Integer: return "integer";
        case ParamKind::Vector3: return "vector3";
        case ParamKind::Vector4: return "vector4";
        case ParamKind::Vector2: return "vector2";
        case ParamKind::Enum: return "enum";
        case ParamKind::NumberOrAuto: return "number_or_auto";
    }
    return "?";
}

py::list keysList() {
    Scene defaults;
    py::list out;
    for (const auto& p : sceneParams()) {
        py::dict d;
        d["name"] = p.path;
        d["type"] = kindName(p.kind);
        d["default"] = getKey(defaults, p.path);
        d["doc"] = p.doc;
        d["choices"] = p.kind == ParamKind::Enum ? py::cast(std::vector<std::string>(p.choices)) : py::none();
        d["components"] = (p.kind == ParamKind::Vector2 || p.kind == ParamKind::Vector3 || p.kind == ParamKind::Vector4)
                              ? py::cast(std::vector<std::string>(p.choices))
                              : py::none();
        if (const auto& r = p.range)
            d["range"] = py::dict("min"_a = r->lo, "max"_a = r->hi, "min_exclusive"_a = r->loOpen,
                                  "max_exclusive"_a = r->hiOpen);
        else
            d["range"] = py::none();
        out.append(d);
    }
    return out;
}

PyScene loadScene(const py::handle& source) {
    PyScene s;
    if (py::isinstance<py::dict>(source)) {
        s.doc = loadSceneText(dictText(source), "<dict>");
    } else if (isPath(source)) {
        s.doc = loadSceneFile(pathOf(source));
    } else {
        throw py::type_error("load_scene() takes a path or a dict");
    }
    s.doc.validate();
    return s;
}

PyTimeline loadTimelineFrom(const py::handle& source) {
    PyTimeline t;
    if (py::isinstance<py::dict>(source)) {
        t.tl = loadTimelineText(dictText(source), "<dict>", decodeAudioMono);
    } else if (isPath(source)) {
        t.tl = loadTimeline(pathOf(source), decodeAudioMono);
    } else {
        throw py::type_error("load_timeline() takes a path or a dict");
    }
    // What `julia4d animate` checks after loading: the base scene and every frame.
    t.tl.base.validate();
    t.tl.validateAllFrames();
    py::object warn = py::module_::import("warnings").attr("warn");
    for (const auto& w : t.tl.warnings) warn(w, "stacklevel"_a = 2);
    return t;
}

/// The pass groups of an image's extra channels: "N" for N.x .. N.w, "diffuse" for diffuse.R ..
std::vector<std::pair<std::string, std::pair<size_t, size_t>>> passGroups(const Image& img) {
    std::vector<std::pair<std::string, std::pair<size_t, size_t>>> groups;
    for (size_t c = 0; c < img.auxNames.size(); ++c) {
        const std::string& n = img.auxNames[c];
        std::string g = n.substr(0, n.find('.'));
        if (!groups.empty() && groups.back().first == g && n.find('.') != std::string::npos)
            ++groups.back().second.second;
        else
            groups.push_back({g, {c, 1}});
    }
    return groups;
}

PyFrame renderScene(const PyScene& s, const py::object& passes, int threads) {
    std::vector<std::string> wanted;
    bool any = false;
    if (py::isinstance<py::bool_>(passes)) {
        any = passes.cast<bool>();
    } else if (!passes.is_none()) {
        wanted = passes.cast<std::vector<std::string>>();
        any = !wanted.empty();
    }
    if (threads < 0 || threads > 1024) throw py::value_error("threads: expected 0 (every core) to 1024");
    s.doc.validate();
    PyFrame f;
    f.scene = s.doc.scene;
    std::atomic<bool> cancel{false};
    RenderOptions opt;
    opt.threads = threads;
    opt.passes = any;
    opt.cancel = &cancel;
    runInterruptible([&] { f.image = render(f.scene, opt, &f.stats); }, cancel, [] {});
    std::vector<std::string> names;
    for (const auto& g : passGroups(f.image)) names.push_back(g.first);
    if (wanted.empty() && any) wanted = names;
    for (const auto& w : wanted)
        if (std::find(names.begin(), names.end(), w) == names.end()) {
            std::string known;
            for (const auto& n : names) known += (known.empty() ? "" : " ") + n;
            throw py::value_error(fmt::format("passes: no pass \"{}\" (the passes: {})", w, known));
        }
    f.passes = wanted;
    return f;
}

/// A NumPy view of `count` floats a pixel starting at `data`, `stride` floats apart, kept alive
/// by `owner` (the Frame): no copy.
py::array view(const py::object& owner, const Image& img, const float* data, size_t stride, size_t count, bool flat) {
    const auto f = py::ssize_t(sizeof(float));
    std::vector<py::ssize_t> shape{img.height, img.width}, strides{py::ssize_t(img.width * stride) * f,
                                                                   py::ssize_t(stride) * f};
    if (!flat) {
        shape.push_back(py::ssize_t(count));
        strides.push_back(f);
    }
    return py::array(py::dtype::of<float>(), shape, strides, data, owner);
}

std::string framesSpec(const py::handle& frames) {
    if (frames.is_none()) return "";
    if (py::isinstance<py::str>(frames)) return frames.cast<std::string>();
    if (py::isinstance<py::int_>(frames)) return std::to_string(frames.cast<long long>());
    if (py::isinstance(frames, py::module_::import("builtins").attr("range"))) {
        long long start = frames.attr("start").cast<long long>(), stop = frames.attr("stop").cast<long long>(),
                  step = frames.attr("step").cast<long long>();
        if (step != 1 || stop <= start) throw py::value_error("frames: a range must be non-empty with step 1");
        return fmt::format("{}-{}", start, stop - 1);
    }
    throw py::type_error("frames: expected \"A-B\", a frame number or a range");
}

py::dict animate(const py::object& timeline, const py::object& path, const py::object& frames,
                 const py::object& shard, const py::object& progress, bool preview, int threads, bool resume,
                 bool passes, const py::object& codec, const py::object& crf, const py::object& preset,
                 const py::object& bitrate, const py::object& pixFmt, const py::object& keepFrames) {
    PyTimeline loaded;
    const PyTimeline* tl = nullptr;
    if (py::isinstance<PyTimeline>(timeline)) {
        tl = &timeline.cast<const PyTimeline&>();
    } else {
        loaded = loadTimelineFrom(timeline);
        tl = &loaded;
    }
    if (threads < 0 || threads > 1024) throw py::value_error("threads: expected 0 (every core) to 1024");
    cli::AnimateArgs a;
    a.timeline = tl->tl.file;
    a.output = pathOf(path);
    a.frames = framesSpec(frames);
    if (!shard.is_none()) a.shard = shard.cast<std::string>();
    a.preview = preview;
    a.resume = resume;
    a.quiet = true;
    a.threads = threads;
    a.passes = passes ? "all" : "none";
    if (!codec.is_none()) a.video.codec = codec.cast<std::string>();
    if (!crf.is_none()) {
        a.video.crf = crf.cast<int>();
        if (a.video.crf < 0 || a.video.crf > 63) throw py::value_error("crf: expected 0-63");
    }
    if (!preset.is_none()) a.video.preset = py::str(preset).cast<std::string>();
    if (!bitrate.is_none()) {
        a.video.bitrate = bitrate.cast<long>();
        if (a.video.bitrate < 1 || a.video.bitrate > 10'000'000'000L) throw py::value_error("bitrate: expected 1 to 10^10");
    }
    if (!pixFmt.is_none()) a.video.pixFmt = pixFmt.cast<std::string>();
    if (!keepFrames.is_none()) a.keepFrames = pathOf(keepFrames);

    std::atomic<bool> cancel{false};
    std::mutex m;
    std::optional<ProgressReporter> reporter;
    int total = 0, reported = 0;
    AnimationStats stats;
    cli::AnimateHooks hooks;
    hooks.cancel = &cancel;
    hooks.stats = &stats;
    hooks.progress = [&](int frameCount) -> ProgressReporter& {
        std::lock_guard<std::mutex> lock(m);
        total = frameCount;
        return reporter.emplace(frameCount, "", true);
    };
    auto poll = [&] {
        int done = 0, of = 0;
        {
            std::lock_guard<std::mutex> lock(m);
            if (reporter) done = reporter->framesDone();
            of = total;
        }
        // Every count once, in order, even when frames finish faster than the polls.
        while (reported < done) {
            ++reported;
            if (!progress.is_none()) progress(reported, of);
        }
    };
    const Timeline copy = tl->tl;
    int status = 0;
    runInterruptible([&] { status = cli::animateTimeline(a, [&] { return copy; }, hooks); }, cancel, poll);
    if (status == 130 || stats.interrupted) throw Interrupted();
    return py::module_::import("json").attr("loads")(animationStatsJson(stats));
}

py::bytes pngBytes(const PyFrame& f) {
    std::vector<unsigned char> png = encodePng(f.image, PngCompression::zlib(6));
    return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
}

void translate(std::exception_ptr p) {
    try {
        if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
        py::object type = py::reinterpret_borrow<py::object>(g_inputError);
        py::object inst = type(py::str(e.what()));
        inst.attr("file") = e.loc().file;
        inst.attr("line") = e.loc().line;
        inst.attr("column") = e.loc().column;
        inst.attr("key") = e.key();
        inst.attr("message") = e.message();
        PyErr_SetObject(g_inputError, inst.ptr());
    } catch (const Interrupted&) {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const RuntimeError& e) {
        PyErr_SetString(g_error, e.what());
    }
}

}  // namespace
}  // namespace j4d::python

PYBIND11_MODULE(_julia4d, m) {
    using namespace j4d;
    using namespace j4d::python;
    // The image and video modules are loaded from this extension's folder, and call back into
    // julia4d (temporaries, atomic writes): Python opened the extension with RTLD_LOCAL, so its
    // symbols are made global for them (the executables export theirs with -rdynamic).
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&setModuleHome), &info) && info.dli_fname) {
        ::dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL);
        std::string dir = std::filesystem::path(info.dli_fname).parent_path().string();
        setModuleHome(dir, "the julia4d Python package's folder " + dir);
    }

    m.doc() = "Ray-traced four-dimensional quaternion Julia sets: scenes, renders and animations (docs/python.md).";
    m.attr("__version__") = JULIA4D_VERSION;
    g_inputError = PyErr_NewExceptionWithDoc(
        "julia4d.InputError",
        "Bad input, located as the command line prints it: 'file:line:column: error: key: message'.\n"
        "Attributes: file, line, column (0 when unknown), key, message.",
        PyExc_ValueError, nullptr);
    g_error = PyErr_NewExceptionWithDoc("julia4d.Error", "A failure outside the input (I/O, codec, a missing module).",
                                        PyExc_RuntimeError, nullptr);
    m.add_object("InputError", py::handle(g_inputError));
    m.add_object("Error", py::handle(g_error));
    py::register_exception_translator(&translate);

    py::class_<PyScene>(m, "Scene",
                        "A scene: every key of `julia4d keys`, with where each value came from (for errors).")
        .def(py::init<>(), "The default scene (every key at its default).")
        .def(
            "set", [](PyScene& s, const std::string& key, const py::object& value) { setKey(s.doc, s.sets, key, value); },
            "key"_a, "value"_a,
            "Sets a key by name as `--set key=value` does (the same registry and errors, located at\n"
            "'--set N', N counting this scene's set() calls), then checks the whole scene. A str is read\n"
            "as YAML (enum names, 'auto'), None is auto, numbers and sequences as they are. On an error\n"
            "(InputError) the scene is left unchanged.")
        .def("__setitem__", [](PyScene& s, const std::string& key, const py::object& value) {
            setKey(s.doc, s.sets, key, value);
        })
        .def(
            "get", [](const PyScene& s, const std::string& key) { return getKey(s.doc.scene, key); }, "key"_a,
            "A key's value: a float or int, a list for a vector, a str for an enum, None for auto.")
        .def("__getitem__", [](const PyScene& s, const std::string& key) { return getKey(s.doc.scene, key); })
        .def("copy", [](const PyScene& s) { return s; }, "An independent copy.")
        .def("validate", [](const PyScene& s) { s.doc.validate(); }, "Raises InputError if a value is out of range.")
        .def(
            "render", [](const PyScene& s, const py::object& passes, int threads) { return renderScene(s, passes, threads); },
            "passes"_a = false, "threads"_a = 0, "render(self, passes=...): see julia4d.render.")
        .def_property_readonly("yaml", [](const PyScene& s) { return sceneToYaml(s.doc.scene); },
                               "The whole scene as YAML (as `julia4d sample` prints it); loads back bit for bit.")
        .def_property_readonly("file", [](const PyScene& s) { return s.doc.file; },
                               "The file the scene came from ('<dict>' for a dict, '' for the defaults).")
        .def("__repr__", [](const PyScene& s) {
            return fmt::format("<julia4d.Scene {}x{} from {}>", s.doc.scene.image.width, s.doc.scene.image.height,
                               s.doc.file.empty() ? "the defaults" : "'" + s.doc.file + "'");
        });

    py::class_<PyTimeline>(m, "Timeline", "A timeline: a base scene, a frame rate and tracks (docs/timelines).")
        .def_property_readonly("frame_count", [](const PyTimeline& t) { return t.tl.frameCount; })
        .def_property_readonly("fps", [](const PyTimeline& t) { return t.tl.fps; })
        .def_property_readonly("file", [](const PyTimeline& t) { return t.tl.file; })
        .def_property_readonly("hash", [](const PyTimeline& t) { return t.tl.hashHex(); },
                               "The hash of the timeline and its base scene, as videos record it.")
        .def("__len__", [](const PyTimeline& t) { return t.tl.frameCount; })
        .def(
            "sample",
            [](const PyTimeline& t, int frame, bool preview) {
                if (frame < 0 || frame >= t.tl.frameCount)
                    throw py::index_error(
                        fmt::format("frame {} is outside the timeline's frames 0-{}", frame, t.tl.frameCount - 1));
                PyScene s;
                s.doc = t.tl.base;
                s.doc.scene = t.tl.frameScene(frame);
                if (preview) s.doc.scene = previewScene(s.doc.scene);
                return s;
            },
            "frame"_a, "preview"_a = false,
            "Frame `frame`'s fully interpolated scene (as `julia4d sample`); rendering it gives the frame\n"
            "bit for bit. preview: the --preview draft.")
        .def(
            "set",
            [](PyTimeline& t, const std::string& key, const py::object& value) {
                Timeline next = t.tl;
                applyOverride(next.base, key + "=" + valueText(value), ++t.sets);
                next.base.validate();
                next.validateAllFrames();
                t.tl = std::move(next);
            },
            "key"_a, "value"_a, "Sets a key of the base scene as `julia4d animate --set` does; tracks still override it.")
        .def("__repr__", [](const PyTimeline& t) {
            return fmt::format("<julia4d.Timeline '{}' {} frames at {} fps>", t.tl.file, t.tl.frameCount, t.tl.fps);
        });

    py::class_<PyFrame>(m, "Frame",
                        "A rendered image. Its arrays are views of the frame's own buffers (no copies), rows from\n"
                        "the top; shown inline in Jupyter (_repr_png_).")
        .def_property_readonly("width", [](const PyFrame& f) { return f.image.width; })
        .def_property_readonly("height", [](const PyFrame& f) { return f.image.height; })
        .def_property_readonly(
            "rgba",
            [](const py::object& self) {
                const auto& f = self.cast<const PyFrame&>();
                return view(self, f.image, f.image.rgba.data(), 4, 4, false);
            },
            "float32 (height, width, 4): linear RGB, A = coverage; as the EXR's R G B A.")
        .def_property_readonly(
            "depth",
            [](const py::object& self) {
                const auto& f = self.cast<const PyFrame&>();
                return view(self, f.image, f.image.depth.data(), 1, 1, true);
            },
            "float32 (height, width): the nearest sample's ray parameter t, +inf where every ray missed\n"
            "(the EXR's Z).")
        .def_property_readonly(
            "passes",
            [](const py::object& self) {
                const auto& f = self.cast<const PyFrame&>();
                py::dict d;
                const size_t n = f.image.auxChannels();
                for (const auto& [name, span] : passGroups(f.image)) {
                    if (std::find(f.passes.begin(), f.passes.end(), name) == f.passes.end()) continue;
                    d[py::str(name)] = view(self, f.image, f.image.aux.data() + span.first, n, span.second, false);
                }
                return d;
            },
            "The compositing passes asked for, by name: 'N' and 'P' (4D: x y z w), 'diffuse', 'specular',\n"
            "... (R G B), each float32 (height, width, channels), the EXR's channels of that name.")
        .def_property_readonly(
            "channels",
            [](const PyFrame& f) {
                std::vector<std::string> names;
                for (const auto& [name, span] : passGroups(f.image))
                    if (std::find(f.passes.begin(), f.passes.end(), name) != f.passes.end())
                        for (size_t c = 0; c < span.second; ++c) names.push_back(f.image.auxNames[span.first + c]);
                return names;
            },
            "The passes' channel names, as the EXR names them ('N.x', 'diffuse.R', ...).")
        .def_property_readonly(
            "stats",
            [](const PyFrame& f) { return py::module_::import("json").attr("loads")(statsJson(f.stats, f.scene)); },
            "What `julia4d render --stats` writes: iterations, samples, seconds, ...")
        .def("_repr_png_", &pngBytes, "The frame as an 8-bit sRGB PNG, as `julia4d render -o x.png` writes it.")
        .def("png", &pngBytes, "The frame as PNG bytes (8-bit sRGB, dithered).")
        .def(
            "save",
            [](const PyFrame& f, const py::object& path) {
                std::string p = pathOf(path);
                if (!isImagePath(p)) throw py::value_error("save(): use a .png, .tif, .exr or .jpg path");
                writeImage(f.image, p);
            },
            "path"_a,
            "Writes the frame as `julia4d render` does: .png, .tif, .jpg, or .exr with R G B A Z and the\n"
            "passes it was rendered with.")
        .def("__repr__", [](const PyFrame& f) {
            return fmt::format("<julia4d.Frame {}x{}, {} passes>", f.image.width, f.image.height, f.passes.size());
        });

    m.def("load_scene", &loadScene, "source"_a,
          "A scene from a YAML file (a path) or a dict of the same keys; checked, errors raise InputError.");
    m.def("load_timeline", &loadTimelineFrom, "source"_a,
          "A timeline from a YAML file (a path) or a dict; every frame checked as `julia4d animate` does.\n"
          "A dict's `scene:` file is found from the current folder.");
    m.def("render", &renderScene, "scene"_a, "passes"_a = false, "threads"_a = 0,
          "Renders a scene into a Frame (NumPy views: rgba, depth, passes). passes: False (none), True\n"
          "(all), or a list of names ('N', 'P', 'diffuse', ...). threads: 0 = every core. The GIL is\n"
          "released while rendering; Ctrl-C stops it and raises KeyboardInterrupt.");
    m.def("keys", &keysList,
          "Every scene key, as `julia4d keys` lists them: dicts of name, type ('number', 'integer',\n"
          "'vector3', 'vector4', 'enum', 'number_or_auto'), default, doc, choices (enums),\n"
          "components (vectors) and range: the interval every component must lie in (min, max,\n"
          "min_exclusive, max_exclusive; +-inf where unbounded), None where it only has to be finite.");
    m.def("animate", &animate, "timeline"_a, "path"_a, py::kw_only(), "frames"_a = py::none(), "shard"_a = py::none(),
          "progress"_a = py::none(), "preview"_a = false, "threads"_a = 0, "resume"_a = false, "passes"_a = true,
          "codec"_a = py::none(), "crf"_a = py::none(), "preset"_a = py::none(), "bitrate"_a = py::none(),
          "pix_fmt"_a = py::none(), "keep_frames"_a = py::none(),
          "Renders a timeline (a Timeline, a path or a dict) to a frame pattern ('frames/f_%05d.png') or a\n"
          "video (.mp4 .mkv .webm .mov) through the pipeline `julia4d animate` runs: the same checks,\n"
          "files and bytes. progress(done, total) is called after each frame. Ctrl-C finishes the frame\n"
          "in hand, keeps every whole frame (a video stays playable) and raises KeyboardInterrupt.\n"
          "Returns what `animate --stats` writes.");
    for (const char* name : {"Scene", "Timeline", "Frame"}) m.attr(name).attr("__module__") = "julia4d";
}
