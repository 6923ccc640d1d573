// The benchmark scenes: the comparison scene, the paper's figures and the defaults, each a row
// of `julia4d bench`. A row's name is its key in --json, --compare and --ab: renaming one breaks
// the comparison with earlier runs.

#include "cli/bench.h"

namespace j4d::cli {

namespace {

/// The scene turned about the target in the x-z plane by `degrees` per frame: an orbit's frame
/// and its motion (the issue's: 90 degrees in 30 frames).
std::function<Scene(double)> orbit(const Scene& s, double degrees) {
    return [s, degrees](double dt) {
        Scene o = s;
        o.camera.rotate.xz += degrees * dt;
        return o;
    };
}

}  // namespace

std::vector<BenchScene> benchScenes(bool quick) {
    std::vector<BenchScene> v;
    Scene a;  // the comparison scene: POV-Ray's bench/povray-julia.pov is the same set
    a.fractal.mu = {-0.2, 0.8, 0, 0};
    a.image = {1280, 720};
    a.shading.applyPreset(Preset::Paper);  // the rows before the presets measured this look
    v.push_back({"mu=(-0.2,0.8) n=8, hybrid z1000", a});
    Scene studio = a;  // the same frame with the studio lighting: shadows, AO, colouring
    studio.shading.applyPreset(Preset::Studio);
    v.push_back({"the same, studio lighting", studio});
    Scene b;  // paper figure 5 at a fine scan
    b.fractal.mu = {-0.803762, -0.40615, 0, 0};
    b.march.zResolution = 2000;
    b.image = {1280, 720};
    b.shading.applyPreset(Preset::Paper);
    v.push_back({"paper fig. 5, hybrid z2000", b});
    Scene c = b;
    c.march.method = Method::PostStep;
    c.march.zResolution = 250;
    v.push_back({"paper fig. 5, poststep z250 (paper)", c});
    Scene d;  // a frame of timelines/w-sweep.yaml (frame 120: target w = 0.5)
    d.fractal.mu = {-0.7323, -0.2179, 0, 0};
    d.camera.target = {0, 0, 0, 0.5};
    d.camera.fov = 45;
    d.image = {1280, 720};
    d.shading.applyPreset(Preset::Paper);
    v.push_back({"w-sweep frame 120", d});
    // The rows above are the paper's look: one sample a pixel, depth-buffer normals.
    for (auto& s : v) {
        s.scene.image.samples = 1;
        s.scene.shading.normals = Normals::ZBuffer4;
    }
    // The defaults (studio look, gradient normals), at 1 sample and with adaptive antialiasing.
    Scene e = studio;
    e.shading.normals = Normals::Gradient;
    e.image.samples = 1;
    v.push_back({"studio, gradient normals, 1 spp", e});
    Scene f = e;
    f.image.samples = 16;
    f.image.filter = Filter::Box;
    v.push_back({"the same, AA 16 spp adaptive, box", f});
    f.image.filter = Filter::Gaussian;
    v.push_back({"the same, AA 16 gaussian (all defaults)", f});
    // Another algebra: its shadow rays take shorter steps (shadowSafety) and AO its own distances.
    Scene h = e;
    h.fractal.algebra = Algebra::Hypercomplex;
    v.push_back({"hypercomplex, studio, 1 spp", h});
    // Motion blur and depth of field on the defaults (render/blur.h): against the row "the same,
    // AA 16 gaussian (all defaults)", which is the orbit's frame with the shutter closed.
    Scene m = f;
    m.camera.shutter = 0.5;
    v.push_back({"defaults, orbit 3 deg/frame, shutter 0.5", m, orbit(m, 3)});
    Scene l = f;  // focused on the set's near side: its far half blurs (circles of 2-6 px)
    l.camera.aperture = 0.03;
    l.camera.focusDistance = 2.3;
    v.push_back({"defaults, depth of field (far half)", l});
    // Up close and in flight (issue 31), all defaults: 0.02 from the surface of mu = -0.125 +
    // 0.744i on the view axis (the default camera's centre hit is at z = 0.963), and frame 120
    // of timelines/flythrough.yaml (`julia4d sample`), beside the lobe it flies into.
    Scene close = f;
    close.fractal.mu = {-0.125, 0.744, 0, 0};
    close.camera.position = {0, 0, 0.983, 0};
    v.push_back({"defaults, close-up 0.02 from the surface", close});
    Scene flight = close;
    flight.camera.position = {-0.4, 0.8, 0.5, 0};
    flight.camera.target = {-0.438259375, 0.8728218750000001, 0.2932593750000001, 0};
    flight.camera.up = {0.08068674579706056, 0.9447082377124386, 0.3178301349006087, 0};
    flight.camera.fov = 55;
    v.push_back({"defaults, flythrough.yaml frame 120", flight});
    Scene detail = close;  // the same close-up with detail that follows the pixel (docs/detail.md)
    detail.fractal.detail = Detail::Pixel;
    v.push_back({"defaults, close-up 0.02, detail: pixel", detail});
    // A mu morph: the defaults at 320x180 with a new set every repeat (mu steps by (-0.01, -0.02,
    // 0.01, 0) from the default's), so the set's fits (palette and light, measured once a set)
    // are in the row as they are in every frame of a morph.
    Scene morph = f;
    morph.image = {320, 180};
    BenchScene morphRow{"defaults 320x180, mu morph: a set a frame", morph};
    morphRow.repeat = [morph](int r) {
        Scene s = morph;
        s.fractal.mu = {-0.2 - 0.01 * r, 0.8 - 0.02 * r, 0.01 * r, 0};
        return s;
    };
    if (quick) {
        for (auto& s : v) s.scene.image.width = 320, s.scene.image.height = 180;
        v.push_back(morphRow);
        return v;
    }
    Scene k = f;  // the defaults at 3840x2160
    k.image = {3840, 2160};
    v.push_back({"all defaults, 4K", k});
    v.push_back(morphRow);
    return v;
}

}  // namespace j4d::cli
