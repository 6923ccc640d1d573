// A check of an OpenEXR file's headers against the file's own size, before OpenEXR reads them.
#pragma once
#include <string>

#include "core/input_file.h"

namespace j4d::detail {

/// Empty when every attribute of every header of `file` (read from its start) fits in what is
/// left of the file, and the counts OpenEXR allocates from inside an attribute (a preview's width
/// x height, a string vector's lengths) fit in that attribute, and its data and display windows
/// within MAX_READ_PIXELS (OpenEXR sizes its buffers from them); otherwise what is wrong, in a few
/// words. OpenEXR 3.1 allocates an attribute's declared size before it reads the bytes, so a
/// 341-byte file that claims a 2 GB string took 2 GB (found by fuzz/fuzz_image.cpp).
std::string exrHeaderProblem(InputFile& file);

}  // namespace j4d::detail
