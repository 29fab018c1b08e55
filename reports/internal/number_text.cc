#include "reports/internal/number_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace ccert::reports::internal {

std::string Short(double x) { return Significant(x, 9); }

// std::to_chars, as model::FormatShortest (which reports/ may not include: it sees the
// analyzer's report types only, tests/layering_test.cc).
std::string Exact(double x) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

std::string Significant(double x, int digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

}  // namespace ccert::reports::internal
