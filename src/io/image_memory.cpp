#include "io/image_memory.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "core/error.h"
#include "io/image_io.h"

namespace j4d {

std::vector<unsigned char> encodePng(const Image& img, int compression) {
    using namespace OIIO;
    std::vector<unsigned char> png;
    setupImageLibrary();
    Filesystem::IOVecOutput proxy(png);
    auto out = ImageOutput::create("png");
    if (!out) throw RuntimeError("OpenImageIO has no PNG writer: " + geterror());
    ImageSpec spec(img.width, img.height, 3, TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("png:compressionLevel", compression);
    thread_local std::vector<unsigned char> bytes;
    toSrgb8(img, bytes);
    bool ok = out->set_ioproxy(&proxy) && out->open("memory.png", spec) &&
              out->write_image(TypeDesc::UINT8, bytes.data()) && out->close();
    if (!ok) throw RuntimeError("cannot encode a PNG in memory: " + out->geterror());
    return png;
}

}  // namespace j4d
