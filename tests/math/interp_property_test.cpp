// Property tests of keyframe interpolation, over many random key sets (seeded, so every run and
// machine sees the same sets): every mode passes through its keys exactly; linear, ease and step
// stay within their segment's key values; every mode but step is continuous at every key (step
// is continuous from the right: it jumps at the next key by definition); smooth (Catmull-Rom) is
// C1 at interior keys, with the Catmull-Rom tangent, checked by one-sided differences.

#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <fmt/format.h>
#include <random>

#include "core/check.h"
#include "math/interp.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;

namespace {

/// Portable uniform numbers from the raw 64-bit generator (std:: distributions differ by library).
struct Rng {
    std::mt19937_64 g;
    explicit Rng(uint64_t seed) : g(seed) {}
    double u01() { return double(g() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * u01(); }
    int integer(int lo, int hi) { return lo + int(g() % uint64_t(hi - lo + 1)); }
};

constexpr Interp MODES[] = {Interp::Step, Interp::Linear, Interp::Smooth, Interp::Ease, Interp::Bezier};
constexpr int SETS = 400;  // random key sets per mode

/// A random track: 2-9 keys at strictly increasing times (gaps from 0.01 to 40 frames), values
/// of width 1-4 in [-100, 100] (some repeated, so flat segments occur), bezier handles at random.
std::vector<Keyframe> randomKeys(Rng& r, Interp mode) {
    int n = r.integer(2, 9), width = r.integer(1, 4);
    std::vector<Keyframe> keys;
    double t = r.uniform(-50, 50);
    for (int i = 0; i < n; ++i) {
        Keyframe k;
        k.time = t;
        t += r.u01() < 0.2 ? r.uniform(0.01, 0.1) : r.uniform(0.1, 40);
        for (int c = 0; c < width; ++c)
            k.value.push_back(i > 0 && r.u01() < 0.15 ? keys.back().value[size_t(c)] : r.uniform(-100, 100));
        k.interp = mode;
        if (mode == Interp::Bezier) {
            if (r.u01() < 0.7)
                for (int c = 0; c < width; ++c) k.out.push_back(r.uniform(-150, 150));
            if (r.u01() < 0.7)
                for (int c = 0; c < width; ++c) k.in.push_back(r.uniform(-150, 150));
        }
        keys.push_back(std::move(k));
    }
    return keys;
}

double valueRange(const std::vector<Keyframe>& keys) {
    double m = 1;
    for (const auto& k : keys) {
        for (double v : k.value) m = std::max(m, std::abs(v));
        for (double v : k.out) m = std::max(m, std::abs(v));
        for (double v : k.in) m = std::max(m, std::abs(v));
    }
    return m;
}

double minGap(const std::vector<Keyframe>& keys) {
    double g = 1e300;
    for (size_t i = 1; i < keys.size(); ++i) g = std::min(g, keys[i].time - keys[i - 1].time);
    return g;
}

std::string describe(const std::vector<Keyframe>& keys) {
    std::string s;
    for (const auto& k : keys) {
        s += fmt::format("t={} v=[", k.time);
        for (double v : k.value) s += fmt::format("{} ", v);
        s += "] ";
    }
    return s;
}

}  // namespace

TEST_CASE("interpolation property: every mode passes through its keys exactly and holds outside them",
          "[timeline][property]") {
    for (Interp mode : MODES) {
        Rng r(1000 + int(mode));
        for (int set = 0; set < SETS; ++set) {
            auto keys = randomKeys(r, mode);
            INFO(toString(mode) << " set " << set << ": " << describe(keys));
            for (const auto& k : keys) REQUIRE(interpolate(keys, k.time) == k.value);
            REQUIRE(interpolate(keys, keys.front().time - 1e6) == keys.front().value);
            REQUIRE(interpolate(keys, keys.back().time + 1e6) == keys.back().value);
        }
    }
}

TEST_CASE("interpolation property: linear, ease and step stay within their segment's key values",
          "[timeline][property]") {
    for (Interp mode : {Interp::Step, Interp::Linear, Interp::Ease}) {
        Rng r(2000 + int(mode));
        for (int set = 0; set < SETS; ++set) {
            auto keys = randomKeys(r, mode);
            INFO(toString(mode) << " set " << set << ": " << describe(keys));
            for (size_t i = 0; i + 1 < keys.size(); ++i) {
                const Keyframe &a = keys[i], &b = keys[i + 1];
                for (int s = 0; s < 64; ++s) {
                    // Interior points, including ones a hair from either end.
                    double u = s == 0 ? 1e-12 : s == 1 ? 1 - 1e-12 : r.u01();
                    double t = a.time + u * (b.time - a.time);
                    if (!(t < b.time)) continue;
                    auto v = interpolate(keys, t);
                    for (size_t c = 0; c < v.size(); ++c) {
                        double lo = std::min(a.value[c], b.value[c]), hi = std::max(a.value[c], b.value[c]);
                        double slack = 4 * DBL_EPSILON * std::max(std::abs(lo), std::abs(hi));  // rounding only
                        INFO("segment " << i << " t = " << t << " component " << c << " value " << v[c]);
                        if (mode == Interp::Step) REQUIRE(v[c] == a.value[c]);
                        REQUIRE(v[c] >= lo - slack);
                        REQUIRE(v[c] <= hi + slack);
                    }
                }
            }
        }
    }
}

TEST_CASE("interpolation property: continuous at every key (step: from the right)", "[timeline][property]") {
    for (Interp mode : MODES) {
        Rng r(3000 + int(mode));
        for (int set = 0; set < SETS; ++set) {
            auto keys = randomKeys(r, mode);
            INFO(toString(mode) << " set " << set << ": " << describe(keys));
            // A Lipschitz bound on every mode's curve: slopes are at most a few value ranges per
            // shortest gap (Hermite tangents, Bezier handles at most 150 away, ease's 1.5x).
            double lipschitz = 20 * valueRange(keys) / minGap(keys);
            for (size_t i = 0; i < keys.size(); ++i) {
                const Keyframe& k = keys[i];
                for (double h : {1e-3, 1e-5, 1e-7}) {
                    double step = h * minGap(keys);
                    auto right = interpolate(keys, k.time + step);
                    auto left = interpolate(keys, k.time - step);
                    for (size_t c = 0; c < k.value.size(); ++c) {
                        double tol = lipschitz * step + 1e-9 * valueRange(keys);
                        INFO("key " << i << " h " << h << " component " << c);
                        REQUIRE(std::abs(right[c] - k.value[c]) <= tol);
                        bool jumps = mode == Interp::Step && i > 0;  // step's value changes at the key
                        if (!jumps) REQUIRE(std::abs(left[c] - k.value[c]) <= tol);
                        if (jumps) REQUIRE(left[c] == keys[i - 1].value[c]);
                    }
                }
            }
        }
    }
}

TEST_CASE("interpolation property: smooth (Catmull-Rom) is C1 at interior keys", "[timeline][property]") {
    Rng r(4000);
    for (int set = 0; set < SETS; ++set) {
        auto keys = randomKeys(r, Interp::Smooth);
        if (keys.size() < 3) continue;
        INFO("set " << set << ": " << describe(keys));
        double range = valueRange(keys), gap = minGap(keys);
        for (size_t i = 1; i + 1 < keys.size(); ++i) {
            const double t = keys[i].time;
            // One-sided differences; their error is about |f''| h / 2, with |f''| <= ~30 range / gap^2.
            const double h = 1e-4 * gap;
            auto f0 = interpolate(keys, t), fl = interpolate(keys, t - h), fr = interpolate(keys, t + h);
            for (size_t c = 0; c < f0.size(); ++c) {
                double left = (f0[c] - fl[c]) / h, right = (fr[c] - f0[c]) / h;
                double catmullRom =
                    (keys[i + 1].value[c] - keys[i - 1].value[c]) / (keys[i + 1].time - keys[i - 1].time);
                double tol = 30 * range / (gap * gap) * h + 1e-6 * range / gap;
                INFO("key " << i << " component " << c << ": left " << left << " right " << right << " tangent "
                            << catmullRom);
                REQUIRE(std::abs(left - right) <= 2 * tol);
                REQUIRE(std::abs(left - catmullRom) <= tol);
                REQUIRE(std::abs(right - catmullRom) <= tol);
            }
        }
    }
}

TEST_CASE("interpolation property: segmentAt is the last key at or before t", "[timeline][property]") {
    Rng r(5000);
    for (int set = 0; set < SETS; ++set) {
        auto keys = randomKeys(r, Interp::Linear);
        auto linear = [&](double t) {
            int idx = -1;
            for (size_t i = 0; i < keys.size(); ++i)
                if (keys[i].time <= t) idx = int(i);
            return idx;
        };
        for (const auto& k : keys) {
            for (double t : {k.time, std::nextafter(k.time, -1e300), std::nextafter(k.time, 1e300)})
                REQUIRE(segmentAt(keys, t) == linear(t));
        }
        for (int s = 0; s < 20; ++s) {
            double t = r.uniform(keys.front().time - 10, keys.back().time + 10);
            REQUIRE(segmentAt(keys, t) == linear(t));
        }
        REQUIRE(segmentAt(keys, std::nan("")) == -1);
    }
}

TEST_CASE("interpolation: keys of different widths are a broken invariant, not a bad read", "[timeline][check]") {
    std::vector<Keyframe> keys = {{0, {1, 2}, Interp::Linear, {}, {}}, {10, {3}, Interp::Linear, {}, {}}};
    try {
        interpolate(keys, 5);
        FAIL("no InvariantError");
    } catch (const InvariantError& e) {
        CHECK(std::string(e.what()).find("check failed: b.value.size() == a.value.size() (1 vs 2)") !=
              std::string::npos);
        CHECK(std::string(e.file()).find("interp.cpp") != std::string::npos);
    }
}

TEST_CASE("timeline property: tracks hit their keys exactly, and linear, ease and step tracks stay in range",
          "[timeline][property]") {
    test::TempDir dir("interp-prop");
    Rng r(6000);
    const char* names[] = {"step", "linear", "smooth", "ease", "bezier"};
    for (int set = 0; set < 60; ++set) {
        // A camera.rotate.xy track with integer-frame keys, a random interp per key.
        int n = r.integer(2, 6);
        std::vector<int> frames;
        std::vector<double> values;
        std::vector<int> modes;
        int f = r.integer(0, 5);
        std::string yaml = "frames: 120\ntracks:\n  camera.rotate.xy:\n";
        for (int i = 0; i < n; ++i) {
            frames.push_back(f);
            values.push_back(std::round(r.uniform(-360, 360) * 1000) / 1000);
            modes.push_back(r.integer(0, 4));
            yaml += fmt::format("    - {{frame: {}, value: {}, interp: {}}}\n", f, values.back(), names[modes.back()]);
            f += r.integer(1, 30);
        }
        std::string path = dir / fmt::format("t{}.yaml", set);
        test::writeText(path, yaml);
        Timeline tl = loadTimeline(path);
        INFO(yaml);
        for (int i = 0; i < n; ++i) REQUIRE(tl.evaluate(frames[size_t(i)]).camera.rotate.xy == values[size_t(i)]);
        for (int i = 0; i + 1 < n; ++i) {
            Interp mode = Interp(modes[size_t(i)]);
            if (mode != Interp::Linear && mode != Interp::Ease && mode != Interp::Step) continue;
            double lo = std::min(values[size_t(i)], values[size_t(i) + 1]);
            double hi = std::max(values[size_t(i)], values[size_t(i) + 1]);
            for (int g = frames[size_t(i)]; g < frames[size_t(i) + 1]; ++g) {
                double v = tl.evaluate(g).camera.rotate.xy;
                REQUIRE(v >= lo - 1e-12);
                REQUIRE(v <= hi + 1e-12);
                if (mode == Interp::Step) REQUIRE(v == values[size_t(i)]);
            }
        }
    }
}
