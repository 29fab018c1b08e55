// Certificates: a proof's trees survive the text format exactly and re-check; a tampered
// certificate (a leaf, a split point, a case split, a missing node, another joint) does not.
#include "reachability/certificate.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/reachability/joint_test_cases.h"

namespace ccert::reachability {
namespace {

using testing::Builtin;
using testing::Compile;
using testing::JointLimits;
using testing::OneJointSchema;

JointInitialBox Rest(int) { return testing::RestAtZero(); }

// {F_P', F_V, F_A} at 100 Hz: proved with splits, case splits and pruned boxes.
struct Proof {
  constraints::EStateSchema schema;
  constraints::ConstraintSet set;
  std::vector<JointCertificate> certificate;
};
Proof Prove() {
  JointLimits limits;
  limits.dt = 0.01;
  Proof p{OneJointSchema(limits), {}, {}};
  p.set = Compile(p.schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(p.set, p.schema);
  InductionOptions options;
  options.max_k = 2;
  const InductionResult r = ProveJointCompatibility(p.set, ex.joints[0], Rest(0), options);
  EXPECT_EQ(r.status, InductionStatus::kProved) << r.reason;
  auto joint = CertificateOf(ex.joints[0], r);
  EXPECT_TRUE(joint.has_value());
  if (joint) p.certificate.push_back(*joint);
  return p;
}

// Proved once for every test (about 10 s).
const Proof& MakeProof() {
  static const Proof proof = Prove();
  return proof;
}

std::vector<JointCertificateCheck> Check(const Proof& p, const std::string& text) {
  const auto parsed = ParseJointProofs(text, "cert.txt");
  EXPECT_TRUE(parsed.ok()) << parsed.diagnostics.Format();
  if (!parsed.ok()) return {};
  return CheckCertificate(*parsed.value, p.set, p.schema, Rest);
}

// The text of the proof trees: the "T …" lines' tokens, concatenated.
std::string TreeText(const std::string& text) {
  std::string tokens;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    if (text.compare(pos, 2, "T ") == 0) tokens += text.substr(pos + 2, end - pos - 2);
    pos = end + 1;
  }
  return tokens;
}

// Replaces, in the T lines, the `nth` (0-based) occurrence of `token` by `replacement`.
std::string ReplaceToken(const std::string& text, const std::string& token, int nth,
                         const std::string& replacement) {
  size_t pos = 0;
  int seen = 0;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    if (text.compare(pos, 2, "T ") == 0) {
      for (size_t at = text.find(token, pos + 2); at != std::string::npos && at < end;
           at = text.find(token, at + 1))
        if (seen++ == nth) return text.substr(0, at) + replacement + text.substr(at + token.size());
    }
    pos = end + 1;
  }
  ADD_FAILURE() << "no token " << token << " number " << nth;
  return text;
}

// Issue 16: about one byte per node (format 2 wrote a line of ~20 bytes per node).
TEST(Certificate, ProofTreesTakeAboutOneBytePerNode) {
  const Proof& p = MakeProof();
  const std::string text = FormatJointProofs(p.certificate);
  size_t nodes = 0;
  for (const auto& obligation : p.certificate[0].obligations) nodes += obligation.size();
  ASSERT_GT(nodes, 100u);
  EXPECT_LT(static_cast<double>(text.size()), 1.2 * static_cast<double>(nodes) + 1000.0)
      << text.size() << " bytes for " << nodes << " nodes";
  // Every line stays readable in an editor and a diff.
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    EXPECT_LE(end - pos, 100u);
    pos = end + 1;
  }
}

// Format 2 (a node per line, margins stored) is still read: the same trees, and they check.
TEST(Certificate, FormatTwoNodeLinesAreStillRead) {
  const Proof& p = MakeProof();
  std::string old = "joint 0 \"j0\"\nk " + std::to_string(p.certificate[0].k) + "\n";
  const auto& obligations = p.certificate[0].obligations;
  for (size_t m = 0; m < obligations.size(); ++m) {
    old += "obligation " + std::to_string(m) + " " + std::to_string(obligations[m].size()) + "\n";
    for (const ProofNode& n : obligations[m]) {
      char at[64];
      std::snprintf(at, sizeof at, "%a", n.kind == ProofNode::kSplit ? n.at : n.margin);
      if (n.kind == ProofNode::kSplit) old += "S " + std::to_string(n.dim) + " " + at + "\n";
      if (n.kind == ProofNode::kProved) old += std::string("P ") + at + "\n";
      if (n.kind == ProofNode::kPruned) old += "X\n";
      if (n.kind == ProofNode::kCases) {
        old += "C " + std::to_string(n.step) + " " + std::to_string(n.side);
        for (int r : n.rows) old += " " + std::to_string(r);
        old += "\n";
      }
    }
  }
  old += "end\n";
  const auto checks = Check(p, old);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_TRUE(checks[0].ok) << checks[0].error;
}

TEST(Certificate, TamperedProofsAreRejected) {
  const Proof& p = MakeProof();
  const std::string text = FormatJointProofs(p.certificate);
  const std::string tree = TreeText(text);
  ASSERT_NE(tree.find('X'), std::string::npos);
  ASSERT_NE(tree.find('a'), std::string::npos);
  ASSERT_NE(tree.find('C'), std::string::npos);
  // A proved leaf claimed pruned: its hypotheses do hold somewhere.
  {
    const auto c = Check(p, ReplaceToken(text, "P", 1, "X"));
    ASSERT_EQ(c.size(), 1u);
    EXPECT_FALSE(c[0].ok);
    EXPECT_NE(c[0].error.find("not pruned"), std::string::npos) << c[0].error;
  }
  // A split point moved outside its box.
  {
    const auto c = Check(p, ReplaceToken(text, "a", 0, "S0,0x1p+40;"));
    ASSERT_EQ(c.size(), 1u);
    EXPECT_FALSE(c[0].ok);
    EXPECT_NE(c[0].error.find("outside its box"), std::string::npos) << c[0].error;
  }
  // A midpoint split along another dimension leaves the rest of the tree on the wrong boxes.
  {
    const size_t first = tree.find_first_of("abcdefghijklmnopqrstuvwxyz");
    const std::string letter(1, tree[first]);
    const auto c = Check(p, ReplaceToken(text, letter, 0, letter == "a" ? "b" : "a"));
    ASSERT_EQ(c.size(), 1u);
    EXPECT_FALSE(c[0].ok);
  }
  // A case split that leaves a row out does not cover the box.
  {
    const size_t at = tree.find('C');
    const std::string cases = tree.substr(at, tree.find(';', at) + 1 - at);
    const std::string fewer = cases.substr(0, cases.rfind(',')) + ";";
    const auto c = Check(p, ReplaceToken(text, cases, 0, fewer));
    ASSERT_EQ(c.size(), 1u);
    EXPECT_FALSE(c[0].ok);
  }
}

TEST(Certificate, AProofOfAnotherConstraintSetDoesNotCheck) {
  const Proof& p = MakeProof();
  // The same tree against F_P alone with a faster joint (q̇_M > |q̈| δt): F_P is then not
  // compatible with F_A, so at least one leaf must fail.
  JointLimits limits;
  limits.dt = 0.01;
  limits.qd_min = -1.5, limits.qd_max = 1.5;
  const auto schema = OneJointSchema(limits);
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const auto checks = CheckCertificate(p.certificate, set, schema, Rest);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_FALSE(checks[0].ok);
}

TEST(Certificate, AnyJointNameRoundTrips) {
  // Blanks, quotes, backslashes, control characters and UTF-8: the name reads back exactly.
  const std::vector<std::string> names = {"a b",       "say \"hi\"",      "back\\slash",
                                          "tab\there", "line\nbreak\r",   std::string("nul\0x", 5),
                                          "\x1b[31m",  "gelenk_\xc3\xa4", " edge "};
  std::vector<JointCertificate> joints;
  for (size_t i = 0; i < names.size(); ++i) {
    JointCertificate j;
    j.joint = static_cast<int>(i);
    j.joint_name = names[i];
    j.k = 1;
    ProofNode leaf;
    leaf.kind = ProofNode::kPruned;
    j.obligations = {{leaf}, {leaf}};
    joints.push_back(j);
  }
  const std::string text = FormatJointProofs(joints);
  const auto parsed = ParseJointProofs(text, "cert.txt");
  ASSERT_TRUE(parsed.ok()) << parsed.diagnostics.Format();
  ASSERT_EQ(parsed.value->size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ((*parsed.value)[i].joint_name, names[i]);
  EXPECT_EQ(FormatJointProofs(*parsed.value), text);
  // CRLF line ends and trailing blanks are accepted.
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("  \r\n") : std::string(1, c);
  const auto again = ParseJointProofs(crlf, "cert.txt");
  ASSERT_TRUE(again.ok()) << again.diagnostics.Format();
  EXPECT_EQ((*again.value)[0].joint_name, "a b");
}

TEST(Certificate, AnUnquotedOrBadlyEscapedNameIsALocatedError) {
  for (const char* line : {"joint 0 j0", "joint 0 \"a\" b\"", "joint 0 \"bad \\q\"",
                           "joint 0 \"cut \\x4\"", "joint 0 \"open"}) {
    const auto r = ParseJointProofs(std::string(line) + "\n", "cert.txt");
    EXPECT_FALSE(r.ok()) << line;
    EXPECT_NE(r.diagnostics.Format().find("cert.txt:1:9: error: expected the joint name in "
                                          "double quotes"),
              std::string::npos)
        << line << ": " << r.diagnostics.Format();
  }
}

TEST(Certificate, MalformedFilesGiveLineAndColumn) {
  const Proof& p = MakeProof();
  const std::string text = FormatJointProofs(p.certificate);
  auto error_of = [](const std::string& t, int first_line = 1) {
    const auto r = ParseJointProofs(t, "cert.txt", first_line);
    EXPECT_FALSE(r.ok());
    return r.diagnostics.Format();
  };
  EXPECT_TRUE(ParseJointProofs("", "cert.txt").ok());  // a section without proofs
  EXPECT_NE(error_of("not a proof\n").find("cert.txt:1:1: error"), std::string::npos);
  // Lines count from where the section starts in the file.
  EXPECT_NE(error_of("\nnot a proof\n", 7).find("cert.txt:8:1: error"), std::string::npos);
  // Truncated in the middle of a tree.
  EXPECT_NE(error_of(text.substr(0, text.rfind('\n', text.size() / 2) + 1)).find("truncated"),
            std::string::npos);
  // A split point that is not a number, with its column. Four comment lines, then joint, k
  // and obligation 0: the first T line is line 8, its tokens start in column 3.
  const size_t first_tree = text.find("\nT ") + 3;
  const std::string bad = text.substr(0, first_tree) + "S0,zero;" + text.substr(first_tree);
  const std::string message = error_of(bad);
  EXPECT_NE(message.find("cert.txt:8:3: error: expected S<dimension>,<finite split point>;"),
            std::string::npos)
      << message;
  EXPECT_NE(error_of(text.substr(0, first_tree) + "Q" + text.substr(first_tree))
                .find("cert.txt:8:3: error: unknown proof node `Q`"),
            std::string::npos);
  // A format-2 node line with a bad split point still says so at its column.
  EXPECT_NE(error_of("joint 0 \"j0\"\nk 1\nobligation 0 1\nS 0 zero\n")
                .find("cert.txt:4:5: error: expected a finite split point"),
            std::string::npos);
}

}  // namespace
}  // namespace ccert::reachability
