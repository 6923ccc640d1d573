#include "io/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/input_file.h"
#include "io/exr_header.h"
#include "io/image_module.h"
#include "io/image_memory.h"
#include "io/png_read.h"
#include "io/png_write.h"
#include "io/temp_file.h"

namespace j4d {

namespace fs = std::filesystem;

static std::string lowerExt(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

bool isImagePath(const std::string& path) {
    std::string e = lowerExt(path);
    return e == ".png" || e == ".tif" || e == ".tiff" || e == ".exr" || e == ".jpg" || e == ".jpeg";
}

// What libjulia4d_oiio.so calls back in the executable (`nm -D --undefined-only`) beyond this
// file. Naming them here links them into every executable that can load the module.
[[gnu::used]] static const void* const IMAGE_MODULE_CALLBACKS[] = {
    reinterpret_cast<const void*>(&tempSibling),  // and ScopedTemporary, in the same file
    reinterpret_cast<const void*>(&commitTemporary),
    reinterpret_cast<const void*>(&allocateHuge),  // core/huge_pages.cpp
    reinterpret_cast<const void*>(static_cast<void (*)(const Image&, std::vector<unsigned char>&, bool)>(&toSrgb8)),
};

// The pixels themselves go through OpenImageIO in libjulia4d_oiio.so (io/image_oiio.cpp).
const detail::ImageModule& detail::imageModule() {
    static const auto& table =
        reinterpret_cast<const ImageModule&>(loadModule(IMAGE_MODULE_FILE, IMAGE_MODULE_ENTRY, "reading and writing images"));
    return table;
}

void requireImageModule() {
    detail::imageModule();
}

static bool pngInProcess(const std::string& path) {
    return path == "-" || lowerExt(path) == ".png";
}

void requireImageWriter(const std::string& path) {
    if (!pngInProcess(path)) requireImageModule();
}

void writeImage(const Image& img, const std::string& path) {
    if (!pngInProcess(path)) return detail::imageModule().writeImage(img, path);
    // Frames come as fast as they render: the cheap compression keeps the writer ahead.
    // On huge pages: the encoded frame is written once and freed.
    detail::HugeBytes png;
    detail::encodePngRgb8(png, img.width, img.height, PngCompression::file(),
                          [&img](int y, uint8_t* out) { toSrgb8Row(img, y, out); });
    writeFileAtomic(path, png.data(), png.size());
}

namespace {
/// The path checked the way every input is opened, so a FIFO or a device is refused instead of
/// waited on; then a PNG is read here (io/png_read.h), anything else by OpenImageIO, which opens
/// the checked path itself (it picks its reader by the name).
InputFile openImageFile(const std::string& path) {
    return InputFile(path, {path, 0, 0}, "", "an image file", MAX_IMAGE_FILE_BYTES);
}

/// What a file's first bytes say it is, whatever its name: OpenImageIO falls back to reading a
/// file by its content when the name's reader refuses it, so a PNG or an EXR under another
/// name meets the same libraries (fuzz_image found a PNG named .jpg whose 1.9 GB chunk libpng
/// allocated).
enum class Content { Png, Exr, Other };
Content contentOf(InputFile& file) {
    unsigned char head[8] = {};
    const size_t n = file.peek(head, sizeof head);
    if (detail::isPngSignature(head, n)) return Content::Png;
    if (detail::isExrMagic(head, n)) return Content::Exr;
    return Content::Other;
}

/// What is wrong with an EXR's header (io/exr_header.h), or a PNG's chunk lengths
/// (io/png_read.h), before OpenImageIO's OpenEXR or libpng reads them; empty for
/// a sound header and for other formats.
std::string headerProblem(InputFile& file, Content content) {
    std::string problem;
    if (content == Content::Exr) problem = detail::exrHeaderProblem(file);
    if (content == Content::Png && file.size() <= uintmax_t(MAX_READ_PIXELS) * 8)
        if (const char* why = detail::pngChunkProblem(file.readAll())) problem = why;
    return problem;
}

/// A frame file taken as far as OpenImageIO: an 8-bit PNG decoded here (`png`, its chunks
/// checked as it is decoded), else what is wrong with the file's header (`problem`; empty when OpenImageIO may read it, a 16-bit PNG among them).
struct FrameFile {
    std::optional<detail::PngRgb8> png;
    std::string problem;
};
FrameFile openFrame(InputFile& file, int expectW, int expectH) {
    const Content content = contentOf(file);
    if (content != Content::Png) return {std::nullopt, headerProblem(file, content)};
    if (file.size() > uintmax_t(MAX_READ_PIXELS) * 8) return {};
    detail::PngRgb8 png = detail::decodePngRgb8(file.readAll(), expectW, expectH);
    if (!png.decoded) return {};
    return {std::move(png), ""};
}
}  // namespace

LoadedImage readImage(const std::string& path) {
    InputFile file = openImageFile(path);
    if (std::string problem = headerProblem(file, contentOf(file)); !problem.empty())
        throw BadFileContent(path, problem);
    return detail::imageModule().readImage(path);
}

std::string checkImage(const std::string& path, int width, int height) {
    InputFile file = openImageFile(path);
    FrameFile frame = openFrame(file, width, height);
    if (frame.png) return frame.png->error;
    if (!frame.problem.empty()) return frame.problem;
    return detail::imageModule().checkImage(path, width, height);
}

std::vector<uint8_t> loadRgb8(const std::string& path, int& width, int& height, int expectW, int expectH) {
    InputFile file = openImageFile(path);
    FrameFile frame = openFrame(file, expectW, expectH);
    if (auto& png = frame.png) {
        if (!png->error.empty()) {
            if (png->width > 0 && expectW > 0 && (png->width != expectW || png->height != expectH))
                throw BadFileContent(path, png->error);  // frameSizeProblem's
            throw BadFileContent(path, "cannot read the image: " + png->error);
        }
        width = png->width;
        height = png->height;
        return std::move(png->rgb);
    }
    if (!frame.problem.empty()) throw BadFileContent(path, frame.problem);
    return detail::imageModule().loadRgb8(path, width, height, expectW, expectH);
}

OutputTarget outputTarget(const std::string& path) {
    OutputTarget t;
    t.path = path;
    if (path == "-") {
        t.inPlace = t.isStdout = true;
        return t;
    }
    // Descriptors by name: written through the descriptor itself, at its position (opening
    // /proc/self/fd/1 anew would start at offset 0 of a redirected file).
    for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"})
        if (path.rfind(prefix, 0) == 0) {
            std::string num = path.substr(std::strlen(prefix));
            if (!num.empty() && num.size() < 6 && num.find_first_not_of("0123456789") == std::string::npos)
                t.fd = std::stoi(num);
        }
    if (path == "/dev/stdout") t.fd = 1;
    if (path == "/dev/stderr") t.fd = 2;
    if (t.fd >= 0) {
        t.inPlace = true;
        return t;
    }
    struct stat st;
    if (::lstat(path.c_str(), &st) != 0) return t;  // a new file
    if (S_ISREG(st.st_mode)) return t;
    if (S_ISLNK(st.st_mode)) {
        // A link to a plain file is replaced through the link, atomically; a link to anything
        // else (/dev/stdout -> /proc/self/fd/1 -> a pipe or a terminal) is written in place.
        std::error_code ec;
        // A chain through /proc or /dev (magic links to descriptors) is never replaced.
        fs::path step = path;
        for (int i = 0; i < 40 && fs::is_symlink(step, ec); ++i) {
            fs::path next = fs::read_symlink(step, ec);
            if (ec) break;
            step = next.is_absolute() ? next : step.parent_path() / next;
            std::string s = step.lexically_normal().string();
            if (s.rfind("/proc/", 0) == 0 || s.rfind("/dev/", 0) == 0)
                ec = std::make_error_code(std::errc::not_supported);
            if (ec) break;
        }
        fs::path target = ec ? fs::path() : fs::canonical(path, ec);
        struct stat ts;
        if (!ec && target.string().rfind("/proc/", 0) != 0 && target.string().rfind("/dev/", 0) != 0 &&
            ::stat(target.c_str(), &ts) == 0 && S_ISREG(ts.st_mode)) {
            t.path = target.string();
            return t;
        }
    }
    if (S_ISDIR(st.st_mode)) throw RuntimeError(path + ": is a folder");
    t.inPlace = true;
    return t;
}

namespace {

void writeAll(int fd, const void* data, size_t size, const std::string& what) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        ssize_t n = ::write(fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw RuntimeError("cannot write " + what + ": " + std::strerror(n < 0 ? errno : EIO));
        p += n;
        size -= size_t(n);
    }
}

}  // namespace

void syncFile(const std::string& file, const std::string& what) {
    int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0 || ::close(fd) != 0) {
        int err = errno;
        if (fd >= 0) ::close(fd);
        ::unlink(file.c_str());
        throw RuntimeError("cannot write " + what + ": " + std::strerror(err));
    }
}

void writeFileAtomic(const std::string& path, const void* data, size_t size) {
    OutputTarget target = outputTarget(path);
    if (target.isStdout || target.fd >= 0) {
        int fd = target.isStdout ? 1 : target.fd;
        writeAll(fd, data, size, target.isStdout ? std::string("to stdout") : path);
        return;
    }
    if (target.inPlace) {
        // A device or a fifo: written as it is, never replaced.
        int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
        if (fd < 0) throw RuntimeError("cannot open " + path + ": " + std::strerror(errno));
        try {
            writeAll(fd, data, size, path);
        } catch (...) {
            ::close(fd);
            throw;
        }
        if (::close(fd) != 0) throw RuntimeError("cannot write " + path + ": " + std::strerror(errno));
        return;
    }
    std::error_code dirError;
    if (auto parent = fs::path(target.path).parent_path(); !parent.empty() && !fs::exists(parent))
        fs::create_directories(parent, dirError);
    if (dirError) throw RuntimeError(path + ": cannot create its folder: " + dirError.message());
    std::string tmp = tempSibling(target.path);
    ScopedTemporary registered(tmp);
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) throw RuntimeError("cannot create " + tmp + ": " + std::strerror(errno));
    try {
        // Each write and the close are checked; no fsync per frame (it doubled the writer's time
        // on ext4): a full disk shows at write() on local file systems and at close() on NFS,
        // and a file a power cut left empty is caught by --resume, which decodes every frame.
        writeAll(fd, data, size, path);
    } catch (...) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw;
    }
    if (::close(fd) != 0) {
        int err = errno;
        ::unlink(tmp.c_str());
        throw RuntimeError("cannot write " + path + ": " + std::strerror(err));
    }
    commitTemporary(tmp, target.path);
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
    writeFileAtomic(path, contents.data(), contents.size());
}

}  // namespace j4d
