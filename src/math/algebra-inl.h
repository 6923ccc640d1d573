// The algebras' formulas, shared by the scalar code and every SIMD target. This file has no
// include guard on purpose: math/algebra.h includes it inside namespace j4d, and the packet
// kernels (render/*_simd.cpp) once more inside each Highway target namespace, so the same
// formulas are compiled with each instruction set. It must not include anything itself; it expects
// the enum j4d::Algebra to be visible.

template <class T>
struct Q4 {
    T r, i, j, k;
};

template <class T>
inline Q4<T> operator+(const Q4<T>& a, const Q4<T>& b) {
    return {a.r + b.r, a.i + b.i, a.j + b.j, a.k + b.k};
}
/// The squares of the components, which both norm2 and every algebra's sqr take (the orbit
/// loops compute them once an iteration for both).
template <class T>
inline Q4<T> squares(const Q4<T>& a) {
    return {a.r * a.r, a.i * a.i, a.j * a.j, a.k * a.k};
}
/// norm2 from squares(a).
template <class T>
inline T sumSquares(const Q4<T>& s) {
    return s.r + s.i + s.j + s.k;
}
template <class T>
inline T norm2(const Q4<T>& a) {
    return sumSquares(squares(a));
}

/// Hamilton's quaternions (eq. 3): i^2 = j^2 = k^2 = -1, ij = -ji = k, jk = -kj = i, ki = -ik = j.
struct Quaternion {
    static constexpr ::j4d::Algebra ID = ::j4d::Algebra::Quaternion;
    static constexpr double NORM_MUL_BOUND = 1.0;  // |ab| = |a||b|
    static constexpr double SQR_NORM_MIN = 1.0;
    template <class T>
    static Q4<T> sqr(const Q4<T>& q) {
        return sqr(q, squares(q));
    }
    /// sqr(q) given s = squares(q) (the orbit loops have them from the norm).
    template <class T>
    static Q4<T> sqr(const Q4<T>& q, const Q4<T>& s) {
        T two_r = q.r + q.r;
        return {s.r - s.i - s.j - s.k, two_r * q.i, two_r * q.j, two_r * q.k};
    }
    template <class T>
    static Q4<T> mul(const Q4<T>& a, const Q4<T>& b) {
        return {a.r * b.r - a.i * b.i - a.j * b.j - a.k * b.k, a.r * b.i + a.i * b.r + a.j * b.k - a.k * b.j,
                a.r * b.j - a.i * b.k + a.j * b.r + a.k * b.i, a.r * b.k + a.i * b.j - a.j * b.i + a.k * b.r};
    }
};

/// Gintz's hypercomplex numbers (eq. 13), commutative: i^2 = j^2 = -1, k^2 = 1, ij = k, ik = -j, jk = -i.
struct Hypercomplex {
    static constexpr ::j4d::Algebra ID = ::j4d::Algebra::Hypercomplex;
    static constexpr double NORM_MUL_BOUND = 1.41422;  // sqrt(2), attained
    static constexpr double SQR_NORM_MIN = 1.0;
    template <class T>
    static Q4<T> sqr(const Q4<T>& q) {
        return sqr(q, squares(q));
    }
    template <class T>
    static Q4<T> sqr(const Q4<T>& q, const Q4<T>& s) {
        T i = q.r * q.i - q.j * q.k, j = q.r * q.j - q.i * q.k, k = q.r * q.k + q.i * q.j;
        return {s.r - s.i - s.j + s.k, i + i, j + j, k + k};
    }
    template <class T>
    static Q4<T> mul(const Q4<T>& a, const Q4<T>& b) {
        return {a.r * b.r - a.i * b.i - a.j * b.j + a.k * b.k, a.r * b.i + a.i * b.r - a.j * b.k - a.k * b.j,
                a.r * b.j + a.j * b.r - a.i * b.k - a.k * b.i, a.r * b.k + a.k * b.r + a.i * b.j + a.j * b.i};
    }
};

/// Gintz's complexified quaternions (eq. 14), commutative: i^2 = -1, j^2 = k^2 = 1, ij = -k, ik = -j, jk = i.
struct CQuat {
    static constexpr ::j4d::Algebra ID = ::j4d::Algebra::CQuat;
    static constexpr double NORM_MUL_BOUND = 1.5883;  // measured sup 1.58821
    static constexpr double SQR_NORM_MIN = 0.9519;    // measured inf 0.951926
    template <class T>
    static Q4<T> sqr(const Q4<T>& q) {
        return sqr(q, squares(q));
    }
    template <class T>
    static Q4<T> sqr(const Q4<T>& q, const Q4<T>& s) {
        T i = q.r * q.i + q.j * q.k, j = q.r * q.j - q.i * q.k, k = q.r * q.k - q.i * q.j;
        return {s.r - s.i + s.j + s.k, i + i, j + j, k + k};
    }
    template <class T>
    static Q4<T> mul(const Q4<T>& a, const Q4<T>& b) {
        return {a.r * b.r - a.i * b.i + a.j * b.j + a.k * b.k, a.r * b.i + a.i * b.r + a.j * b.k + a.k * b.j,
                a.r * b.j + a.j * b.r - a.i * b.k - a.k * b.i, a.r * b.k + a.k * b.r - a.i * b.j - a.j * b.i};
    }
};

/// The paper's naive commutative quaternions (eq. 15): i^2 = j^2 = k^2 = -1, ij = k, ki = j, jk = i.
struct Commutative {
    static constexpr ::j4d::Algebra ID = ::j4d::Algebra::Commutative;
    static constexpr double NORM_MUL_BOUND = 1.8345;  // measured sup 1.834467
    static constexpr double SQR_NORM_MIN = 0.3491;    // measured inf 0.349155
    template <class T>
    static Q4<T> sqr(const Q4<T>& q) {
        return sqr(q, squares(q));
    }
    template <class T>
    static Q4<T> sqr(const Q4<T>& q, const Q4<T>& s) {
        T i = q.r * q.i + q.j * q.k, j = q.r * q.j + q.i * q.k, k = q.r * q.k + q.i * q.j;
        return {s.r - s.i - s.j - s.k, i + i, j + j, k + k};
    }
    template <class T>
    static Q4<T> mul(const Q4<T>& a, const Q4<T>& b) {
        return {a.r * b.r - a.i * b.i - a.j * b.j - a.k * b.k, a.r * b.i + a.i * b.r + a.j * b.k + a.k * b.j,
                a.r * b.j + a.j * b.r + a.i * b.k + a.k * b.i, a.r * b.k + a.k * b.r + a.i * b.j + a.j * b.i};
    }
};

/// Calls fn(AlgebraType{}) for the runtime algebra, so hot loops are instantiated per algebra.
template <class Fn>
decltype(auto) withAlgebra(::j4d::Algebra a, Fn&& fn) {
    switch (a) {
        case ::j4d::Algebra::Hypercomplex:
            return fn(Hypercomplex{});
        case ::j4d::Algebra::CQuat:
            return fn(CQuat{});
        case ::j4d::Algebra::Commutative:
            return fn(Commutative{});
        case ::j4d::Algebra::Quaternion:
            break;
    }
    return fn(Quaternion{});
}
