// libFuzzer target for the case-file loader: arbitrary bytes (and, seeded with cases/*.yaml,
// mutated cases) go through LoadCaseString. Nothing may crash, hang or leak, and the
// result must be consistent: a value exactly when there is no error, a message for every
// failure. Files the input references resolve against the bundled cases/ folder. Inputs up
// to 64 KB (run with -max_len=65536: libFuzzer's default of 4 KB is too small for a case
// with long inline constraints).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "constraints/case_file.h"

#ifndef CCERT_SOURCE_DIR
#define CCERT_SOURCE_DIR "."
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (std::size_t{1} << 16)) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const ccert::model::LoadResult<ccert::constraints::Case> result =
      ccert::constraints::LoadCaseString(text, CCERT_SOURCE_DIR "/cases/fuzz.yaml");
  if (result.ok() != result.value.has_value()) std::abort();
  if (!result.ok() && !result.diagnostics.has_errors()) std::abort();
  for (const ccert::model::Diagnostic& d : result.diagnostics.items()) {
    if (d.message.empty()) std::abort();
  }
  const std::string formatted = result.diagnostics.Format();
  if (!result.ok() && formatted.empty()) std::abort();
  return 0;
}
