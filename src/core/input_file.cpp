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
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

std::string readInputFile(const std::string& path, const SourceLoc& from, const std::string& key) {
    const bool self = from.file == path && from.line == 0;
    // Messages about a file named in another one say which file; about the input itself, not.
    auto fail = [&](const std::string& what) {
        throw InputError(from, key, self ? what : "\"" + path + "\": " + what);
    };
    auto tooLarge = [&] {
        fail(fmt::format("is larger than {} MiB, the limit for scene and timeline files", MAX_INPUT_BYTES >> 20));
    };
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (self)
            fail(errno == ENOENT ? "cannot open the file"
                                 : std::string("cannot open the file: ") + std::strerror(errno));
        fail(std::string("cannot open: ") + std::strerror(errno));
    }
    if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode))
        fail("is " + kindOf(st.st_mode) + ", not a scene or timeline file");
    if (S_ISREG(st.st_mode) && uintmax_t(st.st_size) > MAX_INPUT_BYTES) tooLarge();

    Fd f;
    f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (f.fd < 0) fail(std::string(self ? "cannot open the file: " : "cannot open: ") + std::strerror(errno));
    // The path may have changed between stat and open: check what was opened.
    if (::fstat(f.fd, &st) != 0 || (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode)))
        fail("is " + kindOf(st.st_mode) + ", not a scene or timeline file");

    std::string text;
    char buf[65536];
    for (;;) {
        ssize_t n = ::read(f.fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail(std::string("cannot read: ") + std::strerror(errno));
        }
        if (n == 0) break;
        if (text.size() + size_t(n) > MAX_INPUT_BYTES) tooLarge();
        text.append(buf, size_t(n));
    }
    // YAML is text: tab, line feed and carriage return are its only control characters.
    int line = 1;
    for (size_t i = 0; i < text.size(); ++i) {
        auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n') ++line;
        if ((c < 0x20 && c != '\n' && c != '\t' && c != '\r') || c == 0x7f)
            fail(fmt::format("is not a YAML text file (control byte 0x{:02x} on line {})", c, line));
    }
    return text;
}

std::string readInputFile(const std::string& path) {
    return readInputFile(path, {path, 0, 0}, "");
}

}  // namespace j4d
