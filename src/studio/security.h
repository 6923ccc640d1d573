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

/// resolveUnder() refused the path; the server answers 403.
struct PathRefused : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// True if addr is a loopback address or name (127.0.0.0/8, ::1, localhost).
bool isLoopback(const std::string& addr);

}  // namespace j4d::studio
