#pragma once
// Errors the user can act on. Input errors carry the place in a file (or on the command line)
// they came from and the key path they concern; main() prints what() and exits with status 2.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace j4d {

/// Where a value came from: a file with 1-based line and column, or a pseudo-file such as "--set".
struct SourceLoc {
    std::string file;  // path as the user gave it
    int line = 0;      // 1-based; 0 when unknown
    int column = 0;    // 1-based; 0 when unknown

    std::string str() const;
};

/// Bad user input: "file:line:col: error: key: message". The file, key and message are stored
/// escaped (escapeText): control characters, terminal escapes and invalid UTF-8 never reach the
/// terminal, and a key path is capped at MAX_KEY_CHARS.
class InputError : public std::runtime_error {
  public:
    InputError(const SourceLoc& loc, const std::string& key, const std::string& message);
    const SourceLoc& loc() const { return m_loc; }
    const std::string& key() const { return m_key; }
    const std::string& message() const { return m_message; }

  private:
    SourceLoc m_loc;
    std::string m_key;
    std::string m_message;
};

/// A failure outside the user's input (I/O, codec); main() exits with status 1.
class RuntimeError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// A file whose bytes are not what it is read as (a damaged image, a frame of another size): a
/// RuntimeError where julia4d wrote the file (resume renders such a frame again), and bad input
/// where the user gave it (encode's frames: cli/encode.cpp).
class BadFileContent : public RuntimeError {
  public:
    BadFileContent(std::string path, std::string reason)
        : RuntimeError(path + ": " + reason), m_path(std::move(path)), m_reason(std::move(reason)) {}
    const std::string& path() const { return m_path; }
    const std::string& reason() const { return m_reason; }  // what is wrong, without the path

  private:
    std::string m_path, m_reason;
};

/// Thrown when SIGINT/SIGTERM asked the run to stop; main() exits with status 130.
class Interrupted : public std::runtime_error {
  public:
    Interrupted() : std::runtime_error("interrupted") {}
};

/// Longest key path an InputError prints (a longer one is cut and ends in "...").
inline constexpr size_t MAX_KEY_CHARS = 100;

/// `text` made safe to print on one line of a terminal: \n \t \r as such, other control
/// characters (C0, DEL, C1) and bytes that are not valid UTF-8 as \xNN; valid UTF-8 and
/// backslashes are kept, so escaping is idempotent. With maxChars, at most that many input bytes
/// are kept and a cut text ends in "...".
std::string escapeText(std::string_view text, size_t maxChars = std::string_view::npos);

/// The closest candidate by edit distance, or "" when nothing is close enough to suggest.
std::string didYouMean(const std::string& word, const std::initializer_list<std::string>& candidates);
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace j4d
