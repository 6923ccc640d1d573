#include "timeline/audio_track.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <mutex>

#include "core/error.h"
#include "core/interrupt.h"

namespace j4d {

namespace {

/// In-place iterative radix-2 FFT (n a power of two) with precomputed twiddles.
class Fft {
  public:
    explicit Fft(int n) : m_n(n), m_tw(size_t(n / 2)) {
        for (int k = 0; k < n / 2; ++k) {
            double a = -2.0 * M_PI * k / n;
            m_tw[size_t(k)] = {std::cos(a), std::sin(a)};
        }
        for (int i = 0, j = 0; i < n; ++i) {
            m_rev.push_back(j);
            int bit = n >> 1;
            while (j & bit) {
                j ^= bit;
                bit >>= 1;
            }
            j |= bit;
        }
    }
    void run(std::vector<std::complex<double>>& x) const {
        for (int i = 0; i < m_n; ++i)
            if (i < m_rev[size_t(i)]) std::swap(x[size_t(i)], x[size_t(m_rev[size_t(i)])]);
        for (int len = 2; len <= m_n; len <<= 1) {
            int step = m_n / len;
            for (int i = 0; i < m_n; i += len)
                for (int k = 0; k < len / 2; ++k) {
                    const std::complex<double> w = m_tw[size_t(k * step)];
                    std::complex<double>& a = x[size_t(i + k)];
                    std::complex<double>& b = x[size_t(i + k + len / 2)];
                    // Spelled out: std::complex's operator* may take a slower path for inf/nan.
                    double br = b.real() * w.real() - b.imag() * w.imag();
                    double bi = b.real() * w.imag() + b.imag() * w.real();
                    b = {a.real() - br, a.imag() - bi};
                    a = {a.real() + br, a.imag() + bi};
                }
        }
    }

  private:
    int m_n;
    std::vector<std::complex<double>> m_tw;
    std::vector<int> m_rev;
};

// A band is measured against its own peak, or against this fraction of the song's loudest
// full-spectrum level when its peak is quieter (-26 dB): an empty band stays near 0.
constexpr double FLOOR = 0.05;

}  // namespace

int analysisWindow(int rate) {
    int n = 256;
    while (n * 2 <= std::max(256, int(std::lround(rate * 0.046)) * 3 / 2) && n < 65536) n *= 2;
    return n;
}

std::vector<std::vector<double>> bandEnvelopes(const AudioClip& clip, double fps, int frames,
                                               const std::vector<AudioBand>& bands) {
    std::vector<std::vector<double>> out(bands.size(), std::vector<double>(size_t(std::max(frames, 0)), 0.0));
    if (clip.rate <= 0 || clip.samples.empty() || bands.empty() || !(fps > 0)) return out;
    const int n = analysisWindow(clip.rate);
    const int half = n / 2;
    const int64_t count = int64_t(clip.samples.size());
    // Every frame whose window touches the song.
    const int songFrames = int(std::ceil((double(count) + half) / clip.rate * fps)) + 1;
    std::vector<double> window(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) window[size_t(i)] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / n);

    // The bins of each band: centres in [lo, hi], else the nearest one.
    const double binHz = double(clip.rate) / n;
    std::vector<std::pair<int, int>> bins;
    for (const AudioBand& b : bands) {
        int k0 = int(std::ceil(b.lo / binHz)), k1 = int(std::floor(b.hi / binHz));
        k0 = std::clamp(k0, 0, half);
        k1 = std::clamp(k1, 0, half);
        if (k1 < k0) k0 = k1 = std::clamp(int(std::lround((b.lo + b.hi) / 2 / binHz)), 0, half);
        bins.push_back({k0, k1});
    }

    Fft fft(n);
    std::vector<std::complex<double>> x(static_cast<size_t>(n));
    std::vector<double> power(static_cast<size_t>(half + 1));
    std::vector<std::vector<double>> level(bands.size(), std::vector<double>(size_t(songFrames)));
    double peakAll = 0;
    for (int f = 0; f < songFrames; ++f) {
        checkInterrupt();
        int64_t centre = int64_t(std::llround(f / fps * clip.rate));
        for (int i = 0; i < n; ++i) {
            int64_t s = centre - half + i;
            double v = s >= 0 && s < count ? double(clip.samples[size_t(s)]) : 0.0;
            x[size_t(i)] = {v * window[size_t(i)], 0.0};
        }
        fft.run(x);
        double total = 0;
        for (int k = 0; k <= half; ++k) {
            const auto& c = x[size_t(k)];
            power[size_t(k)] = c.real() * c.real() + c.imag() * c.imag();
            total += power[size_t(k)];
        }
        peakAll = std::max(peakAll, std::sqrt(total));
        for (size_t b = 0; b < bands.size(); ++b) {
            double e = 0;
            for (int k = bins[b].first; k <= bins[b].second; ++k) e += power[size_t(k)];
            level[b][size_t(f)] = std::sqrt(e);
        }
    }

    const double dt = 1.0 / fps;
    for (size_t b = 0; b < bands.size(); ++b) {
        auto coef = [&](double tau) { return tau > 0 ? 1.0 - std::pow(0.1, dt / tau) : 1.0; };
        const double up = coef(bands[b].attack), down = coef(bands[b].release);
        std::vector<double>& lv = level[b];
        double y = 0, peak = 0;
        for (double& v : lv) {
            y += (v > y ? up : down) * (v - y);
            v = y;
            peak = std::max(peak, y);
        }
        double denom = std::max(peak, FLOOR * peakAll);
        if (!(denom > 0)) continue;
        for (int f = 0; f < frames && f < songFrames; ++f)
            out[b][size_t(f)] = std::clamp(lv[size_t(f)] / denom, 0.0, 1.0);
    }
    return out;
}

}  // namespace j4d
