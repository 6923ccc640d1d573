#pragma once
// Errors the user can act on. Input errors carry the place in a file (or on the command line)
// they came from and the key path they concern; main() prints what() and exits with status 2.

#include <stdexcept>
#include <string>
#include <vector>

namespace j4d {

/// Where a value came from: a file with 1-based line and column, or a pseudo-file such as "--set".
struct SourceLoc {
    std::string file;  // path as the user gave it
    int line = 0;      // 1-based; 0 when unknown
    int column = 0;    // 1-based; 0 when unknown

    std::string str() const;
};

/// Bad user input: "file:line:col: error: key: message".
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

/// Thrown when SIGINT/SIGTERM asked the run to stop; main() exits with status 130.
class Interrupted : public std::runtime_error {
  public:
    Interrupted() : std::runtime_error("interrupted") {}
};

/// The closest candidate by edit distance, or "" when nothing is close enough to suggest.
std::string didYouMean(const std::string& word, const std::initializer_list<std::string>& candidates);
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace j4d
