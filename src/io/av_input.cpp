// libjulia4d_av.so: opening a file for libavformat through julia4d's one way of opening inputs
// (core/input_file.h), with an AVIOContext over the checked descriptor, so that libav never
// opens a path itself: a FIFO or a device is refused before it could block a read.
#include <cerrno>
#include <unistd.h>

#include "core/input_file.h"
#include "io/av_raii.h"

namespace j4d::detail {

namespace {

int readPacket(void* opaque, uint8_t* buf, int size) {
    auto* file = static_cast<InputFile*>(opaque);
    for (;;) {
        ssize_t n = ::read(file->fd(), buf, size_t(size));
        if (n > 0) return int(n);
        if (n == 0) return AVERROR_EOF;
        if (errno != EINTR) return AVERROR(errno);
    }
}

int64_t seekFile(void* opaque, int64_t offset, int whence) {
    auto* file = static_cast<InputFile*>(opaque);
    if (whence & AVSEEK_SIZE) return int64_t(file->size());
    off_t r = ::lseek(file->fd(), off_t(offset), whence & ~AVSEEK_FORCE);
    return r < 0 ? AVERROR(errno) : int64_t(r);
}

}  // namespace

void AvInputDeleter::operator()(AVFormatContext* f) const {
    AVIOContext* io = f && (f->flags & AVFMT_FLAG_CUSTOM_IO) ? f->pb : nullptr;
    avformat_close_input(&f);
    freeFileIo(io);
}

void freeFileIo(AVIOContext* io) {
    if (!io) return;
    delete static_cast<InputFile*>(io->opaque);
    av_freep(&io->buffer);
    avio_context_free(&io);
}

AvInputPtr openAvInput(const std::string& path, const std::string& what, uintmax_t maxBytes, int& err) {
    err = 0;
    auto file = std::make_unique<InputFile>(path, what, maxBytes);  // throws InputError
    constexpr int BUFFER = 1 << 16;
    auto* buffer = static_cast<uint8_t*>(av_malloc(BUFFER));
    if (!buffer) throw std::bad_alloc();
    AVIOContext* io = avio_alloc_context(buffer, BUFFER, 0, file.get(), readPacket, nullptr, seekFile);
    if (!io) {
        av_free(buffer);
        throw std::bad_alloc();
    }
    file.release();  // io owns it now (freeFileIo)
    AVFormatContext* raw = avformat_alloc_context();
    if (!raw) {
        freeFileIo(io);
        throw std::bad_alloc();
    }
    raw->pb = io;
    raw->flags |= AVFMT_FLAG_CUSTOM_IO;
    // The name only guides the format probe (by its extension); nothing is opened by it.
    err = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
    if (err < 0) {  // raw is freed by avformat_open_input, the custom io is not
        freeFileIo(io);
        return nullptr;
    }
    return AvInputPtr(raw);
}

}  // namespace j4d::detail
