#include "io/exr_header.h"

#include <cstdint>
#include <fmt/format.h>
#include <vector>

#include "io/image_io.h"

namespace j4d::detail {

namespace {

/// Sequential reads from the file's start, counting what is left.
struct Reader {
    InputFile& file;
    uint64_t left;
    bool ok = true;

    bool bytes(void* out, size_t n) {
        if (!ok || n > left || file.read(out, n) != n) return ok = false;
        left -= n;
        return true;
    }
    bool skip(uint64_t n) {
        char buf[4096];
        while (ok && n > 0) {
            const size_t k = size_t(std::min<uint64_t>(n, sizeof buf));
            bytes(buf, k);
            n -= k;
        }
        return ok;
    }
    bool u32(uint32_t& v) {
        unsigned char b[4];
        if (!bytes(b, 4)) return false;
        v = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
        return true;
    }
    /// A NUL-terminated name of at most `max` characters.
    bool name(std::string& s, size_t max) {
        s.clear();
        for (char c; bytes(&c, 1);) {
            if (c == 0) return true;
            if (s.size() == max) return ok = false;
            s += c;
        }
        return false;
    }
};

/// The bytes OpenEXR 3.1 reads for a value of a known fixed-size type, whatever the attribute's
/// declared size says (TypedAttribute::readValueFrom reads the type's own fields); 0 for the
/// types it reads by the declared size (string, stringvector, floatvector, preview, idmanifest,
/// and unknown types kept opaque) and for chlist, whose list ends with an empty name.
uint32_t fixedValueBytes(const std::string& type) {
    static const std::pair<const char*, uint32_t> FIXED[] = {
        {"box2i", 16}, {"box2f", 16}, {"compression", 1}, {"lineOrder", 1}, {"envmap", 1}, {"deepImageState", 1},
        {"int", 4}, {"float", 4}, {"double", 8}, {"rational", 8}, {"timecode", 8}, {"keycode", 28},
        {"chromaticities", 32}, {"tiledesc", 9}, {"v2i", 8}, {"v2f", 8}, {"v2d", 16}, {"v3i", 12}, {"v3f", 12},
        {"v3d", 24}, {"m33f", 36}, {"m33d", 72}, {"m44f", 64}, {"m44d", 128},
    };
    for (const auto& [name, bytes] : FIXED)
        if (type == name) return bytes;
    return 0;
}

}  // namespace

std::string exrHeaderProblem(InputFile& file) {
    Reader in{file, uint64_t(file.size())};
    uint32_t magic = 0, version = 0;
    if (!in.u32(magic) || magic != EXR_MAGIC) return "not an OpenEXR file (no magic number)";
    if (!in.u32(version)) return "the OpenEXR header ends early";
    const bool multipart = version & 0x1000;
    const size_t maxName = (version & 0x400) ? 255 : 31;
    for (int header = 0;; ++header) {
        int attributes = 0;
        for (std::string name, type;; ++attributes) {
            if (!in.name(name, maxName)) return "the OpenEXR header ends early or has an overlong name";
            if (name.empty()) break;
            uint32_t size = 0;
            if (!in.name(type, maxName) || !in.u32(size)) return fmt::format("the OpenEXR attribute {} ends early", name);
            if (size > in.left)
                return fmt::format("the OpenEXR attribute {} claims {} bytes, {} are left in the file", name, size,
                                   in.left);
            // OpenEXR goes on where its reader of the type stops, not where the declared size
            // ends: where the two differ, its next attribute is not ours, and a size it then reads
            // from the middle of a value is allocated unchecked (a 757-byte file whose chlist
            // claimed 91 bytes led it to a 242 MB attribute: found by fuzz/fuzz_image.cpp).
            if (const uint32_t fixed = fixedValueBytes(type); fixed != 0 && size != fixed)
                return fmt::format("the OpenEXR attribute {} is {} bytes, its type {} is {}", name, size, type, fixed);
            if (type == "chlist") {
                uint64_t used = 0;
                for (std::string channel;;) {
                    if (!in.name(channel, 255)) return fmt::format("the OpenEXR channel list {} ends early", name);
                    used += channel.size() + 1;
                    if (channel.empty()) break;
                    if (!in.skip(16)) return fmt::format("the OpenEXR channel list {} ends early", name);
                    used += 16;
                }
                if (used != size)
                    return fmt::format("the OpenEXR channel list {} is {} bytes, its attribute says {}", name, used, size);
            } else if (type == "preview") {
                uint32_t w = 0, h = 0;
                if (size < 8 || !in.u32(w) || !in.u32(h) || uint64_t(w) * h * 4 != size - 8)
                    return fmt::format("the OpenEXR preview {} does not match its size", name);
                in.skip(size - 8);
            } else if (type == "box2i" && (name == "dataWindow" || name == "displayWindow")) {  // 16 bytes: checked above
                // OpenEXR sizes its line and tile buffers from these windows when it opens the
                // file: a 650-byte file claiming 3866628x769 took 9 s under ASan to be refused
                // after that (found by fuzz/fuzz_image.cpp). The same cap as every image read.
                uint32_t v[4] = {};
                for (auto& x : v)
                    if (!in.u32(x)) return fmt::format("the OpenEXR attribute {} ends early", name);
                const int64_t w = int64_t(int32_t(v[2])) - int32_t(v[0]) + 1, h = int64_t(int32_t(v[3])) - int32_t(v[1]) + 1;
                if (w <= 0 || h <= 0 || w > MAX_READ_PIXELS || h > MAX_READ_PIXELS || w * h > MAX_READ_PIXELS)
                    return fmt::format("the OpenEXR {} is {}x{}, not an image julia4d reads (at most {} pixels)", name,
                                       w, h, MAX_READ_PIXELS);
            } else if (type == "stringvector") {
                for (uint64_t used = 0; used < size;) {
                    uint32_t n = 0;
                    if (size - used < 4 || !in.u32(n) || n > size - used - 4)
                        return fmt::format("the OpenEXR string vector {} does not match its size", name);
                    in.skip(n);
                    used += 4 + uint64_t(n);
                }
            } else {
                in.skip(size);
            }
            if (!in.ok) return fmt::format("the OpenEXR attribute {} ends early", name);
        }
        // A single-part file has one header; a multipart file's list ends with an empty one.
        if (!multipart || attributes == 0) break;
    }
    return "";
}

}  // namespace j4d::detail
