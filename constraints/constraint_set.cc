#include "constraints/constraint_set.h"

#include <algorithm>
#include <set>
#include <utility>

#include "constraints/internal/builtin_checks.h"
#include "constraints/internal/dsl_binder.h"
#include "constraints/internal/dsl_ir.h"
#include "constraints/internal/dsl_parser.h"
#include "constraints/prelude.h"

namespace ccert::constraints {

using internal::BindContext;
using internal::BindError;
using internal::Inequality;
using internal::IrNode;
using internal::IrPtr;
using internal::SyntaxError;

const char* TruthName(Truth truth) {
  switch (truth) {
    case Truth::kFalse:
      return "false";
    case Truth::kTrue:
      return "true";
    case Truth::kUnknown:
      return "unknown";
  }
  return "unknown";
}

const char* RowSideName(RowSide side) {
  switch (side) {
    case RowSide::kSingle:
      return "single";
    case RowSide::kUpper:
      return "upper";
    case RowSide::kLower:
      return "lower";
  }
  return "single";
}

struct ConstraintSet::Trees {
  std::vector<IrPtr> row_g, row_guard, check_g, check_guard;
};

ConstraintSet::ConstraintSet() : trees_(std::make_unique<Trees>()) {}
ConstraintSet::~ConstraintSet() = default;
ConstraintSet::ConstraintSet(const ConstraintSet& other)
    : num_joints_(other.num_joints_),
      num_pairs_(other.num_pairs_),
      rows_(other.rows_),
      checks_(other.checks_),
      store_(other.store_),
      row_programs_(other.row_programs_),
      check_programs_(other.check_programs_),
      coefficients_(other.coefficients_),
      trees_(std::make_unique<Trees>(*other.trees_)) {}
ConstraintSet& ConstraintSet::operator=(const ConstraintSet& other) {
  if (this != &other) *this = ConstraintSet(other);
  return *this;
}
ConstraintSet::ConstraintSet(ConstraintSet&&) noexcept = default;
ConstraintSet& ConstraintSet::operator=(ConstraintSet&&) noexcept = default;

namespace {

// Whether the guard h ≤ 0 holds at σ (true when there is no guard).
bool GuardHolds(const IrPtr& guard, const EStateView<double>& sigma) {
  double loop_vars[kMaxLoopSlots] = {};
  return !guard || internal::EvaluateTree(guard, sigma, {}, loop_vars) <= 0.0;
}

}  // namespace

ConstraintSet::DirectValue ConstraintSet::EvaluateRowDirect(int row,
                                                            const EStateView<double>& sigma,
                                                            std::span<const double> u) const {
  DirectValue v;
  double loop_vars[kMaxLoopSlots] = {};
  v.active = GuardHolds(trees_->row_guard[static_cast<size_t>(row)], sigma);
  v.residual = internal::EvaluateTree(trees_->row_g[static_cast<size_t>(row)], sigma, u, loop_vars);
  return v;
}

ConstraintSet::DirectValue ConstraintSet::EvaluateCheckDirect(
    int check, const EStateView<double>& sigma) const {
  DirectValue v;
  double loop_vars[kMaxLoopSlots] = {};
  v.active = GuardHolds(trees_->check_guard[static_cast<size_t>(check)], sigma);
  v.residual =
      internal::EvaluateTree(trees_->check_g[static_cast<size_t>(check)], sigma, {}, loop_vars);
  return v;
}

std::string ConstraintSet::Describe() const {
  std::string out;
  const auto block = [&](const RowInfo& r, const char* kind) {
    const std::string file = r.where.file.empty() ? std::string("<input>") : r.where.file;
    out += file + ":" + std::to_string(r.where.line) + ":" + std::to_string(r.where.column) + ": " +
           kind + " " + r.label;
    if (!r.builtin.empty()) {
      out += " [built-in " + r.builtin;
      if (!r.equation.empty()) out += ", eq " + r.equation;
      out += "]: " + r.description;
    }
    out += "\n    " + r.expanded + "\n";
    if (!r.guard.empty()) out += "    when " + r.guard + "\n";
  };
  for (const RowInfo& r : rows_) block(r, "control");
  for (const RowInfo& r : checks_) block(r, "e-state");
  return out;
}

namespace {

// Where the text of one inequality comes from, to turn byte offsets into diagnostics.
struct TextOrigin {
  const SourceText* text = nullptr;  // user text; nullptr for a built-in's prelude text
  const ConstraintSpec* spec = nullptr;
  std::string builtin;  // built-in name when text == nullptr
};

void Report(model::Diagnostics* diagnostics, const TextOrigin& origin, int offset,
            const std::string& message) {
  if (!origin.text) {
    diagnostics->Error(origin.spec->where, "in built-in `" + origin.builtin + "`: " + message);
    return;
  }
  const SourceText& st = *origin.text;
  model::SourceLocation where = st.where;
  std::string line = st.source_line;
  const std::string& s = st.text;
  const size_t clamped = std::min(static_cast<size_t>(std::max(offset, 0)), s.size());
  const size_t newline = s.rfind('\n', clamped == 0 ? 0 : clamped - 1);
  if (newline == std::string::npos || clamped == 0) {
    if (where.column > 0) where.column += static_cast<int>(clamped);
  } else {
    // Multi-line text: count lines; the column is relative to the text's own line.
    const int lines =
        static_cast<int>(std::count(s.begin(), s.begin() + static_cast<long>(clamped), '\n'));
    if (where.line > 0) where.line += lines;
    where.column = static_cast<int>(clamped - newline);
    const size_t end = s.find('\n', newline + 1);
    line = s.substr(newline + 1, end == std::string::npos ? std::string::npos : end - newline - 1);
  }
  diagnostics->Error(where, message, line);
}

std::string Slice(const std::string& text, const IrNode& node) {
  if (node.begin < 0 || node.end < node.begin || static_cast<size_t>(node.end) > text.size())
    return "?";
  return text.substr(static_cast<size_t>(node.begin), static_cast<size_t>(node.end - node.begin));
}

struct Instance {
  int joint = -1, pair = -1;
};

// g = lhs - rhs for `lhs <= rhs` (rhs - lhs for `>=`), folded: the form g <= 0 of every row.
IrPtr LessEqualZero(const Inequality& in, const IrPtr& lhs, const IrPtr& rhs) {
  return internal::Fold(in.less_equal ? internal::MakeNode(OpCode::kSub, {lhs, rhs}, -1, -1)
                                      : internal::MakeNode(OpCode::kSub, {rhs, lhs}, -1, -1));
}

// Messages already reported for one inequality text, so that its instances say them once.
using ReportedSet = std::set<std::pair<int, std::string>>;

// One spec being compiled: what it lowers (its inequality texts and loop), its guard, and
// where its rows go.
struct SpecUnit {
  const ConstraintSpec* spec = nullptr;
  int spec_index = 0;
  ConstraintKind kind = ConstraintKind::kControl;
  const Builtin* builtin = nullptr;  // nullptr for a user expression
  ForEach for_each = ForEach::kNone;
  std::vector<std::pair<RowSide, std::string>> texts;  // for a user expression: one
  std::string guard_text;                              // a built-in's own guard
  std::string display;
  Inequality guard;
  bool have_guard = false;
  TextOrigin guard_origin;
  std::vector<RowInfo>* infos = nullptr;
  std::vector<RowProgram>* programs = nullptr;
  std::vector<IrPtr>* g_trees = nullptr;
  std::vector<IrPtr>* guard_trees = nullptr;
};

// One inequality text of a spec, parsed.
struct TextUnit {
  RowSide side = RowSide::kSingle;
  const std::string* text = nullptr;
  const SourceText* user_text = nullptr;  // nullptr for a built-in's prelude text
  TextOrigin origin;
  Inequality in;
  ReportedSet reported;
};

class Compiler {
 public:
  Compiler(const EStateSchema& schema, model::Diagnostics* diagnostics)
      : schema_(schema), diagnostics_(diagnostics) {}

  ProgramStore store;
  std::vector<RowCoefficient> coefficients;

  void CompileSpec(const ConstraintSpec& spec, int spec_index, ConstraintKind kind,
                   std::vector<RowInfo>* infos, std::vector<RowProgram>* programs,
                   std::vector<IrPtr>* g_trees, std::vector<IrPtr>* guard_trees) {
    SpecUnit unit;
    unit.spec = &spec;
    unit.spec_index = spec_index;
    unit.kind = kind;
    unit.infos = infos;
    unit.programs = programs;
    unit.g_trees = g_trees;
    unit.guard_trees = guard_trees;
    if (!(spec.builtin.empty() ? PlanUser(&unit) : PlanBuiltin(&unit))) return;
    const std::vector<Instance> instances = Instances(spec, unit.for_each);
    if (!ParseGuard(&unit)) return;
    for (const auto& [side, text] : unit.texts) {
      TextUnit t;
      t.side = side;
      t.text = &text;
      t.user_text = unit.builtin ? nullptr : &spec.expression;
      t.origin = {t.user_text, &spec, unit.builtin ? spec.builtin : std::string()};
      if (!Parse(text, t.origin, &t.in)) continue;
      for (const Instance& instance : instances) CompileInstance(unit, instance, &t);
    }
  }

 private:
  // A built-in spec: checked (builtin_checks.h, the case file's wording) and its prelude
  // inequalities taken. False when it cannot be compiled.
  bool PlanBuiltin(SpecUnit* unit) {
    const ConstraintSpec& spec = *unit->spec;
    std::string error;
    const Builtin* builtin = internal::LookUpBuiltin(spec.builtin, unit->kind, &error);
    if (!builtin) return Fail(spec.where, error);
    error = internal::UnavailableError(*builtin);
    if (!error.empty()) return Fail(spec.where, error);
    if (spec.for_each != ForEach::kNone && spec.for_each != builtin->for_each)
      return Fail(spec.where, internal::UserOnlyKeyError("for_each", *builtin));
    if (!spec.when.text.empty()) {
      Report(diagnostics_, {&spec.when, &spec, {}}, 0,
             internal::UserOnlyKeyError("when", *builtin));
      return false;
    }
    bool params_ok = true;
    for (const auto& [name, value] : spec.params) {
      error = internal::UnknownParameterError(*builtin, name);
      if (!error.empty()) params_ok = Fail(spec.where, error);
    }
    error = internal::MissingParametersError(*builtin, spec.params);
    if (!error.empty()) params_ok = Fail(spec.where, error);
    if (!params_ok) return false;
    for (const BuiltinInequality& in : builtin->inequalities)
      unit->texts.push_back(
          {in.side == BuiltinInequality::Side::kUpper ? RowSide::kUpper : RowSide::kLower,
           std::string(in.text)});
    unit->builtin = builtin;
    unit->for_each = builtin->for_each;
    unit->guard_text = std::string(builtin->guard);
    unit->display = !spec.name.empty() ? spec.name : spec.builtin;
    return true;
  }

  bool PlanUser(SpecUnit* unit) {
    const ConstraintSpec& spec = *unit->spec;
    if (spec.expression.text.empty()) {
      return Fail(spec.where, "constraint `" + spec.name +
                                  "` has no expression; expected a built-in or an expression");
    }
    unit->texts.push_back({RowSide::kSingle, spec.expression.text});
    unit->for_each = spec.for_each;
    unit->display = spec.name;
    return true;
  }

  // The instances a spec loops over: every joint or pair, or the listed ones that exist.
  std::vector<Instance> Instances(const ConstraintSpec& spec, ForEach for_each) {
    std::vector<Instance> instances;
    if (for_each == ForEach::kJoint) {
      if (spec.joints.empty()) {
        for (int j = 0; j < schema_.num_joints(); ++j) instances.push_back({j, -1});
      }
      for (const std::string& name : spec.joints) {
        const std::string error = internal::UnknownJointError(name, schema_);
        if (!error.empty()) {
          Fail(spec.where, error);
          continue;
        }
        instances.push_back({schema_.FindJoint(name), -1});
      }
    } else if (for_each == ForEach::kPair) {
      if (spec.pairs.empty()) {
        for (int p = 0; p < schema_.num_pairs(); ++p) instances.push_back({-1, p});
      }
      for (const auto& [link, obstacle] : spec.pairs) {
        const int p = FindListedPair(spec, link, obstacle);
        if (p >= 0) instances.push_back({-1, p});
      }
    } else {
      instances.push_back({});
    }
    return instances;
  }

  int FindListedPair(const ConstraintSpec& spec, const std::string& link,
                     const std::string& obstacle) {
    const std::string link_error = internal::UnknownLinkError(link, schema_);
    const std::string obstacle_error = internal::UnknownObstacleError(obstacle, schema_);
    if (!link_error.empty()) Fail(spec.where, link_error);
    if (!obstacle_error.empty()) Fail(spec.where, obstacle_error);
    if (!link_error.empty() || !obstacle_error.empty()) return -1;
    const int p = schema_.FindPair(link, obstacle);
    if (p < 0) {
      Fail(spec.where,
           "no pair (" + link + ", " + obstacle +
               ") in the case; expected a link and an obstacle whose distance is computed");
    }
    return p;
  }

  // Parses the spec's guard (its `when`, or a built-in's own). False on a syntax error.
  bool ParseGuard(SpecUnit* unit) {
    const ConstraintSpec& spec = *unit->spec;
    const SourceText* user_guard = spec.when.text.empty() ? nullptr : &spec.when;
    unit->guard_origin = {user_guard, &spec, unit->builtin ? spec.builtin : std::string()};
    if (unit->builtin && !unit->guard_text.empty()) unit->guard_origin.text = nullptr;
    const std::string& guard_source = user_guard ? user_guard->text : unit->guard_text;
    if (guard_source.empty()) return true;
    unit->have_guard = Parse(guard_source, unit->guard_origin, &unit->guard);
    return unit->have_guard;
  }

  // Binds, checks and lowers one text of a spec at one instance; appends the row or check
  // when it compiles.
  void CompileInstance(const SpecUnit& unit, const Instance& instance, TextUnit* t) {
    BindContext context;
    context.schema = &schema_;
    context.local_params = &unit.spec->params;
    context.joint = instance.joint;
    context.pair = instance.pair;
    context.prelude = !unit.spec->builtin.empty();
    IrPtr lhs, rhs;
    std::vector<BindError> errors;
    const bool bound = internal::BindInequality(t->in, context, &lhs, &rhs, &errors);
    IrPtr h;
    std::string guard_expanded;
    const bool guard_ok =
        !unit.have_guard || BindGuard(unit, context, &t->reported, &h, &guard_expanded);
    for (const BindError& e : errors)
      if (t->reported.insert({e.offset, e.message}).second)
        Report(diagnostics_, t->origin, e.offset, e.message);
    if (!bound || !guard_ok) return;

    IrPtr g = LessEqualZero(t->in, lhs, rhs);
    RowInfo info = MakeRowInfo(unit, instance, *t, context, g, h, guard_expanded);
    RowProgram program;
    bool ok = true;
    if (unit.kind == ConstraintKind::kControl) {
      if (!LowerControl(g, t, &info, &program, &ok)) return;
    } else {
      // Checked before folding: `0 * u[j]` folds away but still says the constraint reads u.
      if (ReportControlUse(internal::MakeNode(OpCode::kSub, {lhs, rhs}, -1, -1), t->origin,
                           "e-state constraint", &t->reported))
        return;
      program.b = internal::Emit(g, &store);
    }
    ok = ok && CheckDepth(program.b, t->origin);
    if (h) {
      program.guard = internal::Emit(h, &store);
      ok = ok && CheckDepth(program.guard, unit.guard_origin);
    }
    if (!ok) return;
    unit.infos->push_back(std::move(info));
    unit.programs->push_back(program);
    unit.g_trees->push_back(g);
    unit.guard_trees->push_back(h);
  }

  // Binds the guard at one instance into *h (h <= 0 where the spec applies). False when it
  // does not bind or reads the control.
  bool BindGuard(const SpecUnit& unit, const BindContext& context, ReportedSet* reported, IrPtr* h,
                 std::string* expanded) {
    IrPtr glhs, grhs;
    std::vector<BindError> guard_errors;
    const bool bound = internal::BindInequality(unit.guard, context, &glhs, &grhs, &guard_errors);
    for (const BindError& e : guard_errors)
      if (reported->insert({-1 - e.offset, e.message}).second)
        Report(diagnostics_, unit.guard_origin, e.offset, e.message);
    if (!bound) return false;
    *h = LessEqualZero(unit.guard, glhs, grhs);
    const bool reads_u = ReportControlUse(internal::MakeNode(OpCode::kSub, {glhs, grhs}, -1, -1),
                                          unit.guard_origin, "`when` guard", nullptr);
    *expanded = internal::ExpandedText(unit.guard, context);
    return !reads_u;
  }

  // Reports every place `tree` reads u ("WHAT must not depend on the control: `u[1]`"),
  // once per place (and, with `reported`, once per text). True when it reads u.
  bool ReportControlUse(const IrPtr& tree, const TextOrigin& origin, const std::string& what,
                        ReportedSet* reported) {
    bool reads_u = false;
    std::set<int> seen;
    internal::Visit(tree, [&](const IrNode& n) {
      if (n.op != OpCode::kU || !seen.insert(n.begin).second) return;
      reads_u = true;
      const std::string message = what + " must not depend on the control: `" +
                                  (origin.text ? Slice(origin.text->text, n) : std::string("u")) +
                                  "`";
      if (!reported || reported->insert({n.begin, message}).second)
        Report(diagnostics_, origin, n.begin, message);
    });
    return reads_u;
  }

  RowInfo MakeRowInfo(const SpecUnit& unit, const Instance& instance, const TextUnit& t,
                      const BindContext& context, const IrPtr& g, const IrPtr& h,
                      const std::string& guard_expanded) const {
    const ConstraintSpec& spec = *unit.spec;
    RowInfo info;
    info.spec_index = unit.spec_index;
    info.name = unit.display;
    info.builtin = spec.builtin;
    if (unit.builtin) {
      info.equation = std::string(unit.builtin->equation);
      info.description = std::string(unit.builtin->description);
    }
    info.side = t.side;
    info.joint = instance.joint;
    info.pair = instance.pair;
    info.where = spec.where;
    info.expanded = internal::ExpandedText(t.in, context);
    info.guard = guard_expanded;
    info.label = Label(unit.display, instance, unit.texts.size() > 1 ? t.side : RowSide::kSingle);
    const auto collect = [&](const IrPtr& tree) {
      internal::Visit(tree, [&](const IrNode& n) {
        if (n.op == OpCode::kQ || n.op == OpCode::kQd || n.op == OpCode::kQdd)
          info.state_joints.push_back(n.a);
        if (n.op == OpCode::kDistance || n.op == OpCode::kJab) info.reads_geometry = true;
      });
    };
    collect(g);
    if (h) collect(h);
    std::sort(info.state_joints.begin(), info.state_joints.end());
    info.state_joints.erase(std::unique(info.state_joints.begin(), info.state_joints.end()),
                            info.state_joints.end());
    return info;
  }

  // Lowers a control inequality g <= 0 to a row a·u <= b: its coefficients a (constants or
  // programs) and b = -g(u = 0). False when g is not affine in u or does not read u; *ok
  // false when a coefficient program is too deep.
  bool LowerControl(const IrPtr& g, TextUnit* t, RowInfo* info, RowProgram* program, bool* ok) {
    const std::string& source = t->user_text ? t->user_text->text : *t->text;
    const int degree = internal::Degree(g, [&](const IrNode& n, const std::string& why) {
      const std::string message =
          "control constraint must be affine in u: `" + Slice(source, n) + "` " + why;
      if (t->reported.insert({n.begin, message}).second)
        Report(diagnostics_, t->origin, n.begin, message);
    });
    if (degree == 2) return false;
    if (degree == 0) {
      const std::string message =
          "control constraint does not depend on u; expected an inequality on the control "
          "u (or write it as an e-state constraint)";
      if (t->reported.insert({0, message}).second) Report(diagnostics_, t->origin, 0, message);
      return false;
    }
    program->coefficient_begin = static_cast<int>(coefficients.size());
    // Only the joints whose u the inequality reads: the others' coefficients are 0 (trying
    // every joint of every row made lowering quadratic in the number of joints).
    for (int i : internal::ControlJoints(g)) {
      IrPtr a = internal::Derivative(g, i);
      if (internal::IsConst(a, 0.0)) continue;
      RowCoefficient c;
      c.joint = i;
      info->u_joints.push_back(i);
      if (a->op == OpCode::kConst) {
        c.value = a->value;
      } else {
        c.is_constant = false;
        c.program = internal::Emit(a, &store);
        *ok = *ok && CheckDepth(c.program, t->origin);
      }
      coefficients.push_back(c);
    }
    program->coefficient_end = static_cast<int>(coefficients.size());
    IrPtr b =
        internal::Fold(internal::MakeNode(OpCode::kNeg, {internal::WithZeroControl(g)}, -1, -1));
    program->b = internal::Emit(b, &store);
    return true;
  }

  // Reports `message` at the spec; returns false (for `return Fail(…)`).
  bool Fail(const model::SourceLocation& where, const std::string& message) {
    diagnostics_->Error(where, message);
    return false;
  }

  bool Parse(const std::string& text, const TextOrigin& origin, Inequality* out) {
    std::vector<SyntaxError> errors;
    if (internal::ParseInequality(text, out, &errors)) return true;
    for (const SyntaxError& e : errors) Report(diagnostics_, origin, e.offset, e.message);
    return false;
  }

  bool CheckDepth(const ProgramRef& program, const TextOrigin& origin) {
    if (program.max_depth <= kMaxStackDepth) return true;
    Report(diagnostics_, origin, 0,
           "expression needs " + std::to_string(program.max_depth) +
               " evaluation slots; expected at most " + std::to_string(kMaxStackDepth) +
               " (split it with `let`)");
    return false;
  }

  std::string Label(const std::string& display, const Instance& instance, RowSide side) const {
    std::vector<std::string> parts;
    if (instance.joint >= 0)
      parts.push_back(schema_.joint_names[static_cast<size_t>(instance.joint)]);
    if (instance.pair >= 0) {
      const GeometricPair& p = schema_.pairs[static_cast<size_t>(instance.pair)];
      parts.push_back(schema_.link_names[static_cast<size_t>(p.link)]);
      parts.push_back(schema_.obstacle_names[static_cast<size_t>(p.obstacle)]);
    }
    if (side != RowSide::kSingle) parts.push_back(RowSideName(side));
    if (parts.empty()) return display;
    std::string s = display + "(";
    for (size_t i = 0; i < parts.size(); ++i) s += (i ? ", " : "") + parts[i];
    return s + ")";
  }

  const EStateSchema& schema_;
  model::Diagnostics* diagnostics_;
};

}  // namespace

model::LoadResult<ConstraintSet> CompileConstraints(
    const EStateSchema& schema, const std::vector<ConstraintSpec>& control_constraints,
    const std::vector<ConstraintSpec>& estate_constraints) {
  model::LoadResult<ConstraintSet> result;
  ConstraintSet set;
  set.num_joints_ = schema.num_joints();
  set.num_pairs_ = schema.num_pairs();
  Compiler compiler(schema, &result.diagnostics);
  for (size_t i = 0; i < control_constraints.size(); ++i) {
    compiler.CompileSpec(control_constraints[i], static_cast<int>(i), ConstraintKind::kControl,
                         &set.rows_, &set.row_programs_, &set.trees_->row_g,
                         &set.trees_->row_guard);
  }
  for (size_t i = 0; i < estate_constraints.size(); ++i) {
    compiler.CompileSpec(estate_constraints[i], static_cast<int>(i), ConstraintKind::kEState,
                         &set.checks_, &set.check_programs_, &set.trees_->check_g,
                         &set.trees_->check_guard);
  }
  set.store_ = std::move(compiler.store);
  set.coefficients_ = std::move(compiler.coefficients);
  if (!result.diagnostics.has_errors()) result.value = std::move(set);
  return result;
}

}  // namespace ccert::constraints
