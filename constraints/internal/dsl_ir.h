// Bound expression trees of the constraint DSL (names resolved against the schema): constant
// folding, the affinity check in u, symbolic derivatives, tree-walk evaluation and code
// generation to the flat programs of constraints/expression.h. Standard library only.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "constraints/expression.h"

namespace ccert::constraints::internal {

struct IrNode;
using IrPtr = std::shared_ptr<const IrNode>;

/// A node: op as in OpCode. Leaves: kConst (value; `text` names a folded parameter such as
/// "q_max[2]"), kQ/kQd/kQdd/kU (a = joint), kDistance (a = pair), kJab (a = pair,
/// b = joint), kLoopVar (a = slot). kPow: a = exponent. kMinOver: kids {lo, hi, body},
/// a = slot, b = span (hi − lo, a non-negative integer).
struct IrNode {
  OpCode op = OpCode::kConst;
  double value = 0.0;
  int a = 0, b = 0;
  std::vector<IrPtr> kids;
  int begin = -1, end = -1;  // source byte range (-1 when synthesised)
  std::string text;
  int depth = 1;  // longest path to a leaf
  long size = 1;  // nodes of the tree with shared sub-trees counted each time
  /// Operations one evaluation runs: a min_over body counts once per value of its variable
  /// (span + 1 times), so nested min_overs multiply.
  double cost = 1.0;
};

/// Bounds that keep every recursive pass (fold, derivative, emit) cheap and shallow.
inline constexpr int kMaxTreeDepth = 200;
inline constexpr long kMaxTreeSize = 20000;
/// Largest evaluation cost (IrNode::cost) of one constraint: the analyses evaluate each row
/// millions of times, and the time budget cannot interrupt one evaluation.
inline constexpr double kMaxEvaluationCost = 100000.0;

IrPtr MakeConst(double value, int begin = -1, int end = -1, std::string text = {});
IrPtr MakeLeaf(OpCode op, int a, int b, int begin, int end);
IrPtr MakeNode(OpCode op, std::vector<IrPtr> kids, int begin, int end, int a = 0, int b = 0);

bool IsConst(const IrPtr& n, double value);

/// Folds constant sub-trees with the evaluator's double semantics and removes neutral
/// elements (x + 0, x * 1, 0 * x, x / 1, -(-x), x ^ 1).
IrPtr Fold(const IrPtr& n);

/// 0: does not read u; 1: affine in u (and reads it); 2: not affine. `report` is called
/// once, at the innermost non-affine sub-tree, with its node and the reason.
int Degree(const IrPtr& n, const std::function<void(const IrNode&, const std::string&)>& report);

/// ∂n/∂u_joint of an affine (Degree ≤ 1) tree, folded.
IrPtr Derivative(const IrPtr& n, int joint);

/// The joints j whose u[j] the tree reads, ascending (∂n/∂u_i is 0 for every other i).
std::vector<int> ControlJoints(const IrPtr& n);

/// n with u = 0, folded.
IrPtr WithZeroControl(const IrPtr& n);

/// Canonical text of a tree (used as a structural key and for the min_over span check).
std::string Key(const IrPtr& n);

/// hi − lo when it is provably a constant (linear forms over the same atoms), else false.
bool ConstantDifference(const IrPtr& hi, const IrPtr& lo, double* difference);

/// Tree-walk evaluation in double, with the same semantics as the programs.
double EvaluateTree(const IrPtr& n, const EStateView<double>& sigma, std::span<const double> u,
                    double* loop_vars);

/// Appends the program of `n` (and of its min_over bodies) to `store`; returns its reference.
/// max_depth > kMaxStackDepth means the expression is too deep to run.
ProgramRef Emit(const IrPtr& n, ProgramStore* store);

/// Calls `visit` on every node.
void Visit(const IrPtr& n, const std::function<void(const IrNode&)>& visit);

}  // namespace ccert::constraints::internal
