#pragma once
// Reading a scene or timeline file: bounded, and refusing what cannot be a document.

#include <cstdint>
#include <string>

#include "core/error.h"

namespace j4d {

/// The largest scene or timeline file julia4d reads (4 MiB; the shipped ones are a few KiB).
inline constexpr uintmax_t MAX_INPUT_BYTES = uintmax_t(4) << 20;

/// The whole text of a scene or timeline file. Refuses, with an InputError, what cannot be one:
/// a missing or unreadable path, a directory, a device or socket (a regular file or a pipe is
/// read), more than MAX_INPUT_BYTES (reading stops there, so /dev/zero-like inputs cost
/// nothing), and content that is not text (NUL or other control bytes). The error sits at
/// `from` with `key` (a file named inside another, e.g. a timeline's `scene:`), else at the
/// path itself; it never quotes the file's content.
std::string readInputFile(const std::string& path, const SourceLoc& from, const std::string& key);
/// The same, with errors at the path itself.
std::string readInputFile(const std::string& path);

}  // namespace j4d
