#include "core/check.h"

namespace j4d {

static std::string describeCheck(const std::string& condition, const std::string& values,
                                 const SourceLocation& where) {
    std::string s = fmt::format("internal error: check failed: {}", condition);
    if (!values.empty()) s += " (" + values + ")";
    return s + fmt::format(" at {}:{} in {}", where.file, where.line, where.function);
}

InvariantError::InvariantError(const std::string& condition, const std::string& values,
                               const SourceLocation& where)
    : std::logic_error(describeCheck(condition, values, where)),
      m_condition(condition),
      m_values(values),
      m_file(where.file),
      m_line(where.line) {}

namespace detail {
void checkFailed(const char* condition, const std::string& values, const SourceLocation& where) {
    throw InvariantError(condition, values, where);
}
}  // namespace detail

}  // namespace j4d
