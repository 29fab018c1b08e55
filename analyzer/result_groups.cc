#include "analyzer/result_groups.h"

#include <cctype>
#include <string>
#include <string_view>
#include <vector>

namespace ccert::analyzer {

namespace {

bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

}  // namespace

std::string SubjectOf(std::string_view name) {
  const size_t open = name.find('(');
  if (open == std::string_view::npos || name.empty() || name.back() != ')') return "";
  return std::string(name.substr(open + 1, name.size() - open - 2));
}

std::string WithoutSubject(std::string_view text, std::string_view subject) {
  if (subject.empty()) return std::string(text);
  std::string out;
  size_t from = 0;
  for (size_t at = text.find(subject); at != std::string_view::npos;
       at = text.find(subject, at + 1)) {
    const size_t end = at + subject.size();
    if ((at > 0 && IsNameChar(text[at - 1])) || (end < text.size() && IsNameChar(text[end])))
      continue;
    out += text.substr(from, at - from);
    out += '\x01';
    from = end;
    at = end - 1;
  }
  out += text.substr(from);
  return out;
}

std::string ResultKey(const ResultText& r) {
  if (r.subject.empty()) return "";
  std::string key = std::string(r.kind) + "|" + std::string(r.verdict) + "|" +
                    std::string(r.evidence) + "|" + WithoutSubject(r.reason, r.subject);
  if (r.warnings != nullptr)
    for (const std::string& w : *r.warnings) key += "|w:" + WithoutSubject(w, r.subject);
  if (r.recommendations != nullptr)
    for (const std::string& c : *r.recommendations) key += "|r:" + WithoutSubject(c, r.subject);
  return key;
}

std::vector<ResultGroup> GroupConsecutive(const std::vector<std::string>& keys) {
  std::vector<ResultGroup> groups;
  for (size_t i = 0; i < keys.size();) {
    size_t end = i + 1;
    while (!keys[i].empty() && end < keys.size() && keys[end] == keys[i]) ++end;
    groups.push_back({i, end});
    i = end;
  }
  return groups;
}

std::string GroupLabel(const std::vector<std::string>& names, bool joints) {
  if (names.empty()) return "";
  if (names.size() == 1) return names.front();
  const std::string& first = names.front();
  std::string label = first.substr(0, first.find('(')) + "(";
  if (names.size() <= 3) {
    for (size_t k = 0; k < names.size(); ++k) label += (k == 0 ? "" : ", ") + SubjectOf(names[k]);
  } else {
    label += SubjectOf(first) + " … " + SubjectOf(names.back()) + ": " +
             std::to_string(names.size()) + (joints ? " joints" : "");
  }
  return label + ")";
}

}  // namespace ccert::analyzer
