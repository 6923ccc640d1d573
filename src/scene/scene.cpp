#include "scene/scene.h"

#include "core/check.h"

namespace j4d {

namespace {
// The tables hold literals, so data() is a NUL-terminated C string.
template <class E, size_t N>
const char* nameOf(const std::array<std::string_view, N>& names, E e) {
    J4D_CHECK(size_t(e) < N);
    return names[size_t(e)].data();
}
}  // namespace

const char* toString(Algebra a) {
    return nameOf(ALGEBRA_NAMES, a);
}
const char* toString(Method m) {
    return nameOf(METHOD_NAMES, m);
}
const char* toString(Normals n) {
    return nameOf(NORMALS_NAMES, n);
}
const char* toString(Filter f) {
    return nameOf(FILTER_NAMES, f);
}
const char* toString(Preset p) {
    return nameOf(PRESET_NAMES, p);
}

const ShadingParams& shadingPreset(Preset p) {
    // Studio: a warm key light with soft shadows from the upper left, a cool fill from the right,
    // a sky/ground hemisphere, ambient occlusion, metallic gold coloured by an orbit trap, a dark
    // blue gradient behind and a filmic curve (the member initialisers of ShadingParams).
    static const ShadingParams studio;
    // Paper: the look the paper's figures were made with, and julia4d's output before the
    // presets, bit for bit.
    static const ShadingParams paper = [] {
        ShadingParams s;
        s.preset = Preset::Paper;
        s.normals = Normals::ZBuffer4;  // eqs. 7-9
        s.coloring = Coloring::Flat;
        s.palette = {{0.05, 0.18, 0.42}, {0.85, 0.55, 0.3}, {0.97, 0.9, 0.72}, 0, 1};
        s.background = {{0, 0, 0}, {0, 0, 0}};
        s.light = {{-1, 1, 1, 0}, {1, 1, 1}, 1, Toggle::On};
        s.fill = {{1, 0.3, 1, 0}, {1, 1, 1}, 0, Toggle::Off};
        s.sky = s.ground = {1, 1, 1};
        s.ambient = 0.1;
        s.specular = 0.5;
        s.shininess = 32;
        s.metallic = 0;
        s.shadows = Shadows::None;
        s.ao = 0;
        s.fog = {0, 0, {0.5, 0.5, 0.55}};
        s.tone = Tone::None;
        return s;
    }();
    return p == Preset::Paper ? paper : studio;
}

void ShadingParams::applyPreset(Preset p) {
    *this = shadingPreset(p);
}

}  // namespace j4d
