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

void ShadingParams::applyPreset(Preset p) {
    *this = ShadingParams(NoPreset{});
    preset = p;
    if (p == Preset::Paper) {
        // Lambert + Phong with one white light on black (paper section 5.2): the look the
        // paper's figures were made with, and julia4d's output before the presets, bit for bit.
        normals = Normals::ZBuffer4;  // eqs. 7-9
        color = {0.85, 0.55, 0.3};
        coloring = Coloring::Flat;
        background = {{0, 0, 0}, {0, 0, 0}};
        light = {{-1, 1, 1, 0}, {1, 1, 1}, 1, Toggle::On};
        fill = {{1, 0.3, 1, 0}, {1, 1, 1}, 0, Toggle::Off};
        sky = ground = {1, 1, 1};
        ambient = 0.1;
        specular = 0.5;
        shininess = 32;
        specularColor = {1, 1, 1};
        metallic = 0;
        shadows = Shadows::None;
        ao = 0;
        fog = {0, 0, {0.5, 0.5, 0.55}};
        exposure = 0;
        tone = Tone::None;
        return;
    }
    // Studio: a warm key light with soft shadows from the upper left, a cool fill from the
    // right, a sky/ground hemisphere, ambient occlusion, metallic gold coloured by an orbit
    // trap, a dark blue gradient behind and a filmic curve. Tuned by eye on the default scene
    // against Mandelbulber2's gold (object luminance p5/p50/p95 = 7/117/205 of 255).
    normals = Normals::Gradient;
    color = {0.85, 0.55, 0.3};
    coloring = Coloring::OrbitTrap;
    palette = {{0.3, 0.06, 0.02}, {0.8, 0.42, 0.1}, {0.98, 0.85, 0.55}, -1.2, 2, PaletteFitMode::Scene};
    trap = {0, 0, 0, 0};
    background = {{0.03, 0.035, 0.06}, {0.002, 0.002, 0.004}};
    light = {{-1, 1, 1, 0}, {1.0, 0.93, 0.82}, 1.0, Toggle::On};
    fill = {{1, 0.2, 0.6, 0}, {0.5, 0.65, 1.0}, 0.25, Toggle::Off};
    sky = {0.55, 0.65, 0.9};
    ground = {0.3, 0.22, 0.18};
    ambient = 0.12;
    specular = 1;
    shininess = 40;
    specularColor = {1, 1, 1};
    metallic = 0.7;
    shadows = Shadows::Soft;
    shadowSoftness = 2;
    ao = 0.8;
    aoRadius = 0.1;
    fog = {0, 0, {0.03, 0.035, 0.06}};
    exposure = 0;
    tone = Tone::Filmic;
}

}  // namespace j4d
