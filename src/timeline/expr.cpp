#include "timeline/expr.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <muParser.h>

namespace j4d {

namespace {

double clampFn(double x, double lo, double hi) {
    return std::min(std::max(x, lo), hi);
}
double smoothstepFn(double e0, double e1, double x) {
    if (e0 == e1) return x < e0 ? 0.0 : 1.0;
    double u = clampFn((x - e0) / (e1 - e0), 0.0, 1.0);
    return u * u * (3.0 - 2.0 * u);
}
double mixFn(double a, double b, double u) {
    return a + (b - a) * u;
}
double powFn(double a, double b) {
    return std::pow(a, b);
}
double modFn(double a, double b) {
    return std::fmod(a, b);
}
double floorFn(double x) {
    return std::floor(x);
}
double ceilFn(double x) {
    return std::ceil(x);
}
double roundFn(double x) {
    return std::round(x);
}
double fractFn(double x) {
    return x - std::floor(x);
}
double atan2Fn(double y, double x) {
    return std::atan2(y, x);
}
double noiseFn(double x) {
    return valueNoise(x);
}

uint64_t mix64(uint64_t z) {
    // splitmix64's finaliser
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
double latticeValue(int64_t i) {
    // 53 random bits -> [-1, 1]
    return double(mix64(uint64_t(i)) >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

}  // namespace

double valueNoise(double x) {
    if (!std::isfinite(x)) return std::nan("");
    x = std::clamp(x, -1e15, 1e15);
    double fl = std::floor(x);
    double u = x - fl;
    int64_t i = int64_t(fl);
    double s = u * u * (3.0 - 2.0 * u);
    double a = latticeValue(i), b = latticeValue(i + 1);
    return a + (b - a) * s;
}

namespace {

/// One muparser instance with its own variables: an instance is not safe to evaluate from two
/// threads at once, so an Expr keeps a few (one per thread evaluating it at the same moment).
struct Instance {
    std::mutex mutex;
    mu::Parser parser;
    double t = 0, f = 0, T = 0, fps = 30;

    explicit Instance(const std::string& text) {
        mu::Parser& p = parser;
        p.DefineVar("t", &t);
        p.DefineVar("f", &f);
        p.DefineVar("T", &T);
        p.DefineVar("fps", &fps);
        p.DefineConst("pi", M_PI);
        p.DefineConst("e", M_E);
        p.DefineFun("clamp", clampFn);
        p.DefineFun("smoothstep", smoothstepFn);
        p.DefineFun("mix", mixFn);
        p.DefineFun("pow", powFn);
        p.DefineFun("mod", modFn);
        p.DefineFun("floor", floorFn);
        p.DefineFun("ceil", ceilFn);
        p.DefineFun("round", roundFn);
        p.DefineFun("fract", fractFn);
        p.DefineFun("atan2", atan2Fn);
        p.DefineFun("noise", noiseFn);
        p.DefineOprt("%", modFn, mu::prMUL_DIV, mu::oaLEFT, true);
        p.SetExpr(text);
        p.Eval();  // muparser parses lazily: surface syntax errors now
    }
};

constexpr size_t INSTANCES = 16;  // more threads than this wait for one

}  // namespace

struct Expr::Impl {
    std::string text;
    std::array<std::atomic<Instance*>, INSTANCES> instances{};
    std::mutex grow;  // creating an instance
    ~Impl() {
        for (auto& i : instances) delete i.load();
    }
};

Expr::Expr(const std::string& text) : m(std::make_unique<Impl>()) {
    m->text = text;
    try {
        if (text.find_first_not_of(" \t") == std::string::npos) throw ExprError(0, "empty expression");
        m->instances[0] = new Instance(text);
    } catch (const mu::Parser::exception_type& e) {
        int pos = e.GetPos();
        pos = std::clamp(pos, 0, int(text.size()));
        std::string msg = e.GetMsg();
        // muparser appends "at position N"; the caller reports the column instead.
        for (const char* tail : {" at position", " at expression position"}) {
            auto at = msg.find(tail);
            if (at != std::string::npos) msg.erase(at);
        }
        if (!msg.empty()) msg[0] = char(std::tolower(static_cast<unsigned char>(msg[0])));
        throw ExprError(pos, msg);
    }
}

Expr::~Expr() = default;

double Expr::eval(const ExprVars& v) const {
    // The first free instance, a new one when all are busy, or (all INSTANCES busy) the first.
    Instance* in = nullptr;
    for (size_t i = 0; i < INSTANCES && !in; ++i) {
        Instance* c = m->instances[i].load(std::memory_order_acquire);
        if (!c) {
            std::lock_guard lock(m->grow);
            c = m->instances[i].load();
            if (!c) {
                try {
                    c = new Instance(m->text);  // parsed once already: cannot fail
                } catch (const mu::Parser::exception_type&) {
                    return std::nan("");
                }
                m->instances[i].store(c, std::memory_order_release);
            }
        }
        if (c->mutex.try_lock()) in = c;
    }
    if (!in) {
        in = m->instances[0].load();
        in->mutex.lock();
    }
    std::lock_guard lock(in->mutex, std::adopt_lock);
    in->t = v.t;
    in->f = v.f;
    in->T = v.T;
    in->fps = v.fps;
    try {
        return in->parser.Eval();
    } catch (const mu::Parser::exception_type&) {
        return std::nan("");
    }
}

const std::string& Expr::text() const {
    return m->text;
}

}  // namespace j4d
