// Outputs never collide: the files a command will write, and the ones it reads, compared before
// anything is written (by path and by file identity), so that no run replaces its own input
// or writes two outputs into one file.

#include <filesystem>
#include <fmt/format.h>
#include <optional>
#include <sys/stat.h>

#include "cli/commands.h"
#include "io/frame_sequence.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace fs = std::filesystem;

namespace {

/// The path as the file system resolves it (links in the existing part followed).
fs::path resolved(const std::string& p) {
    std::error_code ec;
    fs::path abs = fs::absolute(p, ec);
    if (ec) return fs::path(p).lexically_normal();
    fs::path c = fs::weakly_canonical(abs, ec);
    return ec ? abs.lexically_normal() : c;
}

/// Device and inode of an existing regular file or folder (a device or FIFO, such as
/// /dev/null, may take several outputs and is never compared).
std::optional<std::pair<dev_t, ino_t>> identity(const std::string& p) {
    struct stat st {};
    if (::stat(p.c_str(), &st) != 0 || !(S_ISREG(st.st_mode) || S_ISDIR(st.st_mode))) return std::nullopt;
    return std::make_pair(st.st_dev, st.st_ino);
}

bool special(const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && !(S_ISREG(st.st_mode) || S_ISDIR(st.st_mode));
}

bool samePath(const std::string& a, const std::string& b) {
    if (special(a) || special(b)) return false;
    if (resolved(a) == resolved(b)) return true;
    auto ia = identity(a), ib = identity(b);
    return ia && ib && *ia == *ib;
}

std::string folderOf(const std::string& p) {
    std::string d = fs::path(p).parent_path().string();
    return d.empty() ? "." : d;
}

/// The frame number `p` is of `pattern` (same folder, a name the pattern writes), or -1.
int frameOf(const std::string& pattern, const std::string& p) {
    FramePattern fp = FramePattern::parse(pattern);
    if (!samePath(folderOf(pattern), folderOf(p))) return -1;
    return fp.match(fs::path(p).filename().string());
}

std::string describe(const NamedPath& p) {
    switch (p.kind) {
        case NamedPath::Input:
            return fmt::format("the input {} (\"{}\")", p.flag, p.path);
        case NamedPath::InputFrames:
            return fmt::format("the input frames {}", p.path);
        case NamedPath::Output:
        case NamedPath::Frames:
        case NamedPath::Folder:
            break;
    }
    return p.flag + " " + p.path;
}

/// How `a` overlaps `b` ("is", "is frame 3 of", ...), or "" when they do not.
std::string overlap(const NamedPath& a, const NamedPath& b) {
    auto framesOf = [](const NamedPath& p) -> std::string {
        if (p.kind == NamedPath::Frames || p.kind == NamedPath::InputFrames) return p.path;
        if (p.kind == NamedPath::Folder) return (fs::path(p.path) / "frame_%05d.png").string();
        return "";
    };
    const std::string fa = framesOf(a), fb = framesOf(b);
    if (fa.empty() && fb.empty()) return samePath(a.path, b.path) ? "is" : "";
    if (!fa.empty() && !fb.empty()) {
        // Two sequences: the same folder and the same spelling of names.
        FramePattern pa = FramePattern::parse(fa), pb = FramePattern::parse(fb);
        bool same = samePath(folderOf(fa), folderOf(fb)) && pa.suffix == pb.suffix &&
                    fs::path(pa.prefix).filename() == fs::path(pb.prefix).filename();
        return same ? "writes the same frames as" : "";
    }
    const NamedPath& seq = fa.empty() ? b : a;
    const NamedPath& file = fa.empty() ? a : b;
    if (seq.kind == NamedPath::Folder && samePath(seq.path, file.path)) return "is";
    int f = frameOf(fa.empty() ? fb : fa, file.path);
    if (f < 0) return "";
    return &file == &a ? fmt::format("is frame {} of", f) : fmt::format("writes its frame {} over", f);
}

}  // namespace

void checkDistinctPaths(const std::vector<NamedPath>& paths) {
    for (size_t j = 0; j < paths.size(); ++j) {
        const NamedPath& b = paths[j];
        if (b.path.empty() || b.path == "-") continue;
        const bool bOut = b.kind == NamedPath::Output || b.kind == NamedPath::Frames || b.kind == NamedPath::Folder;
        for (size_t i = 0; i < j; ++i) {
            const NamedPath& a = paths[i];
            if (a.path.empty() || a.path == "-") continue;
            const bool aOut = a.kind == NamedPath::Output || a.kind == NamedPath::Frames || a.kind == NamedPath::Folder;
            if (!aOut && !bOut) continue;  // reading one file twice is fine
            // Named at the output (the later one of two outputs), about the other.
            const NamedPath& at = bOut ? b : a;
            const NamedPath& other = bOut ? a : b;
            std::string why = overlap(at, other);
            if (why.empty()) continue;
            throw InputError(CMDLINE, at.flag,
                             fmt::format("\"{}\" {} {} (outputs and inputs must all be different files)", at.path,
                                         why, describe(other)));
        }
    }
}

std::vector<NamedPath> timelineInputs(const Timeline& tl, const std::string& flag) {
    std::vector<NamedPath> in = {{flag, tl.file, NamedPath::Input}};
    if (!tl.base.file.empty() && tl.base.file != tl.file) in.push_back({"scene", tl.base.file, NamedPath::Input});
    if (!tl.audioFile.empty()) in.push_back({"audio", tl.audioFile, NamedPath::Input});
    return in;
}

}  // namespace j4d::cli
