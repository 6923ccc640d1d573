#include "core/check.h"

namespace j4d {

static std::string describeCheck(const std::string& condition, const std::string& values,
                                 const std::source_location& where) {
    std::string s = fmt::format("internal error: check failed: {}", condition);
    if (!values.empty()) s += " (" + values + ")";
    return s + fmt::format(" at {}:{} in {}", where.file_name(), where.line(), where.function_name());
}

InvariantError::InvariantError(const std::string& condition, const std::string& values,
                               const std::source_location& where)
    : std::logic_error(describeCheck(condition, values, where)),
      m_condition(condition),
      m_values(values),
      m_file(where.file_name()),
      m_line(where.line()) {}

namespace detail {
void checkFailed(const char* condition, const std::string& values, const std::source_location& where) {
    throw InvariantError(condition, values, where);
}
}  // namespace detail

}  // namespace j4d
