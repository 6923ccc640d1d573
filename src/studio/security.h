#pragma once
// The studio's guards: a random session token every request must carry, and a path check that
// keeps every file the server reads or writes inside the opened file's folder.

#include <filesystem>
#include <string>

namespace j4d::studio {

/// 32 hex digits (128 bits) from the system's random device.
std::string makeToken();

/// Constant-time comparison, so the token cannot be guessed byte by byte from response times.
bool tokenMatches(const std::string& given, const std::string& token);

/// The file `relative` names inside `root` (an existing folder), or throws PathRefused when it
/// is empty, absolute, has a ".." component or a NUL, or leads outside root through a symlink.
/// The file itself need not exist (a save target), but its folder must lie inside root.
std::filesystem::path resolveUnder(const std::filesystem::path& root, const std::string& relative);

/// True if p (which need not exist) lies inside root once symlinks are resolved.
bool isInside(const std::filesystem::path& root, const std::filesystem::path& p);

/// The base scene a timeline file names in a top-level `scene:` line ("" if none), found without
/// parsing YAML, so the path can be checked before the loader reads that file.
std::string baseSceneReference(const std::string& timelineText);

/// resolveUnder() refused the path; the server answers 403.
struct PathRefused : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// True if addr is a loopback address or name (127.0.0.0/8, ::1, localhost).
bool isLoopback(const std::string& addr);

}  // namespace j4d::studio
