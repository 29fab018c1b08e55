#include "constraints/constraint_set.h"

#include <algorithm>
#include <set>
#include <utility>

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

class Compiler {
 public:
  Compiler(const EStateSchema& schema, model::Diagnostics* diagnostics)
      : schema_(schema), diagnostics_(diagnostics) {}

  ProgramStore store;
  std::vector<RowCoefficient> coefficients;

  void CompileSpec(const ConstraintSpec& spec, int spec_index, ConstraintKind kind,
                   std::vector<RowInfo>* infos, std::vector<RowProgram>* programs,
                   std::vector<IrPtr>* g_trees, std::vector<IrPtr>* guard_trees) {
    const Builtin* builtin = nullptr;
    ForEach for_each = spec.for_each;
    std::vector<std::pair<RowSide, std::string>> texts;  // for a user expression: one
    std::string guard_text;
    const SourceText* user_guard = spec.when.text.empty() ? nullptr : &spec.when;
    if (!spec.builtin.empty()) {
      builtin = FindBuiltin(spec.builtin);
      if (!builtin) {
        std::string names;
        for (const Builtin& b : Builtins())
          names += (names.empty() ? "" : ", ") + std::string(b.name);
        diagnostics_->Error(spec.where, "unknown built-in constraint `" + spec.builtin +
                                            "`; expected one of " + names);
        return;
      }
      if (builtin->kind != kind) {
        diagnostics_->Error(
            spec.where, "`" + spec.builtin + "` is " +
                            (builtin->kind == ConstraintKind::kControl ? "a control constraint"
                                                                       : "an e-state constraint") +
                            "; expected " +
                            (kind == ConstraintKind::kControl ? "a control constraint here"
                                                              : "an e-state constraint here"));
        return;
      }
      if (!builtin->unavailable.empty()) {
        diagnostics_->Error(spec.where, "built-in `" + spec.builtin + "` is not available: " +
                                            std::string(builtin->unavailable));
        return;
      }
      if (spec.for_each != ForEach::kNone && spec.for_each != builtin->for_each) {
        diagnostics_->Error(spec.where,
                            "`" + spec.builtin + "` iterates over " +
                                (builtin->for_each == ForEach::kJoint ? "joints" : "pairs") +
                                "; expected no other `for_each`");
        return;
      }
      for_each = builtin->for_each;
      bool params_ok = true;
      for (std::string_view p : builtin->params) {
        bool found = false;
        for (const auto& [name, value] : spec.params) found = found || name == p;
        if (!found) {
          diagnostics_->Error(spec.where,
                              "`" + spec.builtin + "` expects parameter `" + std::string(p) + "`");
          params_ok = false;
        }
      }
      for (const auto& [name, value] : spec.params) {
        if (std::find(builtin->params.begin(), builtin->params.end(), name) ==
            builtin->params.end()) {
          std::string expected;
          for (std::string_view p : builtin->params)
            expected += (expected.empty() ? "" : ", ") + std::string(p);
          diagnostics_->Error(
              spec.where,
              "unknown parameter `" + name + "` for `" + spec.builtin + "`; expected " +
                  (expected.empty() ? std::string("no parameters") : "one of " + expected));
          params_ok = false;
        }
      }
      if (!params_ok) return;
      if (!builtin->guard.empty() && user_guard) {
        Report(diagnostics_, {user_guard, &spec, {}}, 0,
               "`" + spec.builtin + "` has its own guard (" + std::string(builtin->guard) +
                   "); expected no `when`");
        return;
      }
      for (const BuiltinInequality& in : builtin->inequalities)
        texts.push_back(
            {in.side == BuiltinInequality::Side::kUpper ? RowSide::kUpper : RowSide::kLower,
             std::string(in.text)});
      guard_text = std::string(builtin->guard);
    } else {
      if (spec.expression.text.empty()) {
        diagnostics_->Error(spec.where,
                            "constraint `" + spec.name +
                                "` has no expression; expected a built-in or an expression");
        return;
      }
      texts.push_back({RowSide::kSingle, spec.expression.text});
    }

    // Instances.
    std::vector<Instance> instances;
    if (for_each == ForEach::kJoint) {
      if (spec.joints.empty()) {
        for (int j = 0; j < schema_.num_joints(); ++j) instances.push_back({j, -1});
      } else {
        for (const std::string& name : spec.joints) {
          const int j = schema_.FindJoint(name);
          if (j < 0) {
            std::string all;
            for (const std::string& n : schema_.joint_names) all += (all.empty() ? "" : ", ") + n;
            diagnostics_->Error(spec.where, "unknown joint `" + name + "`; expected one of " + all);
            continue;
          }
          instances.push_back({j, -1});
        }
      }
    } else if (for_each == ForEach::kPair) {
      if (spec.pairs.empty()) {
        for (int p = 0; p < schema_.num_pairs(); ++p) instances.push_back({-1, p});
      } else {
        for (const auto& [link, obstacle] : spec.pairs) {
          const int p = schema_.FindPair(link, obstacle);
          if (p < 0) {
            diagnostics_->Error(
                spec.where,
                "no pair (" + link + ", " + obstacle +
                    ") in the case; expected a link and an obstacle whose distance is computed");
            continue;
          }
          instances.push_back({-1, p});
        }
      }
    } else {
      instances.push_back({});
    }

    // Guard.
    Inequality guard;
    bool have_guard = false;
    TextOrigin guard_origin{user_guard, &spec, builtin ? spec.builtin : std::string()};
    if (builtin && !guard_text.empty()) guard_origin.text = nullptr;
    const std::string& guard_source = user_guard ? user_guard->text : guard_text;
    if (!guard_source.empty()) {
      have_guard = Parse(guard_source, guard_origin, &guard);
      if (!have_guard) return;
    }

    const std::string display = !spec.name.empty() ? spec.name : spec.builtin;
    for (const auto& [side, text] : texts) {
      const SourceText* user_text = builtin ? nullptr : &spec.expression;
      TextOrigin origin{user_text, &spec, builtin ? spec.builtin : std::string()};
      Inequality in;
      if (!Parse(text, origin, &in)) continue;
      std::set<std::pair<int, std::string>> reported;
      for (const Instance& instance : instances) {
        BindContext context;
        context.schema = &schema_;
        context.local_params = &spec.params;
        context.joint = instance.joint;
        context.pair = instance.pair;
        IrPtr lhs, rhs;
        std::vector<BindError> errors;
        const bool bound = internal::BindInequality(in, context, &lhs, &rhs, &errors);
        IrPtr h;
        std::string guard_expanded;
        bool guard_ok = true;
        if (have_guard) {
          IrPtr glhs, grhs;
          std::vector<BindError> guard_errors;
          guard_ok = internal::BindInequality(guard, context, &glhs, &grhs, &guard_errors);
          for (const BindError& e : guard_errors)
            if (reported.insert({-1 - e.offset, e.message}).second)
              Report(diagnostics_, guard_origin, e.offset, e.message);
          if (guard_ok) {
            h = internal::Fold(guard.less_equal
                                   ? internal::MakeNode(OpCode::kSub, {glhs, grhs}, -1, -1)
                                   : internal::MakeNode(OpCode::kSub, {grhs, glhs}, -1, -1));
            std::set<int> seen;
            internal::Visit(h, [&](const IrNode& n) {
              if (n.op == OpCode::kU && seen.insert(n.begin).second) {
                Report(
                    diagnostics_, guard_origin, n.begin,
                    "`when` guard must not depend on the control: `" +
                        (guard_origin.text ? Slice(guard_origin.text->text, n) : std::string("u")) +
                        "`");
                guard_ok = false;
              }
            });
            guard_expanded = internal::ExpandedText(guard, context);
          }
        }
        for (const BindError& e : errors)
          if (reported.insert({e.offset, e.message}).second)
            Report(diagnostics_, origin, e.offset, e.message);
        if (!bound || !guard_ok) continue;

        IrPtr g =
            internal::Fold(in.less_equal ? internal::MakeNode(OpCode::kSub, {lhs, rhs}, -1, -1)
                                         : internal::MakeNode(OpCode::kSub, {rhs, lhs}, -1, -1));
        RowInfo info;
        info.spec_index = spec_index;
        info.name = display;
        info.builtin = spec.builtin;
        if (builtin) {
          info.equation = std::string(builtin->equation);
          info.description = std::string(builtin->description);
        }
        info.side = side;
        info.joint = instance.joint;
        info.pair = instance.pair;
        info.where = spec.where;
        info.expanded = internal::ExpandedText(in, context);
        info.guard = guard_expanded;
        info.label = Label(display, instance, texts.size() > 1 ? side : RowSide::kSingle);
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

        RowProgram program;
        bool ok = true;
        if (kind == ConstraintKind::kControl) {
          const std::string& source = user_text ? user_text->text : text;
          const int degree = internal::Degree(g, [&](const IrNode& n, const std::string& why) {
            const std::string message =
                "control constraint must be affine in u: `" + Slice(source, n) + "` " + why;
            if (reported.insert({n.begin, message}).second)
              Report(diagnostics_, origin, n.begin, message);
          });
          if (degree == 2) continue;
          if (degree == 0) {
            const std::string message =
                "control constraint does not depend on u; expected an inequality on the control "
                "u (or write it as an e-state constraint)";
            if (reported.insert({0, message}).second) Report(diagnostics_, origin, 0, message);
            continue;
          }
          program.coefficient_begin = static_cast<int>(coefficients.size());
          for (int i = 0; i < schema_.num_joints(); ++i) {
            IrPtr a = internal::Derivative(g, i);
            if (internal::IsConst(a, 0.0)) continue;
            RowCoefficient c;
            c.joint = i;
            info.u_joints.push_back(i);
            if (a->op == OpCode::kConst) {
              c.value = a->value;
            } else {
              c.is_constant = false;
              c.program = internal::Emit(a, &store);
              ok = ok && CheckDepth(c.program, origin);
            }
            coefficients.push_back(c);
          }
          program.coefficient_end = static_cast<int>(coefficients.size());
          IrPtr b = internal::Fold(
              internal::MakeNode(OpCode::kNeg, {internal::WithZeroControl(g)}, -1, -1));
          program.b = internal::Emit(b, &store);
        } else {
          bool reads_u = false;
          std::set<int> seen;
          internal::Visit(g, [&](const IrNode& n) {
            if (n.op == OpCode::kU && seen.insert(n.begin).second) {
              reads_u = true;
              const std::string message =
                  "e-state constraint must not depend on the control: `" +
                  (user_text ? Slice(user_text->text, n) : std::string("u")) + "`";
              if (reported.insert({n.begin, message}).second)
                Report(diagnostics_, origin, n.begin, message);
            }
          });
          if (reads_u) continue;
          program.b = internal::Emit(g, &store);
        }
        ok = ok && CheckDepth(program.b, origin);
        if (h) {
          program.guard = internal::Emit(h, &store);
          ok = ok && CheckDepth(program.guard, guard_origin);
        }
        if (!ok) continue;
        infos->push_back(std::move(info));
        programs->push_back(program);
        g_trees->push_back(g);
        guard_trees->push_back(h);
      }
    }
  }

 private:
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
