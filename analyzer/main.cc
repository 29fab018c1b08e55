// The `ccert` command line. CLI11 is used here only (it costs ~7 s per including file).
// Exit codes (DESIGN.md §6): 0 valid / certified, 2 bad input or usage, 4 internal error.
// This is the one place that catches: an exception escaping a library is an internal error.
#include <exception>
#include <iostream>
#include <string>

// GCC 12 reports a false -Wnull-dereference inside std::string as inlined into CLI11's
// parser (only with optimisation); it is not in our code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>

#include "analyzer/lint.h"

namespace {

constexpr int kUsageError = 2;
constexpr int kInternalError = 4;

int Run(int argc, char** argv) {
  CLI::App app{
      "ccert: certifies offline that a reactive controller's constraint set is safe "
      "by construction (Rubrecht et al.)"};
  app.require_subcommand(1);

  std::string lint_case;
  CLI::App* lint = app.add_subcommand(
      "lint", "Load and validate a case file, then print the normalised problem");
  lint->add_option("CASE", lint_case, "case file (YAML, ccert: 1)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every other parse error is a usage error.
    const int code = app.exit(e);
    return code == 0 ? 0 : kUsageError;
  }
  if (lint->parsed()) return ccert::analyzer::RunLint(lint_case, std::cout, std::cerr);
  return kUsageError;
}

}  // namespace

#pragma GCC diagnostic pop

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "ccert: internal error: " << e.what() << "\n";
    return kInternalError;
  } catch (...) {
    std::cerr << "ccert: internal error: unknown exception\n";
    return kInternalError;
  }
}
