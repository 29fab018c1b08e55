// The `ccert` command line: parses it (CLI11, used here only: it costs ~7 s per including
// file) into the option structs of cli/commands.h and runs the subcommand. Exit codes
// (DESIGN.md §6): 0 valid / certified, 1 a finding, 2 bad input or usage, 3 inconclusive,
// 4 internal error. This is the one place that catches: an exception escaping a library is
// an internal error.
#include <algorithm>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

// GCC 12 reports a false -Wnull-dereference inside std::string as inlined into CLI11's
// parser (only with optimisation); it is not in our code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>

#include "analyzer/check.h"
#include "cli/commands.h"
#include "model/spelling.h"
#include "reports/report_writer.h"

namespace {

constexpr int kUsageError = 2;
constexpr int kInternalError = 4;

// The long option names of `app` ("quiet", "report-dir"), without the dashes.
std::vector<std::string> LongNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options())
    for (const std::string& name : option->get_lnames()) names.push_back(name);
  return names;
}

// "Did you mean": a mistyped subcommand (`ccert chek`) or long option (`--quite`), found
// before CLI11 parses (it would say only "The following arguments were not expected"). Prints
// the error and returns true when the command line has one with a close name; otherwise
// leaves it to CLI11's message.
bool ReportMistypedName(const CLI::App& app, const std::vector<CLI::App*>& subcommands, int argc,
                        char** argv, std::ostream& err) {
  const CLI::App* current = &app;
  std::string where = "ccert";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") return false;  // the rest are positionals
    if (arg.rfind("--", 0) == 0) {
      const std::string name = arg.substr(2, arg.find('=') - 2);
      const std::vector<std::string> names = LongNames(*current);
      if (std::find(names.begin(), names.end(), name) != names.end()) continue;
      const std::optional<std::string> closest = ccert::model::ClosestName(
          name, std::vector<std::string_view>(names.begin(), names.end()));
      if (!closest) return false;
      err << where << ": error: unknown option '--" << ccert::cli::TerminalSafe(name)
          << "'; did you mean '--" << *closest << "'?\nRun with --help for more information.\n";
      return true;
    }
    if (current != &app || arg.rfind('-', 0) == 0) continue;
    std::vector<std::string_view> names;
    for (const CLI::App* sub : subcommands) {
      if (sub->get_name() == arg) current = sub;
      names.push_back(sub->get_name());
    }
    if (current != &app) {
      where = "ccert " + arg;
      continue;
    }
    const std::string suggestion = ccert::model::DidYouMean(arg, names);
    if (suggestion.empty()) return false;
    err << "ccert: error: unknown command '" << ccert::cli::TerminalSafe(arg) << "'; " << suggestion
        << "\nRun with --help for more information.\n";
    return true;
  }
  return false;
}

// The options of `app` as completion and the man page show them; the choices of the options
// that have a fixed list, and which take file or directory paths, by long name.
std::vector<ccert::cli::OptionSpec> OptionsOf(const CLI::App& app) {
  std::vector<ccert::cli::OptionSpec> options;
  for (const CLI::Option* o : app.get_options()) {
    if (!o->nonpositional()) continue;
    ccert::cli::OptionSpec spec;
    for (const std::string& n : o->get_snames()) spec.names.push_back("-" + n);
    for (const std::string& n : o->get_lnames()) spec.names.push_back("--" + n);
    spec.help = o->get_description();
    spec.takes_value = o->get_items_expected_min() > 0;  // flags expect 0 items
    const std::vector<std::string>& l = o->get_lnames();
    const auto named = [&](const char* name) {
      return std::find(l.begin(), l.end(), name) != l.end();
    };
    if (named("annotations")) spec.choices = {"auto", "github", "none"};
    if (named("format")) spec.choices = {"json", "md", "html", "junit", "json,md,html,junit"};
    spec.directory = named("report-dir") || named("package-path");
    spec.file = named("joint-limits") || named("out");
    options.push_back(spec);
  }
  return options;
}

ccert::cli::CommandSpec SpecOf(const CLI::App& app, const std::vector<CLI::App*>& subcommands) {
  ccert::cli::CommandSpec spec;
  spec.name = "ccert";
  spec.help = app.get_description();
  spec.version = std::string("ccert ") + ccert::analyzer::CcertVersion();
  spec.options = OptionsOf(app);
  for (const CLI::App* sub : subcommands) {
    if (sub->get_group().empty()) continue;  // hidden
    ccert::cli::CommandSpec c;
    c.name = sub->get_name();
    c.help = sub->get_description();
    for (const CLI::Option* o : sub->get_options()) {
      if (o->nonpositional()) continue;
      c.positionals.push_back(o->get_name());
      c.positional_help.push_back({o->get_name(), o->get_description()});
    }
    if (c.name == "completion") c.positional_choices = {"bash"};
    c.options = OptionsOf(*sub);
    spec.subcommands.push_back(std::move(c));
  }
  return spec;
}

int Run(int argc, char** argv) {
  CLI::App app{
      "ccert: certifies offline that a reactive controller's constraint set is safe "
      "by construction (Rubrecht et al.)"};
  app.set_version_flag("--version", std::string("ccert ") + ccert::analyzer::CcertVersion());
  app.require_subcommand(1);

  std::vector<std::string> lint_cases;
  CLI::App* lint = app.add_subcommand(
      "lint",
      "Load and validate case files, then print each normalised problem (exit 2 when any has "
      "an error)");
  lint->add_option("CASE", lint_cases, "case files (YAML, ccert: 1), one or more")->required();
  // --package-path DIR, repeatable, one directory each time (so that it never takes CASE).
  const char* package_path_help =
      "directory searched first for package:// URIs of the robot and its meshes (repeatable; "
      "then ROS_PACKAGE_PATH and AMENT_PREFIX_PATH)";
  std::vector<std::string> lint_package_path, verify_package_path;
  lint->add_option("--package-path", lint_package_path, package_path_help)
      ->type_size(1)
      ->allow_extra_args(false);
  const char* annotations_help =
      "GitHub Actions annotations of the findings on stdout: github, none, or auto (github when "
      "GITHUB_ACTIONS=true)";
  std::string lint_annotations = "auto";
  lint->add_option("--annotations", lint_annotations, annotations_help)
      ->check(CLI::IsMember({"auto", "github", "none"}))
      ->capture_default_str();

  ccert::cli::CheckCommand check_options;
  CLI::App* check = app.add_subcommand(
      "check", "Run every analysis the case asks for and write the report (exit code: verdict)");
  check->add_option("CASE", check_options.case_path, "case file (YAML, ccert: 1)")->required();
  check->add_option("--package-path", check_options.package_path, package_path_help)
      ->type_size(1)
      ->allow_extra_args(false);
  bool check_quiet = false, check_verbose = false;
  CLI::Option* quiet = check->add_flag("-q,--quiet", check_quiet,
                                       "print only the verdict line (and errors); no progress");
  check
      ->add_flag("-v,--verbose", check_verbose,
                 "every progress line on stderr, one per line (also on a terminal)")
      ->excludes(quiet);
  check->add_flag("--json", check_options.json,
                  "print report.json on stdout (the summary goes to stderr)");
  check->add_option("--annotations", check_options.annotations, annotations_help)
      ->check(CLI::IsMember({"auto", "github", "none"}))
      ->capture_default_str();
  CLI::Option* report_dir =
      check->add_option("--report-dir", check_options.report_dir,
                        "directory for the report files (created if missing): report.json, "
                        "report.md, report.html, junit.xml, witness_<joint>.csv");
  std::string formats = "json,md,html,junit";
  check
      ->add_option("--format", formats,
                   "comma-separated report files to write: json, md, html, junit (witness CSVs "
                   "are always written)")
      ->capture_default_str()
      ->needs(report_dir);
  std::string fail_on = "incompatible,asb_required,invalid,inconclusive";
  check
      ->add_option("--fail-on", fail_on,
                   "comma-separated verdicts that exit non-zero (with their exit code), or none; "
                   "other verdicts exit 0")
      ->capture_default_str();
  check
      ->add_option("--time-budget", check_options.analysis.time_budget_s,
                   "wall-clock budget [s]; when exhausted the verdict is inconclusive")
      ->check(CLI::PositiveNumber);
  check
      ->add_option("--max-boxes", check_options.analysis.max_boxes,
                   "boxes per proof obligation; when exhausted the verdict is inconclusive (the "
                   "same on every machine, unlike --time-budget)")
      ->check(CLI::Range(1L, 1'000'000'000L));
  check->add_option("--max-k", check_options.analysis.max_k, "largest k of the k-induction")
      ->check(CLI::Range(1, ccert::analyzer::AnalysisOptions::kMaxK));
  check
      ->add_option("--bmc-depth", check_options.analysis.bmc_depth,
                   "longest witness searched [steps]; default: from each joint's limits and "
                   "period (crossing its range at the slowest speed, then braking; twice that, "
                   "at least 4000)")
      ->check(CLI::Range(1, 1000000));

  std::string verify_case, verify_certificate;
  CLI::App* verify = app.add_subcommand(
      "verify-cert",
      "Re-check a proof certificate written by `ccert check` against its case, without "
      "searching (exit 0 valid and complete, 1 invalid, 3 valid but partial)");
  verify->add_option("CASE", verify_case, "case file (YAML, ccert: 1)")->required();
  verify->add_option("CERTIFICATE", verify_certificate, "certificate.txt from a report directory")
      ->required();
  verify->add_option("--package-path", verify_package_path, package_path_help)
      ->type_size(1)
      ->allow_extra_args(false);

  ccert::cli::SimulateCommand simulate_options;
  CLI::App* simulate = app.add_subcommand(
      "simulate",
      "Run the reference online controller in closed loop on the case's task: time series "
      "(CSV), figures (SVG) and an HTML page (exit 1 when the run passed a limit or e_c)");
  simulate->add_option("CASE", simulate_options.case_path, "case file with a task: section")
      ->required();
  simulate->add_option("--out", simulate_options.out_dir,
                       "directory for simulation.csv, simulation.html and the figures");
  simulate
      ->add_option("--duration", simulate_options.duration,
                   "simulated time [s] (default: the task's last `until`)")
      ->check(CLI::PositiveNumber);
  std::string simulate_execution;
  simulate
      ->add_option("--execution", simulate_execution,
                   "how the simulated robot executes the controls (default: the case's "
                   "control.execution; the controller always predicts with the case's)")
      ->check(CLI::IsMember({"exact", "zoh_velocity", "linear_ramp"}));
  simulate->add_option("--package-path", simulate_options.package_path, package_path_help)
      ->type_size(1)
      ->allow_extra_args(false);
  simulate->add_flag("-q,--quiet", simulate_options.quiet, "no progress lines");

  ccert::cli::InitCommand init_options;
  CLI::App* init = app.add_subcommand(
      "init",
      "Write a commented starting case for a robot: its limits from the URDF (and a "
      "joint_limits.yaml), the recommended constraint set; on stdout unless --out");
  init->add_option("URDF", init_options.urdf, "the robot's URDF file")->required();
  init->add_option("--joint-limits", init_options.joint_limits,
                   "MoveIt / ros2_control joint_limits.yaml: its limits (acceleration, jerk) "
                   "refine the URDF's; the case reads it with limits.from");
  init->add_option("--tip", init_options.tip,
                   "tip link: the active joints are the movable joints from the root to it "
                   "(needed when the robot branches)");
  init->add_option("--out", init_options.out, "the case file to write (default: stdout)");
  init->add_option("--package-path", init_options.package_path, package_path_help)
      ->type_size(1)
      ->allow_extra_args(false);

  std::string shell;
  CLI::App* completion =
      app.add_subcommand("completion",
                         "Print a shell completion script: ccert completion bash > "
                         "/etc/bash_completion.d/ccert, or source <(ccert completion bash)");
  completion->add_option("SHELL", shell, "the shell (bash)")
      ->required()
      ->check(CLI::IsMember({"bash"}));
  // Hidden (no group): the man page, for packagers (ccert man > ccert.1).
  CLI::App* man = app.add_subcommand("man", "Print the man page (roff) built from this help");
  man->group("");

  // In the order of --help.
  const std::vector<CLI::App*> subcommands = {lint, check, verify, simulate, init, completion, man};
  if (ReportMistypedName(app, subcommands, argc, argv, std::cerr)) return kUsageError;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every other parse error is a usage error.
    const int code = app.exit(e);
    return code == 0 ? 0 : kUsageError;
  }
  if (lint->parsed())
    return ccert::cli::RunLint(lint_cases, std::cout, std::cerr, lint_package_path,
                               lint_annotations);
  if (verify->parsed()) {
    return ccert::cli::RunVerifyCert(verify_case, verify_certificate, std::cout, std::cerr,
                                     verify_package_path);
  }
  if (simulate->parsed()) {
    for (auto model : {ccert::constraints::ExecutionModel::kExact,
                       ccert::constraints::ExecutionModel::kZohVelocity,
                       ccert::constraints::ExecutionModel::kLinearRamp})
      if (simulate_execution == ccert::constraints::ExecutionModelName(model))
        simulate_options.execution = model;
    return ccert::cli::RunSimulate(simulate_options, std::cout, std::cerr);
  }
  if (init->parsed()) return ccert::cli::RunInit(init_options, std::cout, std::cerr);
  if (completion->parsed()) {
    std::cout << ccert::cli::BashCompletion(SpecOf(app, subcommands));
    return 0;
  }
  if (man->parsed()) {
    std::cout << ccert::cli::ManPage(SpecOf(app, subcommands));
    return 0;
  }
  if (check->parsed()) {
    std::string error;
    if (!ccert::cli::ParseReportFormats(formats, &check_options.formats, &error) ||
        !ccert::cli::ParseFailOn(fail_on, &check_options.fail_on, &error)) {
      std::cerr << "ccert check: error: " << error << "\n";
      return kUsageError;
    }
    using Verbosity = ccert::cli::CheckCommand::Verbosity;
    check_options.verbosity = check_quiet     ? Verbosity::kQuiet
                              : check_verbose ? Verbosity::kVerbose
                                              : Verbosity::kNormal;
    return ccert::cli::RunCheck(check_options, std::cout, std::cerr);
  }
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
