// A check of an OpenEXR file's headers against the file's own size, before OpenEXR reads them.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/input_file.h"

namespace j4d::detail {

/// An OpenEXR file's first four bytes, as a little-endian number.
inline constexpr uint32_t EXR_MAGIC = 20000630u;

/// Whether `head` (n bytes of a file's start) opens with EXR_MAGIC.
inline bool isExrMagic(const unsigned char* head, size_t n) {
    return n >= 4 && (uint32_t(head[0]) | uint32_t(head[1]) << 8 | uint32_t(head[2]) << 16 | uint32_t(head[3]) << 24) == EXR_MAGIC;
}

/// Empty when every attribute of every header of `file` (read from its start) fits in what is
/// left of the file, and the counts OpenEXR allocates from inside an attribute (a preview's width
/// x height, a string vector's lengths) fit in that attribute, and its data and display windows
/// within MAX_READ_PIXELS (OpenEXR sizes its buffers from them); otherwise what is wrong, in a few
/// words. OpenEXR 3.1 allocates an attribute's declared size before it reads the bytes, so a
/// 341-byte file that claims a 2 GB string took 2 GB (found by fuzz/fuzz_image.cpp).
std::string exrHeaderProblem(InputFile& file);

}  // namespace j4d::detail
