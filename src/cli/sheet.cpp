// julia4d sheet: a contact sheet of thumbnails at evenly spaced frames.

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/frame_sequence.h"
#include "io/image_io.h"
#include "io/video.h"
#include "pipeline/animation.h"
#include "render/renderer.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// A 3x5 bitmap of the digits, one row per 3-bit number, for frame labels on the contact sheet.
const uint8_t DIGITS[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
                               {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};

/// Draws `text` at (x0, y0) on a darkened box, clipped to the rectangle [cx0, cx1) x [cy0, cy1)
/// (the thumbnail it labels, itself inside the sheet): no pixel outside it is touched, whatever
/// the label's size.
void drawLabel(Image& img, int x0, int y0, const std::string& text, int scale, int cx0, int cy0, int cx1, int cy1) {
    cx0 = std::max(cx0, 0);
    cy0 = std::max(cy0, 0);
    cx1 = std::min(cx1, img.width);
    cy1 = std::min(cy1, img.height);
    auto inside = [&](int x, int y) { return x >= cx0 && x < cx1 && y >= cy0 && y < cy1; };
    int w = int(text.size()) * 4 * scale + scale, h = 7 * scale;
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x)
            if (inside(x, y)) {
                float* p = img.pixel(x, y);
                for (int c = 0; c < 3; ++c) p[c] *= 0.25f;
            }
    for (size_t i = 0; i < text.size(); ++i) {
        int d = text[i] - '0';
        if (d < 0 || d > 9) continue;
        for (int row = 0; row < 5; ++row)
            for (int col = 0; col < 3; ++col)
                if (DIGITS[d][row] & (4 >> col))
                    for (int sy = 0; sy < scale; ++sy)
                        for (int sx = 0; sx < scale; ++sx) {
                            int x = x0 + scale + int(i) * 4 * scale + col * scale + sx,
                                y = y0 + scale + row * scale + sy;
                            if (inside(x, y)) {
                                float* p = img.pixel(x, y);
                                p[0] = p[1] = p[2] = 1.0f;
                            }
                        }
    }
}

}  // namespace

int sheetCommand(const SheetArgs& a) {
    // The flags' ranges are checked by the parser (main.cpp); the sheet's size here.
    if (!isImagePath(a.output) && a.output != "-")
        throw InputError(CMDLINE, "--output",
                         "unknown image extension in \"" + a.output + "\" (or - for a PNG on stdout)");
    checkOutputPath(a.output, "--output");
    requireImageWriter(a.output);
    Timeline tl = loadWithSets(a.timeline, {});
    std::vector<NamedPath> paths = timelineInputs(tl, "timeline");
    paths.push_back({"--output", a.output, NamedPath::Output});
    checkDistinctPaths(paths);
    int count = std::min(a.count, tl.frameCount);
    const Scene& base = tl.base.scene;
    int tw = a.thumbWidth;
    long long th = std::max(8LL, std::llround(double(tw) * base.image.height / base.image.width));
    int cols = std::min(a.columns, count), rows = (count + cols - 1) / cols, gap = 4;
    long long sheetW = (long long)cols * tw + (cols + 1) * gap, sheetH = (long long)rows * th + (rows + 1) * gap;
    if (th > 16384 || sheetW * sheetH > 100'000'000)
        throw InputError(
            CMDLINE, "--thumb-width",
            fmt::format("a {}x{} sheet is more than 100 megapixels: fewer or smaller thumbnails", sheetW, sheetH));
    Image sheet(static_cast<int>(sheetW), static_cast<int>(sheetH));
    for (size_t i = 0; i < sheet.depth.size(); ++i)
        for (int c = 0; c < 3; ++c) sheet.rgba[i * 4 + c] = 0.18f;
    ProgressReporter progress(count, "sheet", false);
    for (int i = 0; i < count; ++i) {
        int frame = count == 1 ? 0 : int(std::lround(double(i) * (tl.frameCount - 1) / (count - 1)));
        Scene s = tl.frameScene(frame);
        s.march.zResolution = std::max(64, s.march.zResolution / 4);
        s.image = {tw, int(th)};
        RenderOptions opt;
        opt.threads = a.threads;
        opt.cancel = &g_interrupted;
        auto t = Clock::now();
        Image thumb = render(s, opt);
        int ox = gap + (i % cols) * (tw + gap), oy = gap + (i / cols) * (th + gap);
        // The thumbnail is the size asked for (s.image); the copy is clipped to both images anyway.
        const int cw = std::min(thumb.width, tw), ch = std::min<long long>(thumb.height, th);
        for (int y = 0; y < ch; ++y)
            for (int x = 0; x < cw; ++x) std::copy_n(thumb.pixel(x, y), 4, sheet.pixel(ox + x, oy + y));
        // The label sits at the thumbnail's bottom left; on a thumbnail shorter than the label,
        // at its top, cut at its bottom edge.
        const int scale = std::max(2, tw / 120), labelY = int(std::max<long long>(oy, oy + th - 7 * scale));
        drawLabel(sheet, ox, labelY, std::to_string(frame), scale, ox, oy, ox + tw, int(oy + th));
        progress.frameDone(frame, std::chrono::duration<double>(Clock::now() - t).count());
    }
    writeImage(sheet, a.output);
    progress.done();
    return 0;
}

}  // namespace j4d::cli
