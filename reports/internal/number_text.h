// The number formats of the rendered reports (Markdown, HTML, JUnit, CSV): %.9g for people, the
// shortest exact text for replay, and fewer digits for plot labels. Standard library only; the
// same formats as model/diagnostics.h's FormatNineDigits and FormatShortest, which reports/ may
// not include.
#pragma once

#include <string>

namespace ccert::reports::internal {

/// %.9g for people: "0.561", "1e-06", "inf", "-inf", "nan" (never "-nan").
std::string Short(double x);

/// The shortest text that reads back (strtod) to exactly `x`; "inf", "-inf", "nan" for
/// non-finite values.
std::string Exact(double x);

/// `x` with `digits` significant digits (%.*g), for plot ticks and captions; "inf", "-inf",
/// "nan" for non-finite values. Significant(x, 9) == Short(x).
std::string Significant(double x, int digits);

}  // namespace ccert::reports::internal
