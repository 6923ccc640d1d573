#pragma once
// The one set of frame limits: how many frames a timeline, a selection or a sequence holds, and
// how large a frame number may be. Every command checks against these.

namespace j4d {

/// Frames in one timeline, one --frames/--shard selection or one encoded sequence (first to
/// last): 9 h 15 min at 30 fps. A duration that rounds to more is refused, not rounded down.
inline constexpr int MAX_FRAMES = 1'000'000;
/// The largest frame number a file name or --frames/--start may hold.
inline constexpr int MAX_FRAME_NUMBER = 99'999'999;
/// The highest frame rate of a timeline or an encoded sequence, frames per second.
inline constexpr double MAX_FPS = 1000;

}  // namespace j4d
