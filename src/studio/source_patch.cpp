#include "studio/source_patch.h"

#include <algorithm>
#include <fmt/format.h>

#include "core/error.h"
#include "scene/params.h"
#include "studio/edit_timeline.h"
#include "timeline/yaml_outline.h"
#include "timeline/yaml_writer.h"

namespace j4d::studio {

namespace fs = std::filesystem;

namespace {

/// The text as lines with their byte offsets, and the questions patching asks of them.
struct Lines {
    const std::string& text;
    std::vector<size_t> start;  // start[i] = offset of line i; start.back() = text.size()

    explicit Lines(const std::string& t) : text(t) {
        start.push_back(0);
        for (size_t i = 0; i < t.size(); ++i)
            if (t[i] == '\n') start.push_back(i + 1);
        if (start.back() != t.size()) start.push_back(t.size());
    }
    int count() const { return int(start.size()) - 1; }
    size_t at(int line) const { return start[size_t(std::min(line, count()))]; }
    std::string_view line(int i) const {
        std::string_view v(text.data() + start[size_t(i)], start[size_t(i) + 1] - start[size_t(i)]);
        while (!v.empty() && (v.back() == '\n' || v.back() == '\r')) v.remove_suffix(1);
        return v;
    }
    int indent(int i) const {
        auto v = line(i);
        int n = 0;
        while (n < int(v.size()) && v[size_t(n)] == ' ') ++n;
        return n;
    }
    bool blankOrComment(int i) const {
        auto v = line(i);
        size_t n = v.find_first_not_of(' ');
        return n == std::string_view::npos || v[n] == '#';
    }
    /// The byte range of a block-mapping entry whose key starts line keyLine at column keyCol:
    /// the key's line and every deeper line after it, up to its last content line (comments
    /// after that belong to what follows).
    std::pair<size_t, size_t> entry(int keyLine, int keyCol) const {
        int last = keyLine;
        for (int l = keyLine + 1; l < count(); ++l) {
            if (blankOrComment(l)) continue;
            if (indent(l) <= keyCol) break;
            last = l;
        }
        return {at(keyLine), at(last + 1)};
    }
    /// The end of the scalar that starts at (line, col): a quoted one at its closing quote,
    /// a plain one before a comment or the line's end.
    size_t scalarEnd(int lineNo, int col) const {
        auto v = line(lineNo);
        size_t i = size_t(col);
        if (i < v.size() && (v[i] == '"' || v[i] == '\'')) {
            char q = v[i];
            for (size_t j = i + 1; j < v.size(); ++j) {
                if (q == '"' && v[j] == '\\') {
                    ++j;
                    continue;
                }
                if (v[j] == q) {
                    if (q == '\'' && j + 1 < v.size() && v[j + 1] == '\'') {
                        ++j;
                        continue;
                    }
                    return start[size_t(lineNo)] + j + 1;
                }
            }
            return start[size_t(lineNo)] + v.size();
        }
        size_t end = v.size();
        for (size_t j = i; j + 1 < v.size(); ++j)
            if (v[j] == ' ' && v[j + 1] == '#') {
                end = j;
                break;
            }
        while (end > i && v[end - 1] == ' ') --end;
        return start[size_t(lineNo)] + end;
    }
};

struct Edit {
    size_t begin, end;
    std::string text;
};

std::string apply(const std::string& text, std::vector<Edit> edits) {
    std::stable_sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.begin < b.begin; });
    std::string out;
    size_t at = 0;
    for (const Edit& e : edits) {
        out.append(text, at, e.begin - at);
        out += e.text;
        at = e.end;
    }
    out.append(text, at, std::string::npos);
    return out;
}

/// The top-level entry named `name`, or null.
const YamlEntry* topEntry(const std::vector<YamlEntry>& root, const std::string& name) {
    for (const YamlEntry& e : root)
        if (e.keyIsScalar && e.key == name) return &e;
    return nullptr;
}

std::string fpsText(const EditTimeline& e) {
    if (e.fpsNum > 0) return e.fpsDen == 1 ? fmt::format("{}", e.fpsNum) : fmt::format("{}/{}", e.fpsNum, e.fpsDen);
    return yamlNumber(e.fps);
}

}  // namespace

std::string patchSource(const EditTimeline& e) {
    const std::string& text = e.source;
    const Lines lines(text);
    const std::vector<YamlEntry> root = yamlOutline(text);
    std::vector<Edit> edits;
    auto valueStart = [&](const YamlEntry& x) { return lines.at(x.valueAt.line) + size_t(x.valueAt.column); };
    auto valueEnd = [&](const YamlEntry& x) { return lines.scalarEnd(x.valueAt.line, x.valueAt.column); };

    // The line where new top-level entries go: before the first one (after the file's header).
    size_t firstEntry = text.size();
    for (const YamlEntry& x : root) firstEntry = std::min(firstEntry, lines.at(x.keyAt.line));

    if (e.lengthEdited) {
        const YamlEntry* fps = topEntry(root, "fps");
        if (fps && fps->isScalar)
            edits.push_back({valueStart(*fps), valueEnd(*fps), fpsText(e)});
        else
            edits.push_back({firstEntry, firstEntry, "fps: " + fpsText(e) + "\n"});
        const YamlEntry* frames = topEntry(root, "frames");
        const YamlEntry* dur = topEntry(root, "duration");
        if (frames && frames->isScalar)
            edits.push_back({valueStart(*frames), valueEnd(*frames), fmt::format("{}", e.frames)});
        else if (dur && dur->isScalar)
            edits.push_back({lines.at(dur->keyAt.line) + size_t(dur->keyAt.column), valueEnd(*dur),
                             fmt::format("frames: {}", e.frames)});
        else
            edits.push_back({firstEntry, firstEntry, fmt::format("frames: {}\n", e.frames)});
    }

    // The tracks as the file has them: canonical path -> (key as written, byte range).
    const YamlEntry* tracks = topEntry(root, "tracks");
    std::vector<std::string> inFile;
    size_t appendAt = text.size();
    int trackIndent = 2;
    bool block = tracks && (tracks->isNull || (tracks->isMap && tracks->isBlock && !tracks->entries.empty()));
    if (block && tracks->isMap)
        for (const YamlEntry& x : tracks->entries)
            if (lines.indent(x.keyAt.line) != x.keyAt.column) block = false;
    if (block && e.tracks.empty()) {
        // Every track deleted: `tracks:` goes too (an empty one is not a list of tracks).
        auto [begin, end] = lines.entry(tracks->keyAt.line, tracks->keyAt.column);
        edits.push_back({begin, end, ""});
    } else if (block) {
        appendAt = lines.at(tracks->keyAt.line + 1);
        for (const YamlEntry& x : tracks->entries) {
            auto [begin, end] = lines.entry(x.keyAt.line, x.keyAt.column);
            trackIndent = x.keyAt.column;
            appendAt = end;
            auto target = resolveParam(x.key);
            const std::string path = target ? target->path : x.key;
            inFile.push_back(path);
            auto t = std::find_if(e.tracks.begin(), e.tracks.end(), [&](const EditTrack& y) { return y.path == path; });
            if (t == e.tracks.end())
                edits.push_back({begin, end, ""});
            else if (t->edited)
                edits.push_back({begin, end, trackYaml(*t, x.key, x.keyAt.column)});
        }
    }
    std::string added;
    for (const EditTrack& t : e.tracks)
        if (std::find(inFile.begin(), inFile.end(), t.path) == inFile.end())
            added += trackYaml(t, t.path, trackIndent);
    if (!tracks) {
        if (!added.empty()) {
            std::string section = text.empty() || text.back() == '\n' ? "" : "\n";
            section += "tracks:\n";
            section += added;
            edits.push_back({text.size(), text.size(), std::move(section)});
        }
    } else if (block) {
        if (!added.empty() && !e.tracks.empty()) {
            if (appendAt == text.size() && !text.empty() && text.back() != '\n') added = "\n" + added;
            edits.push_back({appendAt, appendAt, added});
        }
    } else {
        // `tracks: {...}` in flow style: the whole entry is written afresh, in block style
        // (formula and audio tracks too, their formulas as written).
        auto [begin, end] = lines.entry(tracks->keyAt.line, tracks->keyAt.column);
        std::string all = "tracks:\n";
        for (const EditTrack& t : e.tracks) all += trackYaml(t, t.path, 2);
        edits.push_back({begin, end, e.tracks.empty() ? "" : all});
    }
    return apply(text, std::move(edits));
}

std::string relocateReferences(const std::string& text, const fs::path& fromDir, const fs::path& toDir) {
    if (fs::weakly_canonical(fromDir) == fs::weakly_canonical(toDir)) return text;
    const Lines lines(text);
    const std::vector<YamlEntry> root = yamlOutline(text);
    std::vector<Edit> edits;
    for (const char* name : {"scene", "audio"}) {
        const YamlEntry* value = topEntry(root, name);
        if (!value || !value->isScalar || value->scalar.empty()) continue;
        fs::path file = fs::path(value->scalar);
        if (file.is_relative()) file = fromDir / file;
        std::string moved = fs::relative(fs::weakly_canonical(file), fs::weakly_canonical(toDir)).string();
        edits.push_back({lines.at(value->valueAt.line) + size_t(value->valueAt.column),
                         lines.scalarEnd(value->valueAt.line, value->valueAt.column), yamlPathText(moved)});
    }
    return apply(text, std::move(edits));
}

}  // namespace j4d::studio
