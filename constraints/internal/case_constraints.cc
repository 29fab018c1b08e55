// `estate_constraints:` and `control_constraints:` of a case file, read into
// ConstraintSpecs (compiled later by CompileConstraints). The checks of built-ins, joints
// and pairs are worded once, in builtin_checks.h.
#include <algorithm>
#include <set>

#include "constraints/internal/builtin_checks.h"
#include "constraints/internal/case_loader.h"
#include "constraints/prelude.h"

namespace ccert::constraints::internal {

using model::Quoted;

namespace {

// `for_each:` of a user constraint.
const char* ForEachName(ForEach for_each) {
  switch (for_each) {
    case ForEach::kNone:
      return "none";
    case ForEach::kJoint:
      return "joint";
    case ForEach::kPair:
      return "pair";
  }
  return "none";
}

}  // namespace

bool CaseLoader::Check(const Value& at, const std::string& path, const std::string& error) const {
  if (error.empty()) return true;
  Error(at, path + ": " + error);
  return false;
}

bool CaseLoader::ReadConstraints(const Value& value, bool control, const Case& c,
                                 std::vector<ConstraintSpec>* out) {
  auto items = ReadSequence(source_, value);
  if (!items) return false;
  if (items->empty()) {
    Error(value, value.path + " must list at least one constraint");
    return false;
  }
  const ConstraintKind kind = control ? ConstraintKind::kControl : ConstraintKind::kEState;
  bool ok = true;
  std::set<std::string> user_names;
  for (const Value& item : *items) {
    std::optional<ConstraintSpec> spec = ReadConstraint(item, value, kind, c, &user_names);
    ok = ok && spec.has_value();
    if (spec) out->push_back(std::move(*spec));
  }
  return ok;
}

std::optional<ConstraintSpec> CaseLoader::ReadConstraint(const Value& item, const Value& list,
                                                         ConstraintKind kind, const Case& c,
                                                         std::set<std::string>* user_names) {
  const MapReader map(
      source_, item,
      {"name", "builtin", "expression", "when", "for_each", "joints", "pairs", "params"});
  if (!map.ok()) return std::nullopt;
  ConstraintSpec spec;
  spec.where = source_.Where(item.mark);
  std::optional<Value> builtin = map.Optional("builtin");
  std::optional<Value> expression = map.Optional("expression");
  if (builtin.has_value() == expression.has_value()) {
    Error(item, item.path + " must have exactly one of 'builtin' (" + BuiltinNames(kind) +
                    ") or 'expression' (a user constraint)");
    return std::nullopt;
  }
  bool ok = true;
  if (auto name = map.Optional("name")) {
    auto text = ReadString(source_, *name);
    ok = ok && text.has_value();
    if (text) spec.name = *text;
  }
  const Builtin* info = nullptr;
  if (builtin) {
    info = ReadBuiltinName(*builtin, kind);
    if (info == nullptr) return std::nullopt;
    spec.builtin = std::string(info->name);
    if (spec.name.empty()) spec.name = spec.builtin;
    spec.for_each = info->for_each;
    ok = CheckBuiltinUse(map, *builtin, *info, c.schema) && ok;
  } else {
    ok = ReadUserConstraint(map, list, *expression, &spec, user_names) && ok;
  }
  if (auto joints = map.Optional("joints")) {
    ok = ReadJointSubset(item, *joints, c.schema, &spec) && ok;
  }
  if (auto pairs = map.Optional("pairs")) {
    ok = ReadPairSubset(item, *pairs, c.schema, &spec) && ok;
  }
  if (info != nullptr) ok = ReadBuiltinParams(map, *builtin, *info, c, &spec) && ok;
  if (!ok) return std::nullopt;
  return spec;
}

const Builtin* CaseLoader::ReadBuiltinName(const Value& builtin, ConstraintKind kind) {
  auto name = ReadString(source_, builtin);
  if (!name) return nullptr;
  std::string error;
  const Builtin* info = LookUpBuiltin(*name, kind, &error);
  if (info == nullptr) Check(builtin, builtin.path, error);
  return info;
}

bool CaseLoader::CheckBuiltinUse(const MapReader& map, const Value& builtin, const Builtin& info,
                                 const EStateSchema& schema) {
  bool ok = true;
  for (const char* key : {"for_each", "when"}) {
    if (auto v = map.Optional(key))
      ok = Check(*v, map.self().path, UserOnlyKeyError(key, info)) && ok;
  }
  ok = Check(builtin, builtin.path, JerkLimitsError(info, schema)) && ok;
  if (environment_ok_) ok = Check(builtin, builtin.path, NoPairsError(info, schema)) && ok;
  return ok;
}

bool CaseLoader::ReadUserConstraint(const MapReader& map, const Value& list,
                                    const Value& expression, ConstraintSpec* spec,
                                    std::set<std::string>* user_names) {
  bool ok = true;
  if (spec->name.empty()) {
    map.Required("name");
    ok = false;
  } else if (!user_names->insert(spec->name).second) {
    Error(*map.Optional("name"),
          "duplicate constraint name " + Quoted(spec->name) + " in " + list.path);
    ok = false;
  }
  ok = ReadConstraintText(expression, &spec->expression) && ok;
  if (auto when = map.Optional("when")) ok = ReadConstraintText(*when, &spec->when) && ok;
  if (auto for_each = map.Required("for_each")) {
    ok = Store(ReadEnum(source_, *for_each, {ForEach::kJoint, ForEach::kPair, ForEach::kNone},
                        ForEachName),
               &spec->for_each) &&
         ok;
  } else {
    ok = false;
  }
  if (auto params = map.Optional("params")) {
    Error(*params, map.self().path +
                       ": 'params' is for built-ins; a user constraint uses the "
                       "case's params by name");
    ok = false;
  }
  return ok;
}

bool CaseLoader::ReadConstraintText(const Value& value, SourceText* out) {
  *out = ReadSourceText(source_, value);
  if (value.node.IsScalar() && !out->text.empty()) return true;
  Error(value, value.path + " must be a non-empty string, got " + DescribeNode(value.node));
  return false;
}

bool CaseLoader::ReadJointSubset(const Value& item, const Value& joints, const EStateSchema& schema,
                                 ConstraintSpec* spec) {
  if (!Check(joints, item.path, JointsKeyError(spec->name, spec->for_each))) return false;
  auto names = ReadStrings(source_, joints);
  if (!names) return false;
  auto elements = ReadSequence(source_, joints);
  bool ok = true;
  for (size_t i = 0; i < names->size(); ++i) {
    const Value& element = (*elements)[i];
    ok = Check(element, element.path, UnknownJointError((*names)[i], schema)) && ok;
  }
  spec->joints = *names;
  return ok;
}

bool CaseLoader::ReadPairSubset(const Value& item, const Value& pairs, const EStateSchema& schema,
                                ConstraintSpec* spec) {
  if (!Check(pairs, item.path, PairsKeyError(spec->name, spec->for_each))) return false;
  auto elements = ReadSequence(source_, pairs);
  if (!elements) return false;
  bool ok = true;
  for (const Value& element : *elements) {
    auto names = ReadStrings(source_, element);
    if (!names || names->size() != 2) {
      if (names) {
        Error(element, element.path + " must be [link, obstacle], got " +
                           std::to_string(names->size()) + " names");
      }
      ok = false;
      continue;
    }
    const std::string& link = (*names)[0];
    const std::string& obstacle = (*names)[1];
    auto sub = ReadSequence(source_, element);
    const bool link_ok = Check((*sub)[0], (*sub)[0].path, UnknownLinkError(link, schema));
    const bool obstacle_ok =
        Check((*sub)[1], (*sub)[1].path, UnknownObstacleError(obstacle, schema));
    ok = ok && link_ok && obstacle_ok;
    spec->pairs.push_back({link, obstacle});
  }
  return ok;
}

bool CaseLoader::ReadBuiltinParams(const MapReader& map, const Value& builtin, const Builtin& info,
                                   const Case& c, ConstraintSpec* spec) {
  bool ok = true;
  if (auto params = map.Optional("params")) {
    for (const auto& [name, entry] : ReadNamedEntries(source_, *params)) {
      if (!Check(entry, entry.path, UnknownParameterError(info, name))) {
        ok = false;
        continue;
      }
      auto number = ReadNumber(source_, entry);
      if (!number) {
        ok = false;
        continue;
      }
      spec->params.push_back({name, *number});
    }
    if (!params->node.IsMap()) ok = false;
  }
  // Missing parameters: the damper ones (F_C) come from asb.damper.
  if (c.asb.damper) {
    for (std::string_view key : info.params) {
      const bool given = std::any_of(spec->params.begin(), spec->params.end(),
                                     [&](const auto& p) { return p.first == key; });
      if (given || !IsDamperParameter(key)) continue;
      const DamperParameters& d = *c.asb.damper;
      spec->params.push_back({std::string(key), key == "a" ? d.a : key == "d_s" ? d.d_s : d.d_i});
    }
  }
  return Check(builtin, builtin.path, MissingParametersError(info, spec->params)) && ok;
}

}  // namespace ccert::constraints::internal
