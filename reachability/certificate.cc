#include "reachability/certificate.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>

#include "reachability/interval_jet.h"
#include "reachability/parallel.h"

namespace ccert::reachability {
namespace {

// Exact text of a double: C99 hex float ("0x1.8p+0"), read back by strtod.
std::string Hex(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

// A name as a double-quoted string: \\, \" and every control character escaped (\n, \r,
// \t, else \xHH), so that any joint name (spaces, quotes, newlines) reads back exactly.
std::string QuotedName(const std::string& name) {
  std::string out = "\"";
  for (const char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Reads QuotedName's text, which must make up the rest of `text`; nullopt when malformed.
std::optional<std::string> UnquotedName(std::string_view text) {
  if (text.size() < 2 || text.front() != '"' || text.back() != '"') return std::nullopt;
  std::string out;
  for (size_t i = 1; i + 1 < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') return std::nullopt;  // an unescaped quote inside
    if (c != '\\') {
      out += c;
      continue;
    }
    if (++i + 1 >= text.size()) return std::nullopt;
    switch (text[i]) {
      case '\\':
      case '"':
        out += text[i];
        break;
      case 'n':
        out += '\n';
        break;
      case 'r':
        out += '\r';
        break;
      case 't':
        out += '\t';
        break;
      case 'x': {
        if (i + 3 >= text.size()) return std::nullopt;
        const int hi = HexDigit(text[i + 1]), lo = HexDigit(text[i + 2]);
        if (hi < 0 || lo < 0) return std::nullopt;
        out += static_cast<char>(hi * 16 + lo);
        i += 2;
        break;
      }
      default:
        return std::nullopt;
    }
  }
  return out;
}

// Whitespace-separated words of a line with the column (1-based) where each starts.
struct Word {
  std::string text;
  int column = 0;
};
std::vector<Word> Split(const std::string& line) {
  std::vector<Word> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    words.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return words;
}

bool ParseInt(const std::string& s, int* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (*end != '\0' || v < -1000000000L || v > 1000000000L) return false;
  *out = static_cast<int>(v);
  return true;
}

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0' || std::isnan(v)) return false;
  *out = v;
  return true;
}

}  // namespace

std::optional<JointCertificate> CertificateOf(const JointSystem& system,
                                              const InductionResult& result) {
  if (result.status != InductionStatus::kProved) return std::nullopt;
  if (static_cast<int>(result.base.size()) != result.k) return std::nullopt;
  JointCertificate c;
  c.joint = system.joint;
  c.joint_name = system.joint_name;
  c.k = result.k;
  for (const BnbOutcome& b : result.base) {
    if (!b.tree_complete) return std::nullopt;
    c.obligations.push_back(b.tree);
  }
  if (!result.step.tree_complete) return std::nullopt;
  c.obligations.push_back(result.step.tree);
  return c;
}

namespace {

// The compact text of a proof tree (format 3): nodes in preorder as tokens without blanks,
// on lines "T tokens" of at most kTreeLineWidth characters. A token is
//   a … z   a split at the midpoint of its box along dimension 0 … 25 (how the search cuts),
//   P       a proved leaf (its margin is not stored: the re-check computes it),
//   X       a pruned leaf,
//   E       a leaf proved in exact arithmetic with margin 0 (the re-check decides it again),
//   S<dim>,<point>;         a split at the given point (hex float),
//   C<step>,<side>,<rows>;  binding-row cases, rows separated by commas.
// Typically one byte per node, where the line format of format 2 ("S 1 0x1.8p-3", "P
// 0x1.2p-17") took about twenty.
constexpr size_t kTreeLineWidth = 96;

void AppendToken(const ProofNode& n, std::string* token) {
  switch (n.kind) {
    case ProofNode::kSplit:
      if (n.midpoint && n.dim >= 0 && n.dim < 26) {
        *token += static_cast<char>('a' + n.dim);
      } else {
        *token += "S" + std::to_string(n.dim) + "," + Hex(n.at) + ";";
      }
      return;
    case ProofNode::kCases:
      *token += "C" + std::to_string(n.step) + "," + std::to_string(n.side);
      for (int r : n.rows) *token += "," + std::to_string(r);
      *token += ";";
      return;
    case ProofNode::kProved:
      *token += "P";
      return;
    case ProofNode::kPruned:
      *token += "X";
      return;
    case ProofNode::kExact:
      *token += "E";
      return;
  }
}

void WriteTree(const std::vector<ProofNode>& tree, std::ostringstream& o) {
  std::string line;
  for (const ProofNode& n : tree) {
    std::string token;
    AppendToken(n, &token);
    if (!line.empty() && line.size() + token.size() > kTreeLineWidth) {
      o << "T " << line << "\n";
      line.clear();
    }
    line += token;
  }
  if (!line.empty()) o << "T " << line << "\n";
}

// Comma-separated integers up to the closing ';' of `text` from `*at`; false when malformed.
bool ReadIntList(std::string_view text, size_t* at, std::vector<int>* out) {
  const size_t end = text.find(';', *at);
  if (end == std::string_view::npos) return false;
  std::string_view body = text.substr(*at, end - *at);
  *at = end + 1;
  while (true) {
    const size_t comma = body.find(',');
    int v = 0;
    if (!ParseInt(std::string(body.substr(0, comma)), &v)) return false;
    out->push_back(v);
    if (comma == std::string_view::npos) return true;
    body.remove_prefix(comma + 1);
  }
}

// Reads the tokens of one "T" line into `tree`, at most `*nodes_left` of them; "" or why not,
// with the column of the token (1-based, in the line) in `*column`.
std::string ReadTreeTokens(std::string_view text, int first_column, long* nodes_left,
                           std::vector<ProofNode>* tree, int* column) {
  size_t at = 0;
  while (at < text.size()) {
    *column = first_column + static_cast<int>(at);
    if (*nodes_left <= 0) return "more nodes than the obligation's count";
    const char c = text[at++];
    ProofNode n;
    if (c >= 'a' && c <= 'z') {
      n.kind = ProofNode::kSplit;
      n.dim = c - 'a';
      n.midpoint = true;
    } else if (c == 'P') {
      n.kind = ProofNode::kProved;
    } else if (c == 'X') {
      n.kind = ProofNode::kPruned;
    } else if (c == 'E') {
      n.kind = ProofNode::kExact;
    } else if (c == 'S') {
      n.kind = ProofNode::kSplit;
      const size_t comma = text.find(',', at), end = text.find(';', at);
      if (comma == std::string_view::npos || end == std::string_view::npos || comma > end ||
          !ParseInt(std::string(text.substr(at, comma - at)), &n.dim) ||
          !ParseDouble(std::string(text.substr(comma + 1, end - comma - 1)), &n.at) ||
          !std::isfinite(n.at))
        return "expected S<dimension>,<finite split point>;";
      at = end + 1;
    } else if (c == 'C') {
      n.kind = ProofNode::kCases;
      std::vector<int> fields;
      if (!ReadIntList(text, &at, &fields) || fields.size() < 2)
        return "expected C<step>,<side>,<rows…>;";
      n.step = fields[0];
      n.side = fields[1];
      n.rows.assign(fields.begin() + 2, fields.end());
    } else {
      return std::string("unknown proof node `") + c + "` (a-z, P, X, E, S…;, C…;)";
    }
    tree->push_back(std::move(n));
    --*nodes_left;
  }
  return "";
}

}  // namespace

std::string FormatJointProofs(const std::vector<JointCertificate>& joints) {
  std::ostringstream o;
  o << "# Proof of the decoupled joint compatibility by k-induction. Obligation m < k: from\n"
       "# the initial set; m = k: the induction step over the e-state limits. Nodes in\n"
       "# preorder on lines \"T …\": a-z split at the midpoint along dimension 0-25, P proved,\n"
       "# X pruned, E exact (margin 0), S<dim>,<point>; split, C<step>,<side>,<rows>; cases.\n";
  for (const JointCertificate& j : joints) {
    o << "joint " << j.joint << " " << QuotedName(j.joint_name) << "\n";
    o << "k " << j.k << "\n";
    for (size_t m = 0; m < j.obligations.size(); ++m) {
      o << "obligation " << m << " " << j.obligations[m].size() << "\n";
      WriteTree(j.obligations[m], o);
    }
    o << "end\n";
  }
  return o.str();
}

model::LoadResult<std::vector<JointCertificate>> ParseJointProofs(const std::string& text,
                                                                  const std::string& file,
                                                                  int first_line) {
  model::LoadResult<std::vector<JointCertificate>> result;
  std::vector<JointCertificate> joints;
  std::istringstream in(text);
  std::string line;
  int line_no = first_line - 1;
  auto fail = [&](int column, const std::string& message) {
    result.diagnostics.Error({file, line_no, column}, message, line);
    return result;
  };
  JointCertificate* joint = nullptr;
  long nodes_left = 0;
  std::vector<ProofNode>* tree = nullptr;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<Word> w = Split(line);
    if (w.empty() || w[0].text[0] == '#') continue;
    const std::string& key = w[0].text;
    if (nodes_left > 0 && key == "T" && w.size() == 2) {
      int column = w[1].column;
      const std::string error = ReadTreeTokens(w[1].text, w[1].column, &nodes_left, tree, &column);
      if (!error.empty()) return fail(column, error);
      continue;
    }
    if (nodes_left > 0) {
      // Format 2's one node per line (still read).
      ProofNode n;
      if (key == "S" && w.size() == 3) {
        n.kind = ProofNode::kSplit;
        if (!ParseInt(w[1].text, &n.dim)) return fail(w[1].column, "expected a dimension");
        if (!ParseDouble(w[2].text, &n.at) || !std::isfinite(n.at))
          return fail(w[2].column, "expected a finite split point");
      } else if (key == "C" && w.size() >= 3) {
        n.kind = ProofNode::kCases;
        if (!ParseInt(w[1].text, &n.step)) return fail(w[1].column, "expected a step");
        if (!ParseInt(w[2].text, &n.side)) return fail(w[2].column, "expected a side (-1 or 1)");
        for (size_t i = 3; i < w.size(); ++i) {
          int r = 0;
          if (!ParseInt(w[i].text, &r)) return fail(w[i].column, "expected a row index");
          n.rows.push_back(r);
        }
      } else if (key == "P" && w.size() == 2) {
        n.kind = ProofNode::kProved;
        if (!ParseDouble(w[1].text, &n.margin)) return fail(w[1].column, "expected a margin");
      } else if (key == "X" && w.size() == 1) {
        n.kind = ProofNode::kPruned;
      } else {
        return fail(w[0].column,
                    "expected proof nodes (T tokens…) or a node line (S dim at, C step side "
                    "rows…, P margin, X)");
      }
      tree->push_back(std::move(n));
      --nodes_left;
      continue;
    }
    if (key == "joint" && w.size() >= 3 && joint == nullptr) {
      joints.emplace_back();
      joint = &joints.back();
      if (!ParseInt(w[1].text, &joint->joint) || joint->joint < 0)
        return fail(w[1].column, "expected a joint index");
      // The name is the rest of the line, quoted (it may hold blanks).
      std::string_view rest = std::string_view(line).substr(static_cast<size_t>(w[2].column - 1));
      while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t' || rest.back() == '\r'))
        rest.remove_suffix(1);
      const std::optional<std::string> name = UnquotedName(rest);
      if (!name)
        return fail(w[2].column,
                    "expected the joint name in double quotes (\\\\, \\\", \\n, \\r, \\t, \\xHH "
                    "escaped)");
      joint->joint_name = *name;
    } else if (key == "k" && w.size() == 2 && joint != nullptr && joint->k == 0) {
      if (!ParseInt(w[1].text, &joint->k) || joint->k < 1 || joint->k > kMaxJetDims)
        return fail(w[1].column, "expected k between 1 and " + std::to_string(kMaxJetDims));
    } else if (key == "obligation" && w.size() == 3 && joint != nullptr && joint->k > 0) {
      int m = 0, count = 0;
      if (!ParseInt(w[1].text, &m) || m != static_cast<int>(joint->obligations.size()) ||
          m > joint->k)
        return fail(w[1].column,
                    "expected obligation " + std::to_string(joint->obligations.size()));
      if (!ParseInt(w[2].text, &count) || count < 1)
        return fail(w[2].column, "expected the number of nodes (at least 1)");
      joint->obligations.emplace_back();
      tree = &joint->obligations.back();
      nodes_left = count;
    } else if (key == "end" && w.size() == 1 && joint != nullptr) {
      if (static_cast<int>(joint->obligations.size()) != joint->k + 1)
        return fail(1, "joint " + joint->joint_name + " needs obligations 0 to " +
                           std::to_string(joint->k));
      joint = nullptr;
    } else {
      return fail(w[0].column, "unexpected `" + key + "` here");
    }
  }
  if (nodes_left > 0 || joint != nullptr)
    return fail(1, "the section ends inside a proof (truncated certificate)");
  result.value = std::move(joints);
  return result;
}

std::vector<JointCertificateCheck> CheckCertificate(
    const std::vector<JointCertificate>& joints, const constraints::ConstraintSet& set,
    const constraints::EStateSchema& schema,
    const std::function<JointInitialBox(int joint)>& initial) {
  const JointExtraction ex = ExtractJointSystems(set, schema);
  auto check_joint = [&](const JointCertificate& j) {
    JointCertificateCheck c;
    c.joint_name = j.joint_name;
    c.k = j.k;
    c.min_margin = std::numeric_limits<double>::infinity();
    if (j.joint < 0 || j.joint >= static_cast<int>(ex.joints.size()) ||
        ex.joints[static_cast<size_t>(j.joint)].joint_name != j.joint_name) {
      c.error = "the case has no joint " + std::to_string(j.joint) + " named " + j.joint_name;
      return c;
    }
    const JointSystem& system = ex.joints[static_cast<size_t>(j.joint)];
    if (!system.HasFiniteDomain()) {
      c.error = "the joint's domain is unbounded: no induction over it can hold";
      return c;
    }
    if (static_cast<int>(j.obligations.size()) != j.k + 1) {
      c.error = "expected one proof per obligation m = 0 … k";
      return c;
    }
    const JointInitialBox init = initial(j.joint);
    c.ok = true;
    for (int m = 0; m <= j.k && c.ok; ++m) {
      const auto& x0 = m < j.k ? init.box : system.domain;
      const TreeCheck t = CheckProofTree(set, system, x0, m, j.obligations[static_cast<size_t>(m)]);
      c.leaves += t.leaves;
      c.exact_leaves += t.exact_leaves;
      if (!t.ok) {
        c.ok = false;
        c.error =
            "obligation " + std::to_string(m) + (m < j.k ? " (base)" : " (step)") + ", " + t.error;
      } else if (m == j.k) {
        c.min_margin = t.min_margin;
      }
    }
    return c;
  };
  // The joints' proofs are independent: checked on every core, reported in file order.
  std::vector<JointCertificateCheck> checks(joints.size());
  ParallelFor(checks.size(), [&](size_t i) { checks[i] = check_joint(joints[i]); });
  return checks;
}

}  // namespace ccert::reachability
