#include "constraints/internal/dsl_binder.h"

#include <algorithm>
#include <cmath>

#include "model/diagnostics.h"

namespace ccert::constraints::internal {
namespace {

using model::FormatShortest;
using model::JoinNames;

constexpr int kMaxMinOverSpan = 1000;

struct LimitName {
  const char* name;
  double JointParameters::*field;
  bool JointParameters::*given;
  const char* what;
};

const LimitName kLimits[] = {
    {"q_min", &JointParameters::q_min, &JointParameters::has_position, "position"},
    {"q_max", &JointParameters::q_max, &JointParameters::has_position, "position"},
    {"qd_min", &JointParameters::qd_min, &JointParameters::has_velocity, "velocity"},
    {"qd_max", &JointParameters::qd_max, &JointParameters::has_velocity, "velocity"},
    {"qdd_min", &JointParameters::qdd_min, &JointParameters::has_acceleration, "acceleration"},
    {"qdd_max", &JointParameters::qdd_max, &JointParameters::has_acceleration, "acceleration"},
    {"qddd_min", &JointParameters::qddd_min, &JointParameters::has_jerk, "jerk"},
    {"qddd_max", &JointParameters::qddd_max, &JointParameters::has_jerk, "jerk"},
};

const LimitName* FindLimit(const std::string& name) {
  for (const LimitName& l : kLimits)
    if (name == l.name) return &l;
  return nullptr;
}

bool IsStateVariable(const std::string& name, OpCode* op) {
  if (name == "q")
    *op = OpCode::kQ;
  else if (name == "qd")
    *op = OpCode::kQd;
  else if (name == "qdd")
    *op = OpCode::kQdd;
  else if (name == "u")
    *op = OpCode::kU;
  else
    return false;
  return true;
}

const char* const kFunctions = "sqrt, abs, min, max, floor, ceil, min_over, distance, jab, jab_u";

bool IsFunction(const std::string& name) {
  return name == "sqrt" || name == "abs" || name == "min" || name == "max" || name == "floor" ||
         name == "ceil" || name == "min_over" || name == "distance" || name == "jab" ||
         name == "jab_u";
}

class Binder {
 public:
  Binder(const BindContext& context, std::vector<BindError>* errors)
      : c_(context), schema_(*context.schema), errors_(errors) {}

  bool Bind(const Inequality& in, IrPtr* lhs, IrPtr* rhs) {
    const size_t before = errors_->size();
    for (const Let& let : in.lets) {
      if (IsKnownName(let.name)) {
        Error(let.name_begin,
              "`let " + let.name + "` would hide an existing name; expected a new name");
        continue;
      }
      IrPtr value = BindExpr(*let.value);
      if (value && TooLarge(value)) {
        ReportTooLarge(let.name_begin);
        value = nullptr;
      }
      if (value) {
        lets_[let.name] = value;
      } else {
        failed_lets_.push_back(let.name);
      }
    }
    *lhs = BindExpr(*in.lhs);
    *rhs = BindExpr(*in.rhs);
    if (*lhs && *rhs && TooLarge(MakeNode(OpCode::kSub, {*lhs, *rhs}, -1, -1))) {
      ReportTooLarge(in.lhs->begin);
      *lhs = nullptr;
    }
    if (*lhs && *rhs && !FiniteConstants(Fold(MakeNode(OpCode::kSub, {*lhs, *rhs}, -1, -1))))
      *lhs = nullptr;
    return errors_->size() == before && *lhs && *rhs;
  }

 private:
  void Error(int offset, std::string message) { errors_->push_back({offset, std::move(message)}); }

  // Constant folding computes in doubles: a constant sub-expression that overflows (1e308 * 10)
  // or has no value (1e308 * 10 − 1e308 * 10) is an error at its location, not an infinite
  // or NaN bound for the analyses. Reports the first such constant; false if there is one.
  bool FiniteConstants(const IrPtr& folded) {
    int at = -2;
    double value = 0.0;
    Visit(folded, [&](const IrNode& node) {
      if (at == -2 && node.op == OpCode::kConst && !std::isfinite(node.value)) {
        at = node.begin;
        value = node.value;
      }
    });
    if (at == -2) return true;
    Error(std::max(at, 0), std::string("a constant sub-expression evaluates to ") +
                               (std::isnan(value) ? "NaN"
                                : value > 0       ? "+infinity"
                                                  : "-infinity") +
                               " in double precision; expected finite constants");
    return false;
  }

  static bool TooLarge(const IrPtr& n) {
    return n->depth > kMaxTreeDepth || n->size > kMaxTreeSize || !(n->cost <= kMaxEvaluationCost);
  }
  void ReportTooLarge(int offset) {
    Error(offset, "expression too large once `let`s are expanded; expected at most " +
                      std::to_string(kMaxTreeSize) + " operations, " +
                      std::to_string(kMaxTreeDepth) + " levels and " +
                      std::to_string(static_cast<long>(kMaxEvaluationCost)) +
                      " operations per evaluation (a min_over body counts once per value of "
                      "its variable)");
  }

  const double* FindParam(const std::string& name) const {
    if (c_.local_params)
      for (const auto& [n, v] : *c_.local_params)
        if (n == name) return &v;
    for (const Parameter& p : schema_.params)
      if (p.name == name) return &p.value;
    return nullptr;
  }

  bool IsKnownName(const std::string& name) const {
    OpCode op;
    return name == "dt" || name == "j" || name == "let" || IsStateVariable(name, &op) ||
           FindLimit(name) || IsFunction(name) || FindParam(name) || lets_.count(name) ||
           LoopSlot(name) >= 0;
  }

  int LoopSlot(const std::string& name) const {
    for (int i = static_cast<int>(loop_vars_.size()) - 1; i >= 0; --i)
      if (loop_vars_[static_cast<size_t>(i)] == name) return i;
    return -1;
  }

  // Resolves a joint index written as a number, a joint name or `j`; -1 on error.
  int ResolveJoint(const Ast& index) {
    if (index.kind == Ast::Kind::kNumber) {
      const double v = index.number;
      if (v != std::floor(v)) {
        Error(index.begin, "expected an integer joint index, got " + FormatShortest(v));
        return -1;
      }
      if (v < 0 || v >= schema_.num_joints()) {
        Error(index.begin, "joint index " + FormatShortest(v) + " is out of range; expected 0 to " +
                               std::to_string(schema_.num_joints() - 1));
        return -1;
      }
      return static_cast<int>(v);
    }
    if (index.kind == Ast::Kind::kName) {
      if (index.name == "j") {
        if (c_.joint < 0) {
          Error(
              index.begin,
              "`j` is only defined inside `for_each: joint`; expected a joint name or an integer");
          return -1;
        }
        return c_.joint;
      }
      const int k = schema_.FindJoint(index.name);
      if (k < 0) {
        Error(index.begin, "unknown joint `" + index.name + "`; expected one of " +
                               JoinNames(schema_.joint_names) + ", an integer or `j`");
      }
      return k;
    }
    Error(index.begin, "expected a joint index (an integer, a joint name or `j`)");
    return -1;
  }

  // The index of the name `a` in `names` (links or obstacles: `what`); -1 after an error.
  int ResolveName(const Ast& a, const std::vector<std::string>& names, const std::string& what,
                  const std::string& article) {
    if (a.kind != Ast::Kind::kName) {
      Error(a.begin, "expected " + article + " " + what + " name");
      return -1;
    }
    const auto found = std::find(names.begin(), names.end(), a.name);
    if (found != names.end()) return static_cast<int>(found - names.begin());
    Error(a.begin, "unknown " + what + " `" + a.name + "`; expected one of " + JoinNames(names));
    return -1;
  }

  // Resolves (link, obstacle) names to a pair index; -1 on error.
  int ResolvePair(const Ast& link, const Ast& obstacle) {
    const bool link_ok = ResolveName(link, schema_.link_names, "link", "a") >= 0;
    const bool obstacle_ok = ResolveName(obstacle, schema_.obstacle_names, "obstacle", "an") >= 0;
    const bool ok = link_ok && obstacle_ok;
    if (!ok) return -1;
    const int p = schema_.FindPair(link.name, obstacle.name);
    if (p < 0) {
      Error(link.begin,
            "no pair (" + link.name + ", " + obstacle.name +
                ") in the case; expected a link and an obstacle whose distance is computed");
    }
    return p;
  }

  int CurrentPair(const Ast& call) {
    if (c_.pair < 0) {
      Error(call.begin,
            "`" + call.name +
                "()` without a pair is only defined inside `for_each: pair`; expected `" +
                call.name + "(LINK, OBSTACLE" + (call.name == "jab" ? ", JOINT" : "") + ")`");
    }
    return c_.pair;
  }

  bool CheckArity(const Ast& call, size_t expected) {
    if (call.args.size() == expected) return true;
    Error(call.begin, "`" + call.name + "` expects " + std::to_string(expected) + " argument" +
                          (expected == 1 ? "" : "s") + ", got " + std::to_string(call.args.size()));
    return false;
  }

  IrPtr JabU(int pair, int begin, int end) {
    IrPtr sum;
    for (int i = 0; i < schema_.num_joints(); ++i) {
      IrPtr term = MakeNode(
          OpCode::kMul,
          {MakeLeaf(OpCode::kJab, pair, i, begin, end), MakeLeaf(OpCode::kU, i, 0, begin, end)},
          begin, end);
      sum = sum ? MakeNode(OpCode::kAdd, {sum, term}, begin, end) : term;
    }
    return sum ? sum : MakeConst(0.0, begin, end);
  }

  IrPtr BindCall(const Ast& a) {
    const std::string& f = a.name;
    const auto unary = [&](OpCode op) -> IrPtr {
      if (!CheckArity(a, 1)) return nullptr;
      IrPtr x = BindExpr(*a.args[0]);
      return x ? MakeNode(op, {x}, a.begin, a.end) : nullptr;
    };
    const auto binary = [&](OpCode op) -> IrPtr {
      if (!CheckArity(a, 2)) return nullptr;
      IrPtr x = BindExpr(*a.args[0]);
      IrPtr y = BindExpr(*a.args[1]);
      return x && y ? MakeNode(op, {x, y}, a.begin, a.end) : nullptr;
    };
    if (f == "sqrt") return unary(OpCode::kSqrt);
    if (f == "abs") return unary(OpCode::kAbs);
    if (f == "floor") return unary(OpCode::kFloor);
    if (f == "ceil") return unary(OpCode::kCeil);
    if (f == "min") return binary(OpCode::kMin);
    if (f == "max") return binary(OpCode::kMax);
    if (f == "equal_forms") {
      if (c_.prelude) return binary(OpCode::kEqualForms);
      Error(a.begin,
            "`equal_forms` is reserved for the built-ins (`ccert lint` prints it in their text): "
            "it claims its two arguments are one function, which a case cannot prove; expected "
            "one of the two forms");
      return nullptr;
    }
    if (f == "distance" || f == "jab_u") {
      int pair = -1;
      if (a.args.empty()) {
        pair = CurrentPair(a);
      } else if (a.args.size() == 2) {
        pair = ResolvePair(*a.args[0], *a.args[1]);
      } else {
        Error(a.begin,
              "`" + f +
                  "` expects 0 arguments (inside `for_each: pair`) or 2 (link, obstacle), got " +
                  std::to_string(a.args.size()));
        return nullptr;
      }
      if (pair < 0) return nullptr;
      if (f == "distance") return MakeLeaf(OpCode::kDistance, pair, 0, a.begin, a.end);
      return JabU(pair, a.begin, a.end);
    }
    if (f == "jab") {
      int pair = -1;
      const Ast* index = nullptr;
      if (a.args.size() == 1) {
        pair = CurrentPair(a);
        index = a.args[0].get();
      } else if (a.args.size() == 3) {
        pair = ResolvePair(*a.args[0], *a.args[1]);
        index = a.args[2].get();
      } else {
        Error(a.begin,
              "`jab` expects 1 argument (inside `for_each: pair`) or 3 (link, obstacle, joint), "
              "got " +
                  std::to_string(a.args.size()));
        return nullptr;
      }
      const int joint = ResolveJoint(*index);
      if (pair < 0 || joint < 0) return nullptr;
      return MakeLeaf(OpCode::kJab, pair, joint, a.begin, a.end);
    }
    if (f == "min_over") {
      if (!CheckArity(a, 4)) return nullptr;
      const Ast& var = *a.args[0];
      if (var.kind != Ast::Kind::kName) {
        Error(var.begin, "expected the name of the integer variable of `min_over`");
        return nullptr;
      }
      if (IsKnownName(var.name)) {
        Error(var.begin, "`min_over` variable `" + var.name +
                             "` would hide an existing name; expected a new name");
        return nullptr;
      }
      IrPtr lo = BindExpr(*a.args[1]);
      IrPtr hi = BindExpr(*a.args[2]);
      if (static_cast<int>(loop_vars_.size()) >= kMaxLoopSlots) {
        Error(a.begin, "`min_over` nested too deeply; expected at most " +
                           std::to_string(kMaxLoopSlots) + " levels");
        return nullptr;
      }
      loop_vars_.push_back(var.name);
      IrPtr body = BindExpr(*a.args[3]);
      loop_vars_.pop_back();
      if (!lo || !hi || !body) return nullptr;
      if (TooLarge(lo) || TooLarge(hi) || TooLarge(body)) {
        ReportTooLarge(a.begin);
        return nullptr;
      }
      const auto no_report = [](const IrNode&, const std::string&) {};
      if (Degree(lo, no_report) > 0 || Degree(hi, no_report) > 0) {
        Error(a.args[1]->begin,
              "`min_over` bounds must not depend on u; expected bounds that are functions of the "
              "e-state");
        return nullptr;
      }
      double span = 0.0;
      if (!ConstantDifference(Fold(hi), Fold(lo), &span) || span < 0 || span > kMaxMinOverSpan) {
        Error(a.args[2]->begin,
              "`min_over` upper bound must be the lower bound plus a constant between 0 and " +
                  std::to_string(kMaxMinOverSpan) +
                  "; expected e.g. `n0 + 1` for lower bound `n0`");
        return nullptr;
      }
      return MakeNode(OpCode::kMinOver, {lo, hi, body}, a.begin, a.end,
                      static_cast<int>(loop_vars_.size()), static_cast<int>(std::floor(span)));
    }
    OpCode op;
    if (IsStateVariable(f, &op) || FindLimit(f)) {
      Error(a.begin, "`" + f + "` is indexed by joint; expected `" + f + "[JOINT]`");
      return nullptr;
    }
    Error(a.begin, "unknown function `" + f + "`; expected one of " + kFunctions);
    return nullptr;
  }

  IrPtr BindExpr(const Ast& a) {
    switch (a.kind) {
      case Ast::Kind::kNumber:
        return MakeConst(a.number, a.begin, a.end);
      case Ast::Kind::kNeg: {
        IrPtr x = BindExpr(*a.args[0]);
        return x ? MakeNode(OpCode::kNeg, {x}, a.begin, a.end) : nullptr;
      }
      case Ast::Kind::kPow: {
        IrPtr x = BindExpr(*a.args[0]);
        if (!x) return nullptr;
        if (a.exponent == 0) return MakeConst(1.0, a.begin, a.end);
        if (a.exponent < 0 && !TooLarge(x) && IsConst(Fold(x), 0.0)) {
          Error(a.args[0]->begin, "zero to a negative power; expected a non-zero base");
          return nullptr;
        }
        return MakeNode(OpCode::kPow, {x}, a.begin, a.end, a.exponent);
      }
      case Ast::Kind::kBinary: {
        IrPtr x = BindExpr(*a.args[0]);
        IrPtr y = BindExpr(*a.args[1]);
        if (!x || !y) return nullptr;
        const OpCode op = a.op == '+'   ? OpCode::kAdd
                          : a.op == '-' ? OpCode::kSub
                          : a.op == '*' ? OpCode::kMul
                                        : OpCode::kDiv;
        if (op == OpCode::kDiv && !TooLarge(y)) {
          const IrPtr folded = Fold(y);
          if (IsConst(folded, 0.0)) {
            Error(a.args[1]->begin, "division by zero; expected a non-zero denominator");
            return nullptr;
          }
        }
        return MakeNode(op, {x, y}, a.begin, a.end);
      }
      case Ast::Kind::kCall:
        return BindCall(a);
      case Ast::Kind::kIndexed: {
        OpCode op;
        const LimitName* limit = FindLimit(a.name);
        if (!IsStateVariable(a.name, &op) && !limit) {
          Error(a.begin,
                "unknown indexed name `" + a.name +
                    "`; expected one of q, qd, qdd, u, q_min, q_max, qd_min, qd_max, qdd_min, "
                    "qdd_max, qddd_min, qddd_max");
          return nullptr;
        }
        const int joint = ResolveJoint(*a.args[0]);
        if (joint < 0) return nullptr;
        if (limit) {
          const JointParameters& p = schema_.joint_limits[static_cast<size_t>(joint)];
          const std::string text = std::string(limit->name) + "[" + std::to_string(joint) + "]";
          if (!(p.*(limit->given)) || !std::isfinite(p.*(limit->field))) {
            Error(a.begin, "`" + text + "` is not given: joint `" +
                               schema_.joint_names[static_cast<size_t>(joint)] + "` has no " +
                               limit->what + " limit; expected a joint with one");
            return nullptr;
          }
          return MakeConst(p.*(limit->field), a.begin, a.end, text);
        }
        return MakeLeaf(op, joint, 0, a.begin, a.end);
      }
      case Ast::Kind::kName: {
        const std::string& n = a.name;
        if (n == "dt") return MakeConst(schema_.dt, a.begin, a.end, "dt");
        if (auto it = lets_.find(n); it != lets_.end()) return it->second;
        for (const std::string& failed : failed_lets_)
          if (failed == n) return nullptr;  // already reported
        if (const int slot = LoopSlot(n); slot >= 0)
          return MakeLeaf(OpCode::kLoopVar, slot, 0, a.begin, a.end);
        if (const double* v = FindParam(n)) return MakeConst(*v, a.begin, a.end, n);
        OpCode op;
        if (IsStateVariable(n, &op) || FindLimit(n)) {
          Error(a.begin, "`" + n + "` is indexed by joint; expected `" + n + "[JOINT]`");
          return nullptr;
        }
        if (n == "j") {
          Error(a.begin, "`j` is a joint index; expected it inside `[ ]`");
          return nullptr;
        }
        if (IsFunction(n)) {
          Error(a.begin, "`" + n + "` is a function; expected `" + n + "(…)`");
          return nullptr;
        }
        Error(a.begin, "unknown name `" + n +
                           "`; expected a parameter, a `let` name, dt, or an indexed variable");
        return nullptr;
      }
    }
    return nullptr;
  }

  const BindContext& c_;
  const EStateSchema& schema_;
  std::vector<BindError>* errors_;
  std::map<std::string, IrPtr> lets_;
  std::vector<std::string> failed_lets_;
  std::vector<std::string> loop_vars_;
};

// Printing with every index explicit.
int Precedence(const Ast& a) {
  switch (a.kind) {
    case Ast::Kind::kBinary:
      return (a.op == '+' || a.op == '-') ? 1 : 2;
    case Ast::Kind::kNeg:
      return 3;
    case Ast::Kind::kPow:
      return 4;
    default:
      return 5;
  }
}

class Printer {
 public:
  explicit Printer(const BindContext& c) : c_(c), schema_(*c.schema) {}

  std::string Index(const Ast& index) const {
    if (index.kind == Ast::Kind::kName && index.name == "j" && c_.joint >= 0)
      return std::to_string(c_.joint);
    if (index.kind == Ast::Kind::kName) {
      const int k = schema_.FindJoint(index.name);
      if (k >= 0) return std::to_string(k);
      return index.name;
    }
    return FormatShortest(index.number);
  }

  std::string PairNames() const {
    if (c_.pair < 0 || c_.pair >= schema_.num_pairs()) return "?";
    const GeometricPair& p = schema_.pairs[static_cast<size_t>(c_.pair)];
    return schema_.link_names[static_cast<size_t>(p.link)] + ", " +
           schema_.obstacle_names[static_cast<size_t>(p.obstacle)];
  }

  std::string Print(const Ast& a) const {
    switch (a.kind) {
      case Ast::Kind::kNumber:
        return FormatShortest(a.number);
      case Ast::Kind::kName:
        return a.name;
      case Ast::Kind::kIndexed:
        return a.name + "[" + Index(*a.args[0]) + "]";
      case Ast::Kind::kNeg:
        return "-" + Wrap(*a.args[0], 3, false);
      case Ast::Kind::kPow:
        return Wrap(*a.args[0], 5, false) + "^" + std::to_string(a.exponent);
      case Ast::Kind::kBinary: {
        const int p = Precedence(a);
        return Wrap(*a.args[0], p, false) + " " + a.op + " " + Wrap(*a.args[1], p, true);
      }
      case Ast::Kind::kCall: {
        std::string s = a.name + "(";
        const bool implicit_pair = (a.name == "distance" || a.name == "jab_u") ? a.args.empty()
                                   : a.name == "jab"                           ? a.args.size() == 1
                                                                               : false;
        if (implicit_pair) s += PairNames() + (a.args.empty() ? "" : ", ");
        for (size_t i = 0; i < a.args.size(); ++i) {
          if (i) s += ", ";
          const bool is_joint_index =
              a.name == "jab" && i + 1 == a.args.size() &&
              (a.args[i]->kind == Ast::Kind::kName || a.args[i]->kind == Ast::Kind::kNumber);
          s += is_joint_index ? Index(*a.args[i]) : Print(*a.args[i]);
        }
        return s + ")";
      }
    }
    return {};
  }

 private:
  std::string Wrap(const Ast& a, int parent, bool right) const {
    const int p = Precedence(a);
    const bool paren = p < parent || (right && p == parent && p <= 2);
    return paren ? "(" + Print(a) + ")" : Print(a);
  }

  const BindContext& c_;
  const EStateSchema& schema_;
};

}  // namespace

bool BindInequality(const Inequality& inequality, const BindContext& context, IrPtr* lhs,
                    IrPtr* rhs, std::vector<BindError>* errors) {
  Binder binder(context, errors);
  return binder.Bind(inequality, lhs, rhs);
}

std::string ExpandedText(const Inequality& inequality, const BindContext& context) {
  Printer printer(context);
  std::string s;
  for (const Let& let : inequality.lets)
    s += "let " + let.name + " = " + printer.Print(*let.value) + "; ";
  s += printer.Print(*inequality.lhs) + (inequality.less_equal ? " <= " : " >= ") +
       printer.Print(*inequality.rhs);
  return s;
}

bool IsReservedName(const std::string& name) {
  OpCode op;
  return name == "dt" || name == "j" || name == "let" || IsStateVariable(name, &op) ||
         FindLimit(name) != nullptr || IsFunction(name);
}

}  // namespace ccert::constraints::internal
