#include "reports/internal/number_text.h"

#include <cmath>
#include <cstdio>

#include "model/diagnostics.h"

namespace ccert::reports::internal {

std::string Short(double x) { return std::isnan(x) ? "nan" : model::FormatNineDigits(x); }

std::string Exact(double x) { return model::FormatShortest(x); }

std::string Significant(double x, int digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

}  // namespace ccert::reports::internal
