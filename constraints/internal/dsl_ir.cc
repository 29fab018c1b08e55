#include "constraints/internal/dsl_ir.h"

#include <bit>
#include <cmath>
#include <compare>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "model/diagnostics.h"

namespace ccert::constraints::internal {
namespace {

bool IsLeaf(OpCode op) {
  switch (op) {
    case OpCode::kConst:
    case OpCode::kQ:
    case OpCode::kQd:
    case OpCode::kQdd:
    case OpCode::kU:
    case OpCode::kDistance:
    case OpCode::kJab:
    case OpCode::kLoopVar:
      return true;
    default:
      return false;
  }
}

double ApplyDouble(OpCode op, int a, double x, double y) {
  switch (op) {
    case OpCode::kAdd:
      return x + y;
    case OpCode::kSub:
      return x - y;
    case OpCode::kMul:
      return x * y;
    case OpCode::kDiv:
      return x / y;
    case OpCode::kNeg:
      return -x;
    case OpCode::kPow:
      return IntegerPower(x, a);
    case OpCode::kSqrt:
      return ClampedSqrt(x);
    case OpCode::kAbs:
      return std::abs(x);
    case OpCode::kFloor:
      return std::floor(x);
    case OpCode::kCeil:
      return std::ceil(x);
    case OpCode::kMin:
      return std::fmin(x, y);
    case OpCode::kMax:
      return std::fmax(x, y);
    case OpCode::kEqualForms:
      return x;
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

const char* FunctionName(OpCode op) {
  switch (op) {
    case OpCode::kSqrt:
      return "sqrt";
    case OpCode::kAbs:
      return "abs";
    case OpCode::kFloor:
      return "floor";
    case OpCode::kCeil:
      return "ceil";
    case OpCode::kMin:
      return "min";
    case OpCode::kMax:
      return "max";
    case OpCode::kEqualForms:
      return "equal_forms";
    case OpCode::kMinOver:
      return "min_over";
    default:
      return "?";
  }
}

}  // namespace

IrPtr MakeConst(double value, int begin, int end, std::string text) {
  auto n = std::make_shared<IrNode>();
  n->op = OpCode::kConst;
  n->value = value;
  n->begin = begin;
  n->end = end;
  n->text = std::move(text);
  return n;
}

IrPtr MakeLeaf(OpCode op, int a, int b, int begin, int end) {
  auto n = std::make_shared<IrNode>();
  n->op = op;
  n->a = a;
  n->b = b;
  n->begin = begin;
  n->end = end;
  return n;
}

IrPtr MakeNode(OpCode op, std::vector<IrPtr> kids, int begin, int end, int a, int b) {
  auto n = std::make_shared<IrNode>();
  for (const IrPtr& k : kids) {
    n->depth = std::max(n->depth, k->depth + 1);
    n->size = std::min(n->size + k->size, 1L << 40);
    n->cost += k->cost;
  }
  if (op == OpCode::kMinOver && kids.size() == 3)  // {lo, hi, body}
    n->cost = 1.0 + kids[0]->cost + kids[1]->cost + (static_cast<double>(b) + 1.0) * kids[2]->cost;
  n->op = op;
  n->kids = std::move(kids);
  n->begin = begin;
  n->end = end;
  n->a = a;
  n->b = b;
  return n;
}

bool IsConst(const IrPtr& n, double value) { return n->op == OpCode::kConst && n->value == value; }

IrPtr Fold(const IrPtr& n) {
  if (IsLeaf(n->op)) return n;
  std::vector<IrPtr> kids;
  kids.reserve(n->kids.size());
  bool all_const = true;
  for (const IrPtr& k : n->kids) {
    kids.push_back(Fold(k));
    all_const = all_const && kids.back()->op == OpCode::kConst;
  }
  if (n->op == OpCode::kMinOver)
    return MakeNode(n->op, std::move(kids), n->begin, n->end, n->a, n->b);
  if (all_const) {
    const double y = kids.size() > 1 ? kids[1]->value : 0.0;
    return MakeConst(ApplyDouble(n->op, n->a, kids[0]->value, y), n->begin, n->end);
  }
  const auto same = [&](const IrPtr& k) {
    // Keep the outer node's source range for diagnostics.
    if (n->begin < 0 || (k->begin == n->begin && k->end == n->end)) return k;
    auto copy = std::make_shared<IrNode>(*k);
    copy->begin = n->begin;
    copy->end = n->end;
    return IrPtr(copy);
  };
  switch (n->op) {
    case OpCode::kAdd:
      if (IsConst(kids[0], 0.0)) return same(kids[1]);
      if (IsConst(kids[1], 0.0)) return same(kids[0]);
      break;
    case OpCode::kSub:
      if (IsConst(kids[1], 0.0)) return same(kids[0]);
      if (IsConst(kids[0], 0.0)) return Fold(MakeNode(OpCode::kNeg, {kids[1]}, n->begin, n->end));
      break;
    case OpCode::kMul:
      if (IsConst(kids[0], 0.0) || IsConst(kids[1], 0.0)) return MakeConst(0.0, n->begin, n->end);
      if (IsConst(kids[0], 1.0)) return same(kids[1]);
      if (IsConst(kids[1], 1.0)) return same(kids[0]);
      if (IsConst(kids[0], -1.0)) return Fold(MakeNode(OpCode::kNeg, {kids[1]}, n->begin, n->end));
      if (IsConst(kids[1], -1.0)) return Fold(MakeNode(OpCode::kNeg, {kids[0]}, n->begin, n->end));
      break;
    case OpCode::kDiv:
      if (IsConst(kids[1], 1.0)) return same(kids[0]);
      break;
    case OpCode::kNeg:
      if (kids[0]->op == OpCode::kNeg) return same(kids[0]->kids[0]);
      break;
    case OpCode::kPow:
      if (n->a == 1) return same(kids[0]);
      break;
    default:
      break;
  }
  return MakeNode(n->op, std::move(kids), n->begin, n->end, n->a, n->b);
}

int Degree(const IrPtr& n, const std::function<void(const IrNode&, const std::string&)>& report) {
  if (n->op == OpCode::kU) return 1;
  if (IsLeaf(n->op)) return 0;
  std::vector<int> d;
  int worst = 0;
  for (const IrPtr& k : n->kids) {
    d.push_back(Degree(k, report));
    worst = std::max(worst, d.back());
  }
  if (worst >= 2) return 2;
  switch (n->op) {
    case OpCode::kAdd:
    case OpCode::kSub:
    case OpCode::kNeg:
      return worst;
    case OpCode::kMul:
      if (d[0] == 1 && d[1] == 1) {
        report(*n, "is a product of two terms that depend on u");
        return 2;
      }
      return worst;
    case OpCode::kDiv:
      if (d[1] == 1) {
        report(*n, "divides by a term that depends on u");
        return 2;
      }
      return worst;
    case OpCode::kPow:
      if (d[0] == 1) {
        report(*n, "raises a term that depends on u to the power " + std::to_string(n->a));
        return 2;
      }
      return 0;
    default:
      if (worst == 1) {
        report(*n,
               std::string("applies `") + FunctionName(n->op) + "` to a term that depends on u");
        return 2;
      }
      return 0;
  }
}

IrPtr Derivative(const IrPtr& n, int joint) {
  const auto no_report = [](const IrNode&, const std::string&) {};
  if (Degree(n, no_report) == 0) return MakeConst(0.0);
  switch (n->op) {
    case OpCode::kU:
      return MakeConst(n->a == joint ? 1.0 : 0.0);
    case OpCode::kAdd:
    case OpCode::kSub:
      return Fold(MakeNode(n->op, {Derivative(n->kids[0], joint), Derivative(n->kids[1], joint)},
                           n->begin, n->end));
    case OpCode::kNeg:
      return Fold(MakeNode(OpCode::kNeg, {Derivative(n->kids[0], joint)}, n->begin, n->end));
    case OpCode::kMul:
      if (Degree(n->kids[0], no_report) == 0)
        return Fold(
            MakeNode(OpCode::kMul, {n->kids[0], Derivative(n->kids[1], joint)}, n->begin, n->end));
      return Fold(
          MakeNode(OpCode::kMul, {Derivative(n->kids[0], joint), n->kids[1]}, n->begin, n->end));
    case OpCode::kDiv:
      return Fold(
          MakeNode(OpCode::kDiv, {Derivative(n->kids[0], joint), n->kids[1]}, n->begin, n->end));
    default:
      // Precondition violated (not affine): no derivative exists.
      return MakeConst(std::numeric_limits<double>::quiet_NaN());
  }
}

std::vector<int> ControlJoints(const IrPtr& n) {
  std::set<int> joints;
  std::vector<const IrNode*> stack{n.get()};
  while (!stack.empty()) {
    const IrNode* node = stack.back();
    stack.pop_back();
    if (node->op == OpCode::kU) joints.insert(node->a);
    for (const IrPtr& k : node->kids) stack.push_back(k.get());
  }
  return {joints.begin(), joints.end()};
}

IrPtr WithZeroControl(const IrPtr& n) {
  if (n->op == OpCode::kU) return MakeConst(0.0, n->begin, n->end);
  if (IsLeaf(n->op)) return n;
  std::vector<IrPtr> kids;
  for (const IrPtr& k : n->kids) kids.push_back(WithZeroControl(k));
  return Fold(MakeNode(n->op, std::move(kids), n->begin, n->end, n->a, n->b));
}

std::string Key(const IrPtr& n) {
  switch (n->op) {
    case OpCode::kConst:
      return model::FormatShortest(n->value);
    case OpCode::kQ:
      return "q[" + std::to_string(n->a) + "]";
    case OpCode::kQd:
      return "qd[" + std::to_string(n->a) + "]";
    case OpCode::kQdd:
      return "qdd[" + std::to_string(n->a) + "]";
    case OpCode::kU:
      return "u[" + std::to_string(n->a) + "]";
    case OpCode::kDistance:
      return "distance#" + std::to_string(n->a);
    case OpCode::kJab:
      return "jab#" + std::to_string(n->a) + "[" + std::to_string(n->b) + "]";
    case OpCode::kLoopVar:
      return "$" + std::to_string(n->a);
    case OpCode::kAdd:
      return "(" + Key(n->kids[0]) + " + " + Key(n->kids[1]) + ")";
    case OpCode::kSub:
      return "(" + Key(n->kids[0]) + " - " + Key(n->kids[1]) + ")";
    case OpCode::kMul:
      return "(" + Key(n->kids[0]) + " * " + Key(n->kids[1]) + ")";
    case OpCode::kDiv:
      return "(" + Key(n->kids[0]) + " / " + Key(n->kids[1]) + ")";
    case OpCode::kNeg:
      return "(-" + Key(n->kids[0]) + ")";
    case OpCode::kPow:
      return "(" + Key(n->kids[0]) + " ^ " + std::to_string(n->a) + ")";
    default: {
      std::string s = std::string(FunctionName(n->op)) + "(";
      if (n->op == OpCode::kMinOver) s += "$" + std::to_string(n->a) + ", ";
      for (size_t i = 0; i < n->kids.size(); ++i) s += (i ? ", " : "") + Key(n->kids[i]);
      return s + ")";
    }
  }
}

namespace {

// Linear form: constant + Σ coefficient · atom, atoms keyed by Key().
void Linearize(const IrPtr& n, double scale, std::map<std::string, double>* atoms,
               double* constant) {
  switch (n->op) {
    case OpCode::kConst:
      *constant += scale * n->value;
      return;
    case OpCode::kAdd:
      Linearize(n->kids[0], scale, atoms, constant);
      Linearize(n->kids[1], scale, atoms, constant);
      return;
    case OpCode::kSub:
      Linearize(n->kids[0], scale, atoms, constant);
      Linearize(n->kids[1], -scale, atoms, constant);
      return;
    case OpCode::kNeg:
      Linearize(n->kids[0], -scale, atoms, constant);
      return;
    case OpCode::kMul:
      if (n->kids[0]->op == OpCode::kConst) {
        Linearize(n->kids[1], scale * n->kids[0]->value, atoms, constant);
        return;
      }
      if (n->kids[1]->op == OpCode::kConst) {
        Linearize(n->kids[0], scale * n->kids[1]->value, atoms, constant);
        return;
      }
      break;
    default:
      break;
  }
  (*atoms)[Key(n)] += scale;
}

}  // namespace

bool ConstantDifference(const IrPtr& hi, const IrPtr& lo, double* difference) {
  std::map<std::string, double> atoms;
  double constant = 0.0;
  Linearize(hi, 1.0, &atoms, &constant);
  Linearize(lo, -1.0, &atoms, &constant);
  for (const auto& [key, coefficient] : atoms)
    if (coefficient != 0.0) return false;
  *difference = constant;
  return std::isfinite(constant);
}

double EvaluateTree(const IrPtr& n, const EStateView<double>& sigma, std::span<const double> u,
                    double* loop_vars) {
  const size_t nj = sigma.q.size();
  switch (n->op) {
    case OpCode::kConst:
      return n->value;
    case OpCode::kQ:
      return sigma.q[static_cast<size_t>(n->a)];
    case OpCode::kQd:
      return sigma.qd[static_cast<size_t>(n->a)];
    case OpCode::kQdd:
      return sigma.qdd[static_cast<size_t>(n->a)];
    case OpCode::kU:
      return u[static_cast<size_t>(n->a)];
    case OpCode::kDistance:
      return sigma.distance[static_cast<size_t>(n->a)];
    case OpCode::kJab:
      return sigma.jab[static_cast<size_t>(n->a) * nj + static_cast<size_t>(n->b)];
    case OpCode::kLoopVar:
      return loop_vars[n->a];
    case OpCode::kMinOver: {
      const double first = std::ceil(EvaluateTree(n->kids[0], sigma, u, loop_vars));
      const double last = std::floor(EvaluateTree(n->kids[1], sigma, u, loop_vars));
      double best = std::numeric_limits<double>::infinity();
      long count = 0;
      for (double m = first; m <= last && count <= n->b; m += 1.0, ++count) {
        loop_vars[n->a] = m;
        best = std::fmin(best, EvaluateTree(n->kids[2], sigma, u, loop_vars));
      }
      return best;
    }
    default: {
      const double x = EvaluateTree(n->kids[0], sigma, u, loop_vars);
      const double y = n->kids.size() > 1 ? EvaluateTree(n->kids[1], sigma, u, loop_vars) : 0.0;
      return ApplyDouble(n->op, n->a, x, y);
    }
  }
}

namespace {

// Common sub-expressions of one program (its min_over bodies are programs of their own): each
// node gets the number of its structure (op, a, b, value bits, the numbers of its kids), and
// a structure met more than once outside the bodies is computed once and stored.
class SharedTerms {
 public:
  explicit SharedTerms(const IrPtr& root) { Count(root); }

  // The number of n's structure (numbering its sub-tree, bodies included, on first sight).
  int Number(const IrPtr& n) {
    if (auto it = number_.find(n.get()); it != number_.end()) return it->second;
    Signature sig{static_cast<int>(n->op), n->a, n->b, std::bit_cast<std::uint64_t>(n->value), {}};
    for (const IrPtr& k : n->kids) sig.kids.push_back(Number(k));
    const auto [it, added] = by_signature_.emplace(std::move(sig), static_cast<int>(uses_.size()));
    if (added) uses_.push_back(0);
    number_.emplace(n.get(), it->second);
    return it->second;
  }
  bool Shared(int number) const { return uses_[static_cast<size_t>(number)] > 1; }

 private:
  struct Signature {
    int op, a, b;
    std::uint64_t value;
    std::vector<int> kids;
    auto operator<=>(const Signature&) const = default;
  };
  void Count(const IrPtr& n) {
    if (IsLeaf(n->op)) return;
    ++uses_[static_cast<size_t>(Number(n))];
    const size_t kids = n->op == OpCode::kMinOver ? 2 : n->kids.size();  // not into the body
    for (size_t i = 0; i < kids; ++i) Count(n->kids[i]);
  }
  std::map<Signature, int> by_signature_;
  std::map<const IrNode*, int> number_;
  std::vector<int> uses_;
};

struct Emitter {
  ProgramStore* store;
  SharedTerms shared;
  std::vector<Instruction> code;
  std::map<int, int> temporary_of;  // structure number → temporary holding its value
  int depth = 0, max_depth = 0;

  void Push(Instruction ins, int delta) {
    code.push_back(ins);
    depth += delta;
    max_depth = std::max(max_depth, depth);
  }

  void EmitNode(const IrPtr& n) {
    if (IsLeaf(n->op)) {
      Push({n->op, n->a, n->b, n->value}, 1);
      return;
    }
    const int number = shared.Number(n);
    if (auto it = temporary_of.find(number); it != temporary_of.end()) {
      Push({OpCode::kLoad, it->second, 0, 0.0}, 1);
      return;
    }
    if (n->op == OpCode::kMinOver) {
      EmitNode(n->kids[0]);
      EmitNode(n->kids[1]);
      const ProgramRef body = Emit(n->kids[2], store);
      store->programs.push_back(body);
      const int index = static_cast<int>(store->programs.size()) - 1;
      max_depth = std::max(max_depth, body.max_depth);  // conservatively flag deep bodies
      Push({OpCode::kMinOver, index, n->a, static_cast<double>(n->b)}, -1);
    } else {
      for (const IrPtr& k : n->kids) EmitNode(k);
      Push({n->op, n->a, n->b, 0.0}, 1 - static_cast<int>(n->kids.size()));
    }
    const int next = static_cast<int>(temporary_of.size());
    if (shared.Shared(number) && next < kMaxTemporaries) {
      Push({OpCode::kStore, next, 0, 0.0}, 0);
      temporary_of.emplace(number, next);
    }
  }
};

}  // namespace

ProgramRef Emit(const IrPtr& n, ProgramStore* store) {
  Emitter emitter{store, SharedTerms(n), {}, {}, 0, 0};
  emitter.EmitNode(n);
  const std::vector<Instruction>& code = emitter.code;
  const int max_depth = emitter.max_depth;
  ProgramRef ref;
  ref.begin = static_cast<std::int32_t>(store->code.size());
  ref.size = static_cast<std::int32_t>(code.size());
  ref.max_depth = max_depth;
  store->code.insert(store->code.end(), code.begin(), code.end());
  return ref;
}

void Visit(const IrPtr& n, const std::function<void(const IrNode&)>& visit) {
  visit(*n);
  for (const IrPtr& k : n->kids) Visit(k, visit);
}

}  // namespace ccert::constraints::internal
