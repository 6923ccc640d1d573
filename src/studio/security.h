#pragma once
// The studio's guards: a random session token every request must carry, and a path check that
// keeps every file the server reads or writes inside the opened file's folder.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/error.h"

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

/// resolveUnder() refused the path; the server answers 403.
struct PathRefused : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// True if a component of p is hidden (".ssh", ".env", ".git": a name starting with a dot).
bool hasHiddenPart(const std::filesystem::path& p);

/// The file /files may send for `relative`: resolveUnder's checks, no hidden file or folder on
/// the way (also after symlinks), and only the kinds the page shows: videos, stills, sound.
/// Throws PathRefused otherwise.
std::filesystem::path resolveServable(const std::filesystem::path& root, const std::string& relative);

/// The wall for a file a page's timeline names (`scene:`, `audio:`; timeline.h's
/// FileReferenceCheck): inside root and not hidden, or PathRefused, with one message that is
/// the same whether or not a file outside exists.
void checkReference(const std::filesystem::path& root, const std::string& path, const SourceLoc& at,
                    const std::string& key);

/// True if addr is a loopback address or name (127.0.0.0/8, ::1, localhost).
bool isLoopback(const std::string& addr);

}  // namespace j4d::studio
