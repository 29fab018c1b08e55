// The one rule by which every human report (the terminal summary of analyzer/check.cc, report.md
// and report.html of reports/) prints consecutive analyses with the same result once: the
// subject of a per-joint (or per-pair) analysis, its result with that subject taken out, runs
// of equal keys, and the label of such a group. Plain strings and the standard library only,
// so reports/ may include it beside analyzer/verdict.h (it knows nothing of report.json).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ccert::analyzer {

/// The subject of a per-joint (or per-pair) analysis: the text between the parentheses of
/// "kind(subject)", e.g. "j3" of "joint_compatibility(j3)"; empty when the name has none.
std::string SubjectOf(std::string_view name);

/// `text` with every whole-word occurrence of `subject` replaced by one mark (a word ends
/// where a character is not a letter, digit or '_'), so "F_P(j1, upper)" for j1 and
/// "F_P(j2, upper)" for j2 read the same; `text` itself when `subject` is empty.
std::string WithoutSubject(std::string_view text, std::string_view subject);

/// What an analysis says, as its report names it: report.json's "kind", "verdict",
/// "evidence", "reason", "warnings" and "recommendations", and its subject (SubjectOf).
struct ResultText {
  std::string_view kind, verdict, evidence, reason;
  const std::vector<std::string>* warnings = nullptr;         // null: none
  const std::vector<std::string>* recommendations = nullptr;  // null: none
  std::string_view subject;
};

/// The result of `r` with its subject taken out: two joints with the same problem and the same
/// result have the same key. Empty when `r` has no subject (such an analysis is never grouped).
std::string ResultKey(const ResultText& r);

/// A run of consecutive analyses with the same result: [first, end) of the report's order.
struct ResultGroup {
  size_t first = 0, end = 0;
  size_t size() const { return end - first; }
};

/// The runs of equal, non-empty `keys`, in order; an empty key is a group of its own. Every
/// index is in exactly one group.
std::vector<ResultGroup> GroupConsecutive(const std::vector<std::string>& keys);

/// The name of a group of analyses `names` (in order, all of one kind): the name itself for
/// one; "kind(a, b)" or "kind(a, b, c)" for two or three; "kind(a … z: N joints)" for more
/// ("N joints" when `joints`, else "N").
std::string GroupLabel(const std::vector<std::string>& names, bool joints);

}  // namespace ccert::analyzer
