#pragma once
// Reading any input file (scene, timeline, sound, frames, videos) the one way: opened without
// waiting, checked to be a regular file of a bounded size, then read. A FIFO, a device, a socket
// or a link to one is refused with one line, never waited on (an open of a FIFO with no writer,
// or a read of /dev/zero, would block or run without end).

#include <cstdint>
#include <string>

#include "core/error.h"

namespace j4d {

/// The largest scene or timeline file julia4d reads (4 MiB; the shipped ones are a few KiB).
inline constexpr uintmax_t MAX_INPUT_BYTES = uintmax_t(4) << 20;
/// The largest sound file (4 GiB: a 3-hour 48 kHz stereo 16-bit WAV is about 2 GB) and image file (16 GiB: the pixel cap, MAX_READ_PIXELS, is
/// what bounds an image; this only refuses what no frame can be).
inline constexpr uintmax_t MAX_AUDIO_BYTES = uintmax_t(4) << 30;
inline constexpr uintmax_t MAX_IMAGE_FILE_BYTES = uintmax_t(16) << 30;

/// An input file opened for reading: open(O_NONBLOCK), so that neither a FIFO nor a device can
/// make the open wait, then fstat on what was opened, which must be a regular file of at most
/// `maxBytes`. Anything else is an InputError at `from` with `key` (the file itself when `from`
/// is {path, 0, 0}), saying what the path is: "is a named pipe (FIFO), not a sound file".
class InputFile {
  public:
    /// `what` names the kind of file in messages, with its article ("a sound file", "an image").
    InputFile(const std::string& path, const SourceLoc& from, const std::string& key, const std::string& what,
              uintmax_t maxBytes);
    /// The same, with errors at the path itself.
    InputFile(const std::string& path, const std::string& what, uintmax_t maxBytes);
    InputFile(InputFile&& o) noexcept;
    InputFile& operator=(InputFile&&) = delete;
    InputFile(const InputFile&) = delete;
    ~InputFile();

    int fd() const { return m_fd; }
    /// The size when opened (a regular file's st_size).
    uintmax_t size() const { return m_size; }
    const std::string& path() const { return m_path; }
    /// Reads up to `n` bytes (0 at the end); throws RuntimeError on a read error.
    size_t read(void* buf, size_t n);
    /// The whole file, at most the size it was opened with.
    std::string readAll();
    /// Up to `n` bytes from the file's start (fewer only at its end), leaving read()'s position
    /// where it is: what a reader sniffs before it reads.
    size_t peek(void* buf, size_t n);

  private:
    std::string m_path;
    int m_fd = -1;
    uintmax_t m_size = 0;
};

/// Checks `path` the way InputFile opens it, for readers that must open the path themselves
/// (OpenImageIO picks its reader by the name): after it, the path is a regular file.
void checkInputFile(const std::string& path, const SourceLoc& from, const std::string& key, const std::string& what,
                    uintmax_t maxBytes);

/// The whole text of a scene or timeline file, or of stdin for "-" (the one explicit way to pipe
/// a document in). Refuses, with an InputError, what cannot be one: a missing or unreadable path,
/// anything but a regular file (InputFile), more than MAX_INPUT_BYTES, and content that is not
/// text (NUL or other control bytes). The error sits at `from` with `key` (a file named inside
/// another, e.g. a timeline's `scene:`), else at the path itself; it never quotes the content.
std::string readInputFile(const std::string& path, const SourceLoc& from, const std::string& key);
/// The same, with errors at the path itself.
std::string readInputFile(const std::string& path);

}  // namespace j4d
