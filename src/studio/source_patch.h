#pragma once
// Saving that keeps the user's file: the timeline's text is patched where the studio changed
// something and kept byte for byte elsewhere (comments, order, layout, formula and audio
// tracks). yaml-cpp drops comments when it writes, so edits are made on the text at the line
// and column yaml-cpp gives for each node.

#include <filesystem>
#include <string>

namespace j4d::studio {

struct EditTimeline;

/// e.source with e's edits written in: a track marked edited is written afresh in its place (its
/// key as spelled in the file kept), a track no longer in e is removed, a new one is appended to
/// `tracks:` (created at the end when the file has none), and fps / frames (replacing a
/// `duration:`) are patched when e.lengthEdited. A `tracks:` written in flow style is written
/// afresh in block style.
std::string patchSource(const EditTimeline& e);

/// `text` with its top-level `scene:` and `audio:` file names rewritten for a file in `toDir`
/// (they are relative to the timeline's folder), so a save elsewhere still finds them.
std::string relocateReferences(const std::string& text, const std::filesystem::path& fromDir,
                               const std::filesystem::path& toDir);

}  // namespace j4d::studio
