#include "reports/github_annotations.h"

#include <string>
#include <string_view>
#include <vector>

#include "reports/internal/report_view.h"

namespace ccert::reports {
namespace {

using internal::Json;

// GitHub's escaping of a workflow command's message (data) and, with `property`, of a
// property value.
std::string Escape(std::string_view text, bool property) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '%':
        out += "%25";
        break;
      case '\r':
        out += "%0D";
        break;
      case '\n':
        out += "%0A";
        break;
      case ':':
        out += property ? "%3A" : ":";
        break;
      case ',':
        out += property ? "%2C" : ",";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const char* LevelOf(std::string_view verdict) {
  switch (internal::GroupOf(verdict)) {
    case internal::VerdictGroup::kCertified:
      return "notice";
    case internal::VerdictGroup::kFinding:
      return "error";
    default:
      return "warning";
  }
}

}  // namespace

std::string GithubAnnotation(std::string_view level, std::string_view file, int line, int column,
                             std::string_view title, std::string_view message) {
  std::string out = "::" + std::string(level);
  std::vector<std::string> properties;
  if (!file.empty()) properties.push_back("file=" + Escape(file, true));
  if (!file.empty() && line > 0) properties.push_back("line=" + std::to_string(line));
  if (!file.empty() && line > 0 && column > 0)
    properties.push_back("col=" + std::to_string(column));
  if (!title.empty()) properties.push_back("title=" + Escape(title, true));
  for (size_t i = 0; i < properties.size(); ++i) out += (i == 0 ? " " : ",") + properties[i];
  return out + "::" + Escape(message, false) + "\n";
}

std::string RenderGithubAnnotations(std::string_view report_json) {
  const Json report = internal::ParseReport(report_json);
  const std::string case_file = internal::String(report, "case_file");
  const std::string case_name = internal::String(report, "case", "case");
  std::string out;
  for (const Json& a : internal::Array(report, "analyses")) {
    const std::string verdict = internal::String(a, "verdict", "unknown");
    if (internal::GroupOf(verdict) == internal::VerdictGroup::kCertified) continue;
    std::string message = verdict + ": " + internal::String(a, "reason");
    for (const std::string& r : internal::Strings(a, "recommendations"))
      message += "\nrecommendation: " + r;
    const internal::Location at = internal::LocationOf(a, case_file);
    out += GithubAnnotation(LevelOf(verdict), at.file, at.line, at.column,
                            "ccert: " + internal::String(a, "name", "analysis") + " " + verdict,
                            message);
  }
  const std::vector<std::string> not_analysed = internal::Strings(report, "not_analysed");
  if (!not_analysed.empty()) {
    std::string message = std::to_string(not_analysed.size()) +
                          " constraint rows were not analysed (the verdict cannot be certified):";
    for (const std::string& n : not_analysed) message += "\n" + n;
    out += GithubAnnotation("warning", case_file, 0, 0, "ccert: " + case_name + " not analysed",
                            message);
  }
  const std::string verdict = internal::String(report, "verdict", "unknown");
  out += GithubAnnotation(LevelOf(verdict), case_file, 0, 0, "ccert: " + case_name + " " + verdict,
                          verdict + ": " + internal::String(report, "reason"));
  return out;
}

}  // namespace ccert::reports
