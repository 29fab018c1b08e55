// GitHub Actions workflow commands (`::error file=F,line=L,title=T::MESSAGE`) for a report or
// for load diagnostics, so that findings appear as annotations on the changed lines of a pull
// request. `ccert check` and `ccert lint` print them on stdout when GITHUB_ACTIONS=true or with
// `--annotations github` (docs/ci.md). Rendered from report.json. Standard library only here.
#pragma once

#include <string>
#include <string_view>

namespace ccert::reports {

/// One workflow command: `level` is "error", "warning" or "notice"; `file` (may be empty),
/// `line` and `column` (0: not given) locate it. Properties and message are escaped as GitHub
/// requires (% CR LF in both; also : and , in properties), so no text can end the command early
/// or start another. Ends with a newline.
std::string GithubAnnotation(std::string_view level, std::string_view file, int line, int column,
                             std::string_view title, std::string_view message);

/// The annotations of a report: per analysis, an `error` for a finding (incompatible,
/// asb_required, invalid) and a `warning` for inconclusive, at the first conflicting row's
/// line in the case file (else the case file, no line), titled "ccert: NAME VERDICT", with the
/// reason and the recommendations; a `warning` when rows were not analysed; and one line for
/// the overall verdict (`notice` when certified, else `error`/`warning` as above). Certified
/// analyses give none. Deterministic. Throws std::invalid_argument when `report_json` is not a
/// ccert report.
std::string RenderGithubAnnotations(std::string_view report_json);

}  // namespace ccert::reports
