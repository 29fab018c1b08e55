#include "reachability/zero_control_proof.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

#include "reachability/tight_interval.h"

namespace ccert::reachability {
namespace {

using constraints::OpCode;
constexpr double kInf = std::numeric_limits<double>::infinity();

// An e-state variable a row reads: q/q̇/q̈ of joint a, the distance of pair a, or J_AB of
// pair a and joint b.
struct Var {
  OpCode kind = OpCode::kQ;
  int a = 0, b = 0;
  bool operator<(const Var& o) const { return std::tie(kind, a, b) < std::tie(o.kind, o.a, o.b); }
};

void CollectVars(const constraints::ProgramStore& store, const constraints::ProgramRef& p,
                 std::set<Var>* out, int depth) {
  if (depth > 16) return;
  for (int i = p.begin; i < p.begin + p.size; ++i) {
    const constraints::Instruction& ins = store.code[static_cast<size_t>(i)];
    switch (ins.op) {
      case OpCode::kQ:
      case OpCode::kQd:
      case OpCode::kQdd:
      case OpCode::kDistance:
        out->insert({ins.op, ins.a, 0});
        break;
      case OpCode::kJab:
        out->insert({ins.op, ins.a, ins.b});
        break;
      case OpCode::kMinOver:
        CollectVars(store, store.programs[static_cast<size_t>(ins.a)], out, depth + 1);
        break;
      default:
        break;
    }
  }
}

// The variables b and the guard of `row` read, in a canonical order.
std::vector<Var> RowVars(const constraints::ConstraintSet& set, int row) {
  const constraints::RowProgram& p = set.row_programs()[static_cast<size_t>(row)];
  std::set<Var> vars;
  CollectVars(set.store(), p.b, &vars, 0);
  if (p.guard.size > 0) CollectVars(set.store(), p.guard, &vars, 0);
  return {vars.begin(), vars.end()};
}

// The e-state box of the domain, as the evaluator's views need it.
// Bounds use TightInterval: a row whose bound is exactly 0 somewhere (F_P at q = q_M, F_O at
// d = 0) is proved ≥ 0 in one box instead of never.
using Scalar = TightInterval;

struct Box {
  std::vector<Scalar> q, qd, qdd, distance, jab;
  const Scalar& at(const Var& v, size_t n) const { return const_cast<Box*>(this)->at(v, n); }
  Scalar& at(const Var& v, size_t n) {
    switch (v.kind) {
      case OpCode::kQ:
        return q[static_cast<size_t>(v.a)];
      case OpCode::kQd:
        return qd[static_cast<size_t>(v.a)];
      case OpCode::kQdd:
        return qdd[static_cast<size_t>(v.a)];
      case OpCode::kDistance:
        return distance[static_cast<size_t>(v.a)];
      default:
        return jab[static_cast<size_t>(v.a) * n + static_cast<size_t>(v.b)];
    }
  }
};

Scalar Range(double lo, double hi) {
  return (lo <= hi) ? Scalar(lo, hi) : Scalar(Interval::Entire());
}

Box DomainBox(const constraints::EStateSchema& schema) {
  Box box;
  for (const constraints::JointParameters& lim : schema.joint_limits) {
    box.q.push_back(Range(lim.q_min, lim.q_max));
    box.qd.push_back(Range(lim.qd_min, lim.qd_max));
    box.qdd.push_back(Range(lim.qdd_min, lim.qdd_max));
  }
  box.distance.assign(schema.pairs.size(), Scalar(0.0, kInf));
  box.jab.assign(schema.pairs.size() * schema.joint_limits.size(), Scalar(Interval::Entire()));
  return box;
}

// The split point of an interval: its midpoint; for an unbounded one a point that makes the
// bounded half grow geometrically ([0, ∞) splits at 1, [1, ∞) at 2, …).
double SplitPoint(const Scalar& x) {
  const double lo = x.lower(), hi = x.upper();
  if (std::isfinite(lo) && std::isfinite(hi)) return 0.5 * lo + 0.5 * hi;
  if (std::isfinite(lo)) return std::max(2.0 * lo, lo + 1.0);
  if (std::isfinite(hi)) return std::min(2.0 * hi, hi - 1.0);
  return 0.0;
}

double Width(const Scalar& x) {
  return std::isfinite(x.lower()) && std::isfinite(x.upper()) ? x.upper() - x.lower() : kInf;
}

// The longest tree a certificate may hold: 2 · leaves − 1 tokens for ProveZeroControl's
// largest budget (kMaxZeroControlLeaves), so a tampered file cannot make the checker split
// without end.
constexpr size_t kMaxTreeTokens = 2 * static_cast<size_t>(kMaxZeroControlLeaves);

enum class Leaf { kProved, kOpen };

struct LeafValue {
  Leaf leaf = Leaf::kOpen;
  double bound = 0;  // lower bound of b, +∞ when the guard is false
};

LeafValue EvaluateLeaf(const constraints::ConstraintSet& set, int row, const Box& box) {
  const constraints::RowProgram& p = set.row_programs()[static_cast<size_t>(row)];
  const constraints::EStateView<Scalar> sigma{box.q, box.qd, box.qdd, box.distance, box.jab};
  if (p.guard.size > 0) {
    const Scalar h = constraints::Evaluate(set.store(), p.guard, sigma);
    if (h.lower() > 0.0) return {Leaf::kProved, kInf};
  }
  const Scalar b = constraints::Evaluate(set.store(), p.b, sigma);
  return {b.lower() >= 0.0 ? Leaf::kProved : Leaf::kOpen, b.lower()};
}

// A point of the box where the guard holds and b < 0: u = 0 violates the row there.
std::string Counterexample(const constraints::ConstraintSet& set,
                           const constraints::EStateSchema& schema, int row,
                           const std::vector<Var>& vars, const Box& box) {
  const size_t n = schema.joint_limits.size();
  std::vector<double> q(n), qd(n), qdd(n), distance(box.distance.size()), jab(box.jab.size());
  auto point = [](const Scalar& x) { return x.interval().mid(); };
  for (size_t j = 0; j < n; ++j) {
    q[j] = point(box.q[j]);
    qd[j] = point(box.qd[j]);
    qdd[j] = point(box.qdd[j]);
  }
  for (size_t i = 0; i < distance.size(); ++i) distance[i] = point(box.distance[i]);
  for (size_t i = 0; i < jab.size(); ++i) jab[i] = point(box.jab[i]);
  const constraints::EStateView<double> sigma{q, qd, qdd, distance, jab};
  const constraints::RowProgram& p = set.row_programs()[static_cast<size_t>(row)];
  if (p.guard.size > 0 && constraints::Evaluate(set.store(), p.guard, sigma) > 0.0) return "";
  const double b = constraints::Evaluate(set.store(), p.b, sigma);
  if (!(b < 0.0)) return "";
  std::string at;
  for (const Var& v : vars) {
    std::string name;
    double value = 0.0;
    switch (v.kind) {
      case OpCode::kQ:
        name = "q[" + schema.joint_names[static_cast<size_t>(v.a)] + "]";
        value = q[static_cast<size_t>(v.a)];
        break;
      case OpCode::kQd:
        name = "qd[" + schema.joint_names[static_cast<size_t>(v.a)] + "]";
        value = qd[static_cast<size_t>(v.a)];
        break;
      case OpCode::kQdd:
        name = "qdd[" + schema.joint_names[static_cast<size_t>(v.a)] + "]";
        value = qdd[static_cast<size_t>(v.a)];
        break;
      case OpCode::kDistance:
        name = "d" + std::to_string(v.a);
        value = distance[static_cast<size_t>(v.a)];
        break;
      default:
        continue;
    }
    at += (at.empty() ? "" : ", ") + name + " = " + model::FormatShortest(value);
  }
  return "u = 0 is not admissible where " + set.rows()[static_cast<size_t>(row)].label +
         " bounds a·u by " + model::FormatShortest(b) + " < 0" +
         (at.empty() ? "" : " (at " + at + ")");
}

void Split(const Box& box, const Var& v, size_t n, Box* left, Box* right) {
  *left = box;
  *right = box;
  const Scalar x = box.at(v, n);
  const double s = SplitPoint(x);
  left->at(v, n) = Scalar(x.lower(), s);
  right->at(v, n) = Scalar(s, x.upper());
}

ZeroControlRowProof ProveRow(const constraints::ConstraintSet& set,
                             const constraints::EStateSchema& schema, int row, long max_leaves) {
  ZeroControlRowProof out;
  out.row = row;
  out.min_bound = kInf;
  const std::vector<Var> vars = RowVars(set, row);
  const size_t n = schema.joint_limits.size();
  // Depth first, left before right: the tree string is the preorder of the decisions.
  std::vector<Box> stack{DomainBox(schema)};
  std::string tree;
  while (!stack.empty()) {
    Box box = std::move(stack.back());
    stack.pop_back();
    const LeafValue value = EvaluateLeaf(set, row, box);
    if (value.leaf == Leaf::kProved) {
      tree += tree.empty() ? "L" : " L";
      ++out.leaves;
      out.min_bound = std::min(out.min_bound, value.bound);
      continue;
    }
    const std::string cex = Counterexample(set, schema, row, vars, box);
    if (!cex.empty()) {
      out.failure = cex;
      return out;
    }
    if (vars.empty() || out.leaves + static_cast<long>(stack.size()) >= max_leaves) {
      out.failure = "the bound of " + set.rows()[static_cast<size_t>(row)].label +
                    " is not proved >= 0 within " + std::to_string(max_leaves) + " boxes";
      return out;
    }
    size_t widest = 0;
    for (size_t v = 1; v < vars.size(); ++v)
      if (Width(box.at(vars[v], n)) > Width(box.at(vars[widest], n))) widest = v;
    Box left, right;
    Split(box, vars[widest], n, &left, &right);
    tree += (tree.empty() ? "S" : " S") + std::to_string(widest);
    stack.push_back(std::move(right));
    stack.push_back(std::move(left));
  }
  out.proved = true;
  out.tree = std::move(tree);
  return out;
}

std::string QuoteLabel(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

ZeroControlResult ProveZeroControl(const constraints::ConstraintSet& set,
                                   const constraints::EStateSchema& schema, long max_leaves,
                                   std::chrono::steady_clock::time_point deadline) {
  max_leaves = std::min(max_leaves, kMaxZeroControlLeaves);
  ZeroControlResult out;
  for (int r = 0; r < set.num_rows(); ++r) {
    if (std::chrono::steady_clock::now() > deadline) {
      out.deadline_hit = true;
      out.failure = "the time budget ran out before row " +
                    set.rows()[static_cast<size_t>(r)].label + " was proved";
      return out;
    }
    ZeroControlRowProof p = ProveRow(set, schema, r, max_leaves);
    out.leaves += p.leaves;
    const bool proved = p.proved;
    if (!proved) out.failure = p.failure;
    out.rows.push_back(std::move(p));
    if (!proved) return out;
  }
  out.proved = true;
  return out;
}

std::string FormatZeroControlProof(const constraints::ConstraintSet& set,
                                   const ZeroControlResult& result) {
  std::ostringstream o;
  o << "witness_control zero\n";
  o << "domain joint_limits nonnegative_distance\n";
  o << "rows " << result.rows.size() << "\n";
  for (const ZeroControlRowProof& p : result.rows)
    o << "row " << QuoteLabel(set.rows()[static_cast<size_t>(p.row)].label) << " leaves "
      << p.leaves << " tree " << p.tree << "\n";
  return o.str();
}

namespace {

// Reads a quoted label at the start of `s`; the rest of the line after it in `rest`.
bool ReadQuoted(const std::string& s, std::string* label, std::string* rest) {
  if (s.empty() || s[0] != '"') return false;
  label->clear();
  for (size_t i = 1; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      *label += s[++i];
    } else if (s[i] == '"') {
      *rest = s.substr(i + 1);
      return true;
    } else {
      *label += s[i];
    }
  }
  return false;
}

// Re-checks one tree: every "L" leaf evaluates to a proof, every "S<v>" splits variable v.
bool CheckTree(const constraints::ConstraintSet& set, const constraints::EStateSchema& schema,
               int row, const std::vector<std::string>& tokens, long* leaves, double* min_bound,
               std::string* error) {
  const std::vector<Var> vars = RowVars(set, row);
  const size_t n = schema.joint_limits.size();
  std::vector<Box> stack{DomainBox(schema)};
  size_t next = 0;
  while (!stack.empty()) {
    if (next >= tokens.size()) {
      *error = "the tree ends before every box is decided";
      return false;
    }
    Box box = std::move(stack.back());
    stack.pop_back();
    const std::string& t = tokens[next++];
    if (t == "L") {
      const LeafValue value = EvaluateLeaf(set, row, box);
      if (value.leaf != Leaf::kProved) {
        *error =
            "a leaf does not prove b >= 0 (lower bound " + model::FormatShortest(value.bound) + ")";
        return false;
      }
      ++*leaves;
      *min_bound = std::min(*min_bound, value.bound);
      continue;
    }
    size_t v = 0;
    if (t.size() < 2 || t.size() > 7 || t[0] != 'S' ||
        t.find_first_not_of("0123456789", 1) != std::string::npos ||
        (v = std::stoul(t.substr(1))) >= vars.size()) {
      *error = "bad tree token '" + t + "'";
      return false;
    }
    Box left, right;
    Split(box, vars[v], n, &left, &right);
    stack.push_back(std::move(right));
    stack.push_back(std::move(left));
  }
  if (next != tokens.size()) {
    *error = "the tree has tokens after every box is decided";
    return false;
  }
  return true;
}

}  // namespace

model::LoadResult<ZeroControlCheck> CheckZeroControlProof(const std::string& body,
                                                          const std::string& file, int first_line,
                                                          const constraints::ConstraintSet& set,
                                                          const constraints::EStateSchema& schema) {
  model::LoadResult<ZeroControlCheck> out;
  ZeroControlCheck check;
  check.min_bound = kInf;
  std::istringstream in(body);
  std::string line;
  int line_no = first_line;
  auto error = [&](const std::string& message) {
    out.diagnostics.Error({file, std::max(line_no, 1), 1}, message, line);
  };
  std::map<std::string, int> row_of;
  for (int r = 0; r < set.num_rows(); ++r)
    row_of.emplace(set.rows()[static_cast<size_t>(r)].label, r);
  std::set<int> seen;
  int stated_rows = -1;
  int index = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const int this_index = index++;
    if (this_index == 0) {
      if (line != "witness_control zero") error("expected 'witness_control zero'");
    } else if (this_index == 1) {
      if (line != "domain joint_limits nonnegative_distance")
        error("expected 'domain joint_limits nonnegative_distance'");
    } else if (this_index == 2) {
      if (line.rfind("rows ", 0) != 0 || line.size() < 6 ||
          line.find_first_not_of("0123456789", 5) != std::string::npos) {
        error("expected 'rows N'");
      } else {
        stated_rows = std::stoi(line.substr(5, 9));
      }
    } else {
      std::string label, rest;
      if (line.rfind("row ", 0) != 0 || !ReadQuoted(line.substr(4), &label, &rest)) {
        error("expected 'row \"LABEL\" leaves N tree ...'");
      } else {
        std::istringstream fields(rest);
        std::string leaves_word, tree_word;
        long leaves = 0;
        fields >> leaves_word >> leaves >> tree_word;
        std::vector<std::string> tokens;
        for (std::string t; fields >> t && tokens.size() <= kMaxTreeTokens;) tokens.push_back(t);
        const auto it = row_of.find(label);
        if (leaves_word != "leaves" || tree_word != "tree" || tokens.empty()) {
          error("expected 'row \"LABEL\" leaves N tree ...'");
        } else if (tokens.size() > kMaxTreeTokens) {
          error("a tree of more than " + std::to_string(kMaxTreeTokens) +
                " tokens: larger than any proof ccert writes");
        } else if (it == row_of.end()) {
          error("the case has no control row " + model::Quoted(label));
        } else if (!seen.insert(it->second).second) {
          error("row " + model::Quoted(label) + " is proved twice");
        } else {
          std::string why;
          long counted = 0;
          if (!CheckTree(set, schema, it->second, tokens, &counted, &check.min_bound, &why)) {
            check.error = "row " + label + ": " + why;
          } else if (counted != leaves) {
            check.error = "row " + label + ": the tree has " + std::to_string(counted) +
                          " leaves, the line says " + std::to_string(leaves);
          }
          check.leaves += counted;
        }
      }
    }
    ++line_no;
  }
  if (out.diagnostics.has_errors()) return out;
  if (index < 3) {
    error("the section ends before its 'rows N' line");
    return out;
  }
  check.rows = static_cast<int>(seen.size());
  if (check.error.empty() && stated_rows != static_cast<int>(seen.size()))
    check.error = "the section says " + std::to_string(stated_rows) + " rows and lists " +
                  std::to_string(seen.size());
  if (check.error.empty() && static_cast<int>(seen.size()) != set.num_rows()) {
    for (int r = 0; r < set.num_rows(); ++r)
      if (seen.count(r) == 0) {
        check.error = "row " + set.rows()[static_cast<size_t>(r)].label + " has no proof";
        break;
      }
  }
  check.ok = check.error.empty();
  out.value = check;
  return out;
}

}  // namespace ccert::reachability
