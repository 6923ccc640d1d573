#pragma once
// Invariants: conditions that only a bug in julia4d can break (buffer sizes, indices, tables
// that must agree). Unlike InputError they are not the user's fault; a failed check throws
// InvariantError with the source location and, for J4D_CHECK_EQ, both values (pbrt's CHECK_EQ,
// tev's TEV_ASSERT). main() reports it as an internal error.
//
//   J4D_CHECK(i < keys.size());
//   J4D_CHECK_EQ(value.size(), width);   // "check failed: value.size() == width (3 vs 4)"

#include <fmt/format.h>
#include <stdexcept>
#include <string>

namespace j4d {

/// Where a check sits in the source. SourceLocation would do, but clang 14 with GCC 12's
/// libstdc++ (the fuzz build) lacks it; the builtins behind it exist in both compilers.
struct SourceLocation {
    const char* file = "";
    unsigned line = 0;
    const char* function = "";
    static constexpr SourceLocation current(const char* file = __builtin_FILE(), unsigned line = __builtin_LINE(),
                                            const char* function = __builtin_FUNCTION()) {
        return SourceLocation{file, line, function};
    }
};

/// A broken invariant (a programmer bug), distinct from InputError and RuntimeError.
class InvariantError : public std::logic_error {
  public:
    InvariantError(const std::string& condition, const std::string& values, const SourceLocation& where);
    const std::string& condition() const { return m_condition; }
    const std::string& values() const { return m_values; }  // "3 vs 4" for _EQ, else ""
    const char* file() const { return m_file; }
    unsigned line() const { return m_line; }

  private:
    std::string m_condition, m_values;
    const char* m_file;
    unsigned m_line;
};

namespace detail {

[[noreturn]] void checkFailed(const char* condition, const std::string& values, const SourceLocation& where);

template <class T>
std::string checkValue(const T& v) {
    if constexpr (fmt::is_formattable<T>::value)
        return fmt::format("{}", v);
    else
        return "(unprintable)";
}

}  // namespace detail

}  // namespace j4d

#define J4D_CHECK(cond)                                                                        \
    do {                                                                                       \
        if (!(cond)) [[unlikely]]                                                              \
            ::j4d::detail::checkFailed(#cond, std::string(), ::j4d::SourceLocation::current()); \
    } while (0)

#define J4D_CHECK_EQ(a, b)                                                                                            \
    do {                                                                                                              \
        const auto& j4dCheckA_ = (a);                                                                                 \
        const auto& j4dCheckB_ = (b);                                                                                 \
        if (!(j4dCheckA_ == j4dCheckB_)) [[unlikely]]                                                                 \
            ::j4d::detail::checkFailed(                                                                               \
                #a " == " #b, ::j4d::detail::checkValue(j4dCheckA_) + " vs " + ::j4d::detail::checkValue(j4dCheckB_), \
                ::j4d::SourceLocation::current());                                                                     \
    } while (0)
