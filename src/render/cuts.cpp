#include "render/cuts.h"

#include <cmath>

namespace j4d {

CutSet makeCutSet(const CutParams& cut) {
    CutSet c;
    for (int k = 0; k < CUT_PLANES; ++k) {
        const CutPlane& p = cut.planes[size_t(k)];
        const double len = glm::length(p.normal);
        if (!(len > 0)) continue;
        c.planes[size_t(c.count++)] = {p.normal / len, p.offset, k};
    }
    c.overlap = cut.remove == CutRemove::Overlap;
    return c;
}

const char* cutName(uint8_t code) {
    static const char* const PLANES[CUT_PLANES] = {"plane1", "plane2", "plane3"};
    if (code == CUT_NONE) return "none";
    if (code == CUT_NEAR) return "near";
    int k = code - cutPlaneCode(0);
    return k >= 0 && k < CUT_PLANES ? PLANES[k] : "?";
}

}  // namespace j4d
