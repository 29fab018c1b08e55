// Loads a case of cases/ for the coupled-analysis tests (the file must load without error).
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "constraints/case_file.h"

namespace ccert::reachability::testing {

inline constraints::Case LoadBundledCase(const std::string& file) {
  auto loaded = constraints::LoadCaseFile(std::string(CCERT_SOURCE_DIR) + "/cases/" + file);
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  return std::move(*loaded.value);
}

}  // namespace ccert::reachability::testing
