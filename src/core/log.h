#pragma once
// julia4d's logger for what the libraries it calls say (libav, OpenImageIO): hidden by default,
// so that on failure the located error is the only line on stderr; shown with --verbose.

#include <string_view>

namespace j4d {

/// --verbose: library messages go to stderr.
void setVerbose(bool on);
bool verbose();

/// A message from library `lib` ("libav", "OpenImageIO"), written to stderr as it comes (one
/// write, so lines from threads do not interleave) with --verbose; dropped otherwise.
void logLibrary(std::string_view lib, std::string_view text);

}  // namespace j4d
