#include "core/input_file.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

namespace j4d {

namespace {

std::string kindOf(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a named pipe (FIFO)";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

std::string sizeText(uintmax_t bytes) {
    if (bytes >= (uintmax_t(1) << 30) && bytes % (uintmax_t(1) << 30) == 0)
        return fmt::format("{} GiB", bytes >> 30);
    return fmt::format("{} MiB", bytes >> 20);
}

// Stdin, read at most once per process.
std::string stdinText;
bool stdinRead = false;

[[noreturn]] void fail(const std::string& path, const SourceLoc& from, const std::string& key,
                       const std::string& what) {
    const bool self = from.file == path && from.line == 0;
    // Messages about a file named in another one say which file; about the input itself, not.
    throw InputError(from, key, self ? what : "\"" + path + "\": " + what);
}

}  // namespace

InputFile::InputFile(const std::string& path, const SourceLoc& from, const std::string& key,
                     const std::string& what, uintmax_t maxBytes)
    : m_path(path) {
    const bool self = from.file == path && from.line == 0;
    auto notOne = [&](mode_t m) { fail(path, from, key, "is " + kindOf(m) + ", not " + what); };
    // stat first (it follows links): a device or FIFO is refused before it is even opened.
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (self)
            fail(path, from, key,
                 errno == ENOENT ? "cannot open the file" : std::string("cannot open the file: ") + std::strerror(errno));
        fail(path, from, key, std::string("cannot open: ") + std::strerror(errno));
    }
    if (!S_ISREG(st.st_mode)) notOne(st.st_mode);
    // O_NONBLOCK: had the path become a FIFO since the stat, the open returns at once.
    m_fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (m_fd < 0)
        fail(path, from, key, std::string(self ? "cannot open the file: " : "cannot open: ") + std::strerror(errno));
    // What was opened is what counts.
    if (::fstat(m_fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(m_fd);
        m_fd = -1;
        notOne(st.st_mode);
    }
    if (uintmax_t(st.st_size) > maxBytes) {
        ::close(m_fd);
        m_fd = -1;
        fail(path, from, key, fmt::format("is larger than {}, the limit for {}", sizeText(maxBytes), what));
    }
    ::fcntl(m_fd, F_SETFL, ::fcntl(m_fd, F_GETFL) & ~O_NONBLOCK);
    m_size = uintmax_t(st.st_size);
}

InputFile::InputFile(const std::string& path, const std::string& what, uintmax_t maxBytes)
    : InputFile(path, {path, 0, 0}, "", what, maxBytes) {}

InputFile::InputFile(InputFile&& o) noexcept : m_path(std::move(o.m_path)), m_fd(o.m_fd), m_size(o.m_size) {
    o.m_fd = -1;
}

InputFile::~InputFile() {
    if (m_fd >= 0) ::close(m_fd);
}

size_t InputFile::read(void* buf, size_t n) {
    for (;;) {
        ssize_t got = ::read(m_fd, buf, n);
        if (got >= 0) return size_t(got);
        if (errno != EINTR) throw RuntimeError(m_path + ": cannot read: " + std::strerror(errno));
    }
}

size_t InputFile::peek(void* buf, size_t n) {
    size_t have = 0;
    while (have < n) {
        ssize_t got = ::pread(m_fd, static_cast<char*>(buf) + have, n - have, off_t(have));
        if (got == 0) break;
        if (got < 0) {
            if (errno == EINTR) continue;
            throw RuntimeError(m_path + ": cannot read: " + std::strerror(errno));
        }
        have += size_t(got);
    }
    return have;
}

std::string InputFile::readAll() {
    // At most the size it had when opened: a file that grows meanwhile is read as it was.
    std::string text(size_t(m_size), '\0');
    size_t have = 0;
    while (have < text.size()) {
        size_t n = read(text.data() + have, text.size() - have);
        if (n == 0) break;
        have += n;
    }
    text.resize(have);
    return text;
}

void checkInputFile(const std::string& path, const SourceLoc& from, const std::string& key, const std::string& what,
                    uintmax_t maxBytes) {
    InputFile(path, from, key, what, maxBytes);
}

std::string readInputFile(const std::string& path, const SourceLoc& from, const std::string& key) {
    std::string text;
    if (path == "-") {
        // Explicit stdin: read as it comes, capped, once (validate looks at a document twice:
        // is it a timeline, then load it).
        if (stdinRead) return stdinText;
        char buf[65536];
        for (;;) {
            ssize_t n = ::read(0, buf, sizeof buf);
            if (n < 0) {
                if (errno == EINTR) continue;
                fail(path, from, key, std::string("cannot read stdin: ") + std::strerror(errno));
            }
            if (n == 0) break;
            if (text.size() + size_t(n) > MAX_INPUT_BYTES)
                fail(path, from, key, "is larger than 4 MiB, the limit for a scene or timeline file");
            text.append(buf, size_t(n));
        }
    } else {
        InputFile f(path, from, key, "a scene or timeline file", MAX_INPUT_BYTES);
        text = f.readAll();
    }
    // YAML is text: tab, line feed and carriage return are its only control characters.
    int line = 1;
    for (size_t i = 0; i < text.size(); ++i) {
        auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n') ++line;
        if ((c < 0x20 && c != '\n' && c != '\t' && c != '\r') || c == 0x7f)
            fail(path, from, key, fmt::format("is not a YAML text file (control byte 0x{:02x} on line {})", c, line));
    }
    if (path == "-") {
        stdinRead = true;
        stdinText = text;
    }
    return text;
}

std::string readInputFile(const std::string& path) {
    return readInputFile(path, {path, 0, 0}, "");
}

}  // namespace j4d
