#include "analyzer/reformulation.h"

#include <map>
#include <utility>

namespace ccert::analyzer {

const std::vector<std::string>& ReformulationsOf(const std::string& builtin) {
  // F_P (eq 18–19) ignores braking: F_P' (eq 26–29) and the exact discrete F_P* do not.
  static const std::map<std::string, std::vector<std::string>> kKnown = {
      {"F_P", {"F_P'", "F_P*"}},
  };
  static const std::vector<std::string> kNone;
  const auto it = kKnown.find(builtin);
  return it == kKnown.end() ? kNone : it->second;
}

std::optional<constraints::ConstraintSet> Reformulate(
    const constraints::EStateSchema& schema,
    const std::vector<constraints::ConstraintSpec>& control_specs,
    const std::vector<constraints::ConstraintSpec>& estate_specs, const std::string& from,
    const std::string& to) {
  std::vector<constraints::ConstraintSpec> specs = control_specs;
  bool changed = false;
  for (constraints::ConstraintSpec& s : specs) {
    if (s.builtin != from) continue;
    if (s.name == from || s.name.empty()) s.name = to;
    s.builtin = to;
    changed = true;
  }
  if (!changed) return std::nullopt;
  auto compiled = constraints::CompileConstraints(schema, specs, estate_specs);
  if (!compiled.ok()) return std::nullopt;
  return std::move(*compiled.value);
}

}  // namespace ccert::analyzer
