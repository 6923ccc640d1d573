#include "io/image_io.h"

#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/error.h"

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

std::string tempSibling(const std::string& path) {
    fs::path p(path);
    std::string name = "." + p.stem().string() + ".tmp-" + std::to_string(::getpid()) + p.extension().string();
    return (p.parent_path() / name).string();
}

static void commit(const std::string& tmp, const std::string& path) {
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw RuntimeError("cannot rename the finished file to " + path + ": " + ec.message());
    }
}

/// The EXR layout: R G B A Z, then the image's extra channels (the compositing passes) under
/// their names, interleaved per pixel into `floats`.
static OIIO::ImageSpec exrChannels(const Image& img, std::vector<float>& floats) {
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
        std::copy_n(&img.aux[i * extra], extra, px + 5);
    }
    return spec;
}

void writeImage(const Image& img, const std::string& path) {
    using namespace OIIO;
    std::string ext = lowerExt(path);
    if (!isImagePath(path)) throw RuntimeError(path + ": unknown image extension (use .png, .tif, .exr or .jpg)");
    std::error_code dirError;
    if (auto parent = fs::path(path).parent_path(); !parent.empty() && !fs::exists(parent))
        fs::create_directories(parent, dirError);
    if (dirError) throw RuntimeError(path + ": cannot create its folder: " + dirError.message());
    std::string tmp = tempSibling(path);
    auto out = ImageOutput::create(path);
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
        spec = ImageSpec(img.width, img.height, 3, TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        // zlib level 6 (the default) takes about twice as long as level 3 for 15% smaller files;
        // frames come as fast as they render, so the cheaper level keeps the writer ahead.
        spec.attribute("png:compressionLevel", 3);
        toSrgb8(img, bytes);
        data = bytes.data();
    }
    spec.attribute("Software", "julia4d " JULIA4D_VERSION);
    bool ok = out->open(tmp, spec) && out->write_image(spec.format, data) && out->close();
    if (!ok) {
        std::string err = out->geterror();
        std::error_code ec;
        fs::remove(tmp, ec);
        throw RuntimeError(path + ": cannot write the image: " + err);
    }
    commit(tmp, path);
}

LoadedImage readImage(const std::string& path) {
    using namespace OIIO;
    auto in = ImageInput::open(path);
    if (!in) throw RuntimeError(path + ": cannot read the image: " + geterror());
    const ImageSpec& spec = in->spec();
    LoadedImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.names = spec.channelnames;
    img.pixels.resize(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, TypeDesc::FLOAT, img.pixels.data()))
        throw RuntimeError(path + ": cannot read the image: " + in->geterror());
    return img;
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
    std::string tmp = tempSibling(path);
    {
        std::ofstream out(tmp, std::ios::binary);
        out << contents;
        if (!out.flush()) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw RuntimeError("cannot write " + path);
        }
    }
    commit(tmp, path);
}

}  // namespace j4d
