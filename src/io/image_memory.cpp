#include "io/image_memory.h"

#include "io/image_module.h"

namespace j4d {

std::vector<unsigned char> encodePng(const Image& img, int compression) {
    return detail::imageModule().encodePng(img, compression);
}

}  // namespace j4d
