// libjulia4d_oiio.so: still images through OpenImageIO, loaded on first use (io/modules.h). The
// contracts are in io/image_io.h and io/image_memory.h; the executable's io/image_io.cpp forwards
// to the table at the end of this file and provides the atomic writes used here.

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

#include "core/error.h"
#include "core/log.h"
#include "io/image_module.h"
#include "io/temp_file.h"

namespace j4d {

namespace {

namespace fs = std::filesystem;

/// OpenImageIO's process-wide options for julia4d, set once (thread-safe) before every read and
/// write here. "threads" = 1: each call converts, compresses and decompresses on the calling
/// thread. julia4d already runs its own threads (a frame is written while the next renders on
/// all cores), the case OpenImageIO's documentation gives for 1; and OpenImageIO's pool
/// synchronises inside Debian's uninstrumented libOpenImageIO_Util, so its hand-offs read as data
/// races under ThreadSanitizer (seen: the TIFF reader asking whether it runs in the pool, against
/// a worker registering itself). Per-object threads(1) is not enough: the TIFF plugin consults
/// the pool whatever ImageInput::threads() says.
void setupImageLibrary() {
    static const bool done = [] { return OIIO::attribute("threads", 1); }();
    (void)done;
}

/// The first line of an OpenImageIO error, for julia4d's one-line message; the whole text goes
/// to julia4d's logger (core/log.h: shown with --verbose).
std::string firstLine(std::string s) {
    logLibrary("OpenImageIO", s.empty() || s.back() == '\n' ? s : s + "\n");
    if (auto n = s.find('\n'); n != std::string::npos) s.resize(n);
    return s;
}

std::string lowerExt(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

/// The EXR layout: R G B A Z, then the image's extra channels (the compositing passes) under
/// their names, interleaved per pixel into `floats`.
OIIO::ImageSpec exrChannels(const Image& img, std::vector<float>& floats) {
    using namespace OIIO;
    const size_t extra = img.auxChannels(), channels = 5 + extra, n = size_t(img.width) * img.height;
    ImageSpec spec(img.width, img.height, int(channels), TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A", "Z"};
    for (const auto& name : img.auxNames) spec.channelnames.push_back(name);
    spec.alpha_channel = 3;
    spec.z_channel = 4;
    spec.attribute("compression", "zip");
    floats.resize(n * channels);
    for (size_t i = 0; i < n; ++i) {
        float* px = &floats[i * channels];
        std::copy_n(&img.rgba[i * 4], 4, px);
        px[4] = img.depth[i];
        if (extra) std::copy_n(img.aux.data() + i * extra, extra, px + 5);  // no passes: aux is empty
    }
    return spec;
}

void writeImage(const Image& img, const std::string& path) {
    using namespace OIIO;
    // "-" is stdout, as PNG.
    const std::string named = path == "-" ? std::string("stdout.png") : path;
    std::string ext = lowerExt(named);
    if (!isImagePath(named)) throw RuntimeError(path + ": unknown image extension (use .png, .tif, .exr or .jpg)");
    setupImageLibrary();
    auto out = ImageOutput::create(named);
    if (!out) throw RuntimeError(path + ": OpenImageIO has no writer for this format: " + geterror());

    ImageSpec spec;
    thread_local std::vector<unsigned char> bytes;  // kept: frame loops write one after another
    std::vector<uint16_t> words;
    std::vector<float> floats;
    const void* data = nullptr;
    size_t n = size_t(img.width) * img.height;
    if (ext == ".exr") {
        spec = exrChannels(img, floats);
        data = floats.data();
    } else if (ext == ".tif" || ext == ".tiff") {
        spec = ImageSpec(img.width, img.height, 3, TypeDesc::UINT16);
        spec.attribute("oiio:ColorSpace", "sRGB");
        spec.attribute("compression", "zip");
        words.resize(n * 3);
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) {
                float v = std::clamp(img.rgba[i * 4 + c], 0.0f, 1.0f);
                float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
                words[i * 3 + c] = uint16_t(std::lround(s * 65535.0f));
            }
        data = words.data();
    } else {
        // JPEG here (the executable writes PNG itself, io/png_write.h).
        spec = ImageSpec(img.width, img.height, 3, TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        toSrgb8(img, bytes);
        data = bytes.data();
    }
    spec.attribute("Software", "julia4d " JULIA4D_VERSION);
    // Unless given a date, OpenImageIO stamps EXR (capDate) and TIFF (DateTime) files with the
    // time of writing: an empty one keeps a frame's file the same bytes from run to run.
    spec.attribute("DateTime", "");
    // Encode into memory, then write the bytes with every call checked: OpenImageIO's PNG and
    // JPEG writers do not report a full disk, and would leave a truncated file behind.
    std::vector<unsigned char> encoded;
    Filesystem::IOVecOutput proxy(encoded);
    // (OpenImageIO 2.4's TIFF writer produces a broken file through a memory proxy: libtiff
    // reports its own write errors, so TIFF goes to the temporary directly.)
    bool inMemory = ext != ".tif" && ext != ".tiff" && out->supports("ioproxy") && out->set_ioproxy(&proxy);
    if (inMemory) {
        bool ok = out->open(named, spec) && out->write_image(spec.format, data) && out->close();
        if (!ok) throw RuntimeError(path + ": cannot encode the image: " + out->geterror());
        writeFileAtomic(path, encoded.data(), encoded.size());
        return;
    }
    // No in-memory writer for this format: write the temporary directly, then check the file.
    OutputTarget target = outputTarget(path);
    if (target.inPlace) throw RuntimeError(path + ": this format can only be written to a regular file");
    std::error_code dirError;
    if (auto parent = fs::path(path).parent_path(); !parent.empty() && !fs::exists(parent))
        fs::create_directories(parent, dirError);
    if (dirError) throw RuntimeError(path + ": cannot create its folder: " + dirError.message());
    std::string tmp = tempSibling(target.path);
    ScopedTemporary registered(tmp);
    bool ok = out->open(tmp, spec) && out->write_image(spec.format, data) && out->close();
    if (!ok) {
        std::string err = out->geterror();
        ::unlink(tmp.c_str());
        throw RuntimeError(path + ": cannot write the image: " + err);
    }
    commitTemporary(tmp, target.path);
}

std::unique_ptr<OIIO::ImageInput> openImage(const std::string& path) {
    setupImageLibrary();
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw BadFileContent(path, "cannot read the image: " + firstLine(OIIO::geterror()));
    const OIIO::ImageSpec& spec = in->spec();
    // Our own EXRs carry RGBAZ plus the compositing passes (22 channels and growing), so the
    // channel cap is generous; the total stays within MAX_READ_PIXELS x 16 floats.
    const long long pixels = (long long)spec.width * spec.height;
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || pixels > MAX_READ_PIXELS ||
        spec.nchannels > 64 || pixels * spec.nchannels > MAX_READ_PIXELS * 16)
        throw BadFileContent(path, fmt::format("{}x{} with {} channels is not an image julia4d reads (at most {} "
                                               "pixels, 64 channels)",
                                               spec.width, spec.height, spec.nchannels, MAX_READ_PIXELS));
    return in;
}

LoadedImage readPixels(OIIO::ImageInput& in, const std::string& path) {
    const OIIO::ImageSpec& spec = in.spec();
    LoadedImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.names = spec.channelnames;
    img.pixels.resize(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
        throw BadFileContent(path, "cannot read the image: " + firstLine(in.geterror()));
    // Some readers only warn about a damaged file; any pending error counts.
    if (in.has_error()) throw BadFileContent(path, "cannot read the image: " + firstLine(in.geterror()));
    return img;
}

LoadedImage readImage(const std::string& path) {
    auto in = openImage(path);
    return readPixels(*in, path);
}

std::string checkImage(const std::string& path, int width, int height) {
    try {
        auto in = openImage(path);
        if (in->spec().width != width || in->spec().height != height)
            return frameSizeProblem(in->spec().width, in->spec().height, width, height);
        readPixels(*in, path);
        return "";
    } catch (const BadFileContent& e) {
        return e.reason();
    }
}

std::vector<uint8_t> loadRgb8(const std::string& path, int& w, int& h, int expectW, int expectH) {
    auto in = openImage(path);
    w = in->spec().width;
    h = in->spec().height;
    if (expectW > 0 && (w != expectW || h != expectH))
        throw BadFileContent(path, frameSizeProblem(w, h, expectW, expectH));
    LoadedImage li = readPixels(*in, path);
    bool linear = lowerExt(path) == ".exr";
    Image img(linear ? w : 0, linear ? h : 0);
    std::vector<uint8_t> rgb(linear ? 0 : size_t(w) * h * 3);
    for (size_t i = 0; i < size_t(w) * h; ++i)
        for (int c = 0; c < 3; ++c) {
            float v = li.pixels[i * li.channels + size_t(std::min(c, li.channels - 1))];
            if (linear)
                img.rgba[i * 4 + c] = v;
            else
                rgb[i * 3 + c] = uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
        }
    return linear ? toSrgb8(img) : rgb;
}

const detail::ImageModule TABLE = {
    {MODULE_ABI, JULIA4D_VERSION}, writeImage, readImage, checkImage, loadRgb8,
};

}  // namespace

}  // namespace j4d

extern "C" __attribute__((visibility("default"))) const j4d::ModuleHeader* julia4d_image_module() {
    return &j4d::TABLE.header;
}
