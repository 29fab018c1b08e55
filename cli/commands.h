// The subcommands of `ccert`, one file each: cli/check.cc, cli/lint.cc, cli/verify_cert.cc,
// cli/simulate.cc, cli/init.cc, cli/help_text.cc (completion, man).
// cli/main.cc parses the command line (CLI11, only there: it costs ~7 s per including file)
// into these option structs. cli/ is the one folder that wires analyzer/ and reports/
// together. Exit codes (DESIGN.md §6): 0 certified / valid, 1 a finding, 2 bad input or usage,
// 3 inconclusive, 4 internal error.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/verdict.h"
#include "constraints/case_file.h"
#include "model/diagnostics.h"
#include "reports/report_writer.h"

namespace ccert::cli {

/// `text` safe to print on a terminal: every control character but newline and tab (ESC,
/// carriage return, backspace, DEL, …) written as \xHH, so that a name in a case file cannot
/// move the cursor, recolour or rewrite what ccert prints. Everything else passes unchanged.
std::string TerminalSafe(std::string_view text);

/// `ccert check CASE [--report-dir DIR] [--format …] [--fail-on …] [budgets]`.
struct CheckCommand {
  std::string case_path;
  std::string report_dir;  // empty: no report is written
  std::vector<reports::ReportFormat> formats = reports::AllReportFormats();
  /// Overall verdicts that give their exit code (analyzer::ExitCodeOf); any other verdict
  /// exits 0. Bad input (2) and internal errors (4) are not verdicts and always give theirs.
  std::vector<analyzer::Verdict> fail_on = DefaultFailOn();
  analyzer::AnalysisOptions analysis;
  /// Progress on the error stream; unset: on, except with kQuiet. On a terminal (isatty(2))
  /// one line rewritten in place; otherwise (piped, a CI log) a line at most every
  /// kProgressLogInterval seconds, or every line with kVerbose.
  std::optional<bool> progress;
  enum class Verbosity { kQuiet, kNormal, kVerbose };
  /// kQuiet (--quiet): only the verdict line and errors; kVerbose (--verbose): every progress
  /// line, each on its own line.
  Verbosity verbosity = Verbosity::kNormal;
  /// --json: report.json on stdout (for jq); the summary and the closing line go to stderr,
  /// and no annotations are printed.
  bool json = false;
  /// --package-path: directories searched first for package:// URIs (then ROS_PACKAGE_PATH
  /// and AMENT_PREFIX_PATH).
  std::vector<std::string> package_path;
  /// --annotations: "github" prints GitHub Actions workflow commands (annotations) for the
  /// findings on stdout, "none" does not, "auto" (the default) does when GITHUB_ACTIONS=true.
  std::string annotations = "auto";

  /// incompatible, asb_required, invalid, inconclusive: every verdict that is not certified.
  static std::vector<analyzer::Verdict> DefaultFailOn();
};

/// Seconds between progress lines when stderr is not a terminal (CI logs).
inline constexpr double kProgressLogInterval = 10.0;

/// Parses a comma-separated --format list ("json,md"); repeats are ignored, order does not
/// matter (the formats are written in their canonical order). On an empty list or an unknown
/// name returns false with `error` naming the valid ones, and leaves `formats` untouched.
bool ParseReportFormats(std::string_view list, std::vector<reports::ReportFormat>* formats,
                        std::string* error);

/// Parses a comma-separated --fail-on list of verdict names ("incompatible,asb_required"), or
/// "none" for the empty list. On an empty list or an unknown name returns false with `error`
/// naming the valid ones.
bool ParseFailOn(std::string_view list, std::vector<analyzer::Verdict>* verdicts,
                 std::string* error);

/// Loads the case (bad input: every diagnostic on `err`, exit 2; warnings and notes of a
/// valid case are printed on `err` too), runs every analysis,
/// prints the summary on `out`, writes the report directory when one is given (every format
/// chosen, the witness CSVs and, when something was proved, certificate.txt: all or nothing)
/// and returns the exit code of the overall verdict narrowed by fail_on (4 when the report
/// cannot be written).
int RunCheck(const CheckCommand& command, std::ostream& out, std::ostream& err);

/// `ccert lint CASE…`: loads and validates each case in turn; a valid one: its normalised
/// problem (analyzer/lint.h) and "CASE: valid: …" on `out`; otherwise every diagnostic and
/// "CASE: N errors" on `err`. With several cases, one summary line for all of them ("lint: 3
/// case files: 2 valid, 1 with errors; 4 errors, 1 warning"), on `out` when every case is
/// valid, else on `err`. Returns the worst exit code: 0 when every case is valid, else 2.
int RunLint(const std::vector<std::string>& case_paths, std::ostream& out, std::ostream& err,
            const std::vector<std::string>& package_path = {},
            const std::string& annotations = "auto");
/// RunLint of one case.
int RunLint(const std::string& case_path, std::ostream& out, std::ostream& err,
            const std::vector<std::string>& package_path = {},
            const std::string& annotations = "auto");

/// Whether --annotations `choice` ("github", "none", "auto") prints GitHub annotations: "auto"
/// reads GITHUB_ACTIONS (set to "true" on GitHub's runners).
bool GithubAnnotationsOn(const std::string& choice);

/// One GitHub annotation per diagnostic (error, warning, notice for a note), at most
/// model::kMaxDiagnosticsShown of them.
std::string DiagnosticAnnotations(const model::Diagnostics& diagnostics);

/// `ccert simulate CASE [--out DIR] [--duration S] [--execution MODEL]`.
struct SimulateCommand {
  std::string case_path;
  std::string out_dir;             // empty: nothing is written
  std::optional<double> duration;  // [s]; unset: the task's
  /// How the simulated robot executes the controls; unset: the case's control.execution.
  std::optional<constraints::ExecutionModel> execution;
  std::vector<std::string> package_path;
  bool quiet = false;  // no progress lines
};

/// Loads the case (bad input, no task, a box initial set: diagnostics on `err`, exit 2), runs
/// the reference controller in closed loop (controller/simulator.h) with progress on `err`,
/// prints what the run showed on `out` and writes DIR/simulation.csv, simulation.html and the
/// SVG figures (each file replaced whole). One run is evidence, not a proof: returns 0 when
/// this run kept every position limit and e_c, 1 when it did not, 4 when a file cannot be
/// written.
int RunSimulate(const SimulateCommand& command, std::ostream& out, std::ostream& err);

/// `ccert init URDF [--joint-limits FILE] [--tip LINK] [--out FILE]`.
struct InitCommand {
  std::string urdf;          // the robot's URDF file
  std::string joint_limits;  // a MoveIt / ros2_control joint_limits.yaml, or empty
  std::string tip;           // the tip link: the active joints are those from the root to it
  std::string out;           // the case file to write; empty: stdout
  std::vector<std::string> package_path;  // --package-path, as for lint and check
};

/// Writes a commented starting case for the robot (cli/init.cc): limits from the URDF and the
/// joint-limits file (placeholders marked CHECK where neither gives one, e.g. acceleration
/// from a URDF alone), dt = 1 ms, the recommended constraint set {F_P', F_V, F_A} (and F_J
/// when every joint has a jerk limit), the initial state mid-range. The text is loaded back
/// before it is written, so it lints. Bad input (URDF, tip, joint-limits file): the located
/// diagnostics on `err` and 2.
int RunInit(const InitCommand& command, std::ostream& out, std::ostream& err);

/// One option of a command, as completion and the man page show it.
struct OptionSpec {
  std::vector<std::string> names;  // "-q", "--quiet"
  std::string help;
  bool takes_value = false;
  std::vector<std::string> choices;      // the values it accepts, when a fixed list
  bool file = false, directory = false;  // its value is a file or a directory path
};
struct PositionalSpec {
  std::string name, help;
};
/// The command line's description (filled from the CLI11 app in cli/main.cc): the app's own
/// options and one CommandSpec per visible subcommand.
struct CommandSpec {
  std::string name, help, version;
  std::vector<std::string> positionals;
  std::vector<PositionalSpec> positional_help;
  std::vector<std::string> positional_choices;  // e.g. `completion`'s shells
  std::vector<OptionSpec> options;
  std::vector<CommandSpec> subcommands;
};

/// `ccert completion bash`: a bash completion script for `app` (subcommands, their options,
/// option values from `choices`, file names for positionals). Deterministic.
std::string BashCompletion(const CommandSpec& app);

/// `ccert man`: the man page (roff, man(7)) of `app`: synopsis, every subcommand with its
/// arguments and options, exit status, environment. Deterministic (no date).
std::string ManPage(const CommandSpec& app);

/// `ccert verify-cert CASE CERTIFICATE` (analyzer/verify_cert.h): 0 valid and covering the
/// case, 1 invalid, 2 bad input, 3 valid but partial.
int RunVerifyCert(const std::string& case_path, const std::string& certificate_path,
                  std::ostream& out, std::ostream& err,
                  const std::vector<std::string>& package_path = {});

}  // namespace ccert::cli
