#pragma once
// Expression tracks: a formula of the frame's time, evaluated with muparser behind this small
// interface (no muparser type leaves expr.cpp).
//
// Variables: t (seconds, = f / fps), f (frame number), T (the timeline's duration, seconds),
// fps. Constants: pi, e. Functions: sin cos tan asin acos atan atan2 sinh cosh tanh exp ln log
// log2 log10 sqrt abs sign floor ceil round fract mod pow min max clamp(x, lo, hi)
// smoothstep(e0, e1, x) mix(a, b, u) noise(x) (deterministic 1D value noise in [-1, 1], smooth,
// noise(n) = a hash of n at whole n), and the operators + - * / ^ % < > <= >= == != && || ?:.
// Angles are radians inside formulas (sin(2*pi*t) turns once a second).

#include <memory>
#include <stdexcept>
#include <string>

namespace j4d {

/// A syntax error: `offset` is the 0-based character position of the bad token in the text.
class ExprError : public std::runtime_error {
  public:
    ExprError(int offset, const std::string& message) : std::runtime_error(message), m_offset(offset) {}
    int offset() const { return m_offset; }

  private:
    int m_offset;
};

/// The values an expression may read.
struct ExprVars {
    double t = 0;  // seconds
    double f = 0;  // frame number
    double T = 0;  // duration, seconds
    double fps = 30;
};

/// A parsed expression. Evaluation is thread-safe and deterministic (IEEE doubles, no state
/// carried between calls); the result may be inf or nan (division by zero): callers check.
class Expr {
  public:
    /// Parses (and compiles) text; throws ExprError.
    explicit Expr(const std::string& text);
    ~Expr();
    Expr(const Expr&) = delete;
    Expr& operator=(const Expr&) = delete;

    double eval(const ExprVars& v) const;
    const std::string& text() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

/// The deterministic 1D value noise behind noise(x): in [-1, 1], C1-smooth.
double valueNoise(double x);

}  // namespace j4d
