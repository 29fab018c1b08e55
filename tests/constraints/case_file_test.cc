// Tests of the case-file loader (constraints/case_file.h): what a valid case fills, and
// the whole diagnostic text of every kind of bad input, from YAML syntax to the DSL compile.
#include "constraints/case_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "constraints/internal/yaml_reader.h"

namespace ccert::constraints {
namespace {

// A valid case with an inline two-joint chain: every bad-input test changes a few lines.
constexpr char kBase[] = R"yaml(ccert: 1
name: base
robot:
  chain:
    name: two_link
    joints:
      - name: j1
        link: l1
        type: revolute
        axis: [0, 0, 1]
        collisions:
          - shape: capsule
            radius: 0.05
            length: 0.4
            origin: {xyz: [0.2, 0, 0], rpy: [0, 1.5707963267948966, 0]}
      - name: j2
        link: l2
        type: revolute
        origin: {xyz: [0.4, 0, 0]}
        axis: [0, 0, 1]
        collisions:
          - shape: sphere
            radius: 0.05
control:
  level: velocity
  dt: 0.01
  execution: exact
limits:
  position: {min: -1, max: 1}
  velocity: 1.5
  acceleration: 2
environment:
  obstacles:
    - name: post
      shape: sphere
      radius: 0.1
      pose: {xyz: [1, 1, 0]}
estate_constraints:
  - builtin: f_P
control_constraints:
  - builtin: F_P
  - builtin: F_O
initial:
  q: [0, 0]
asb: none
)yaml";

std::string Mutate(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = kBase;
  for (const auto& [from, to] : edits) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "ambiguous edit: " << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

// Every diagnostic of loading `text` as "case.yaml", formatted; the load must fail.
std::string ErrorsOf(const std::string& text) {
  model::LoadResult<Case> result = LoadCaseString(text, "case.yaml");
  EXPECT_FALSE(result.ok());
  EXPECT_FALSE(result.value.has_value());
  return result.diagnostics.Format();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

const std::string kSource = CCERT_SOURCE_DIR;
const std::string kData = kSource + "/tests/constraints/data";

// An inline chain of `joints` revolute joints in flow style, one a line from line 7 on.
std::string LongChain(int joints) {
  std::string text = "ccert: 1\nname: long\nrobot:\n  chain:\n    name: c\n    joints:\n";
  std::string q;
  for (int i = 0; i < joints; ++i) {
    const std::string n = std::to_string(i);
    text += "      - {name: j" + n + ", link: l" + n + ", type: revolute, axis: [0, 0, 1]}\n";
    q += (i ? ", 0" : "0");
  }
  return text +
         "control: {level: velocity, dt: 0.01, execution: exact}\n"
         "limits: {position: {min: -1, max: 1}, velocity: 1.5, acceleration: 2}\n"
         "estate_constraints:\n  - builtin: f_P\ncontrol_constraints:\n  - builtin: F_V\n"
         "initial:\n  q: [" +
         q + "]\nasb: none\n";
}

// Issue 17: a 5,000-joint chain took 89 s to lint. Chains are read up to kMaxRobotJoints
// joints and analysed up to kMaxActiveJoints active ones; beyond, a located error.
TEST(CaseFileDiagnostics, RefusesAChainOfMoreJointsThanTheLimitAtTheFirstOneBeyondIt) {
  const std::string message = ErrorsOf(LongChain(model::kMaxRobotJoints + 1));
  EXPECT_EQ(message.substr(0, message.find('\n')),
            "case.yaml:" + std::to_string(7 + model::kMaxRobotJoints) +
                ":9: error: robot.chain.joints lists 1001 joints; at most 1000 are read (a "
                "humanoid has ~60)");
}

TEST(CaseFileDiagnostics, RefusesMoreActiveJointsThanTheLimit) {
  EXPECT_EQ(ErrorsOf(LongChain(model::kMaxActiveJoints + 1)),
            "case.yaml:4:3: error: 501 active joints; at most 500 are analysed (a humanoid has "
            "~60)\n"
            "      chain:\n"
            "      ^\n");
  const model::LoadResult<Case> at_limit =
      LoadCaseString(LongChain(model::kMaxActiveJoints), "case.yaml");
  EXPECT_TRUE(at_limit.ok()) << at_limit.diagnostics.Format();
}

TEST(CaseFile, LoadsTheBaseCaseIntoEveryField) {
  model::LoadResult<Case> result = LoadCaseString(kBase, "case.yaml");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_TRUE(result.diagnostics.empty());
  const Case& c = *result.value;
  EXPECT_EQ(c.name, "base");
  EXPECT_EQ(c.file, "case.yaml");
  EXPECT_EQ(c.robot.name(), "two_link");
  EXPECT_TRUE(c.robot_source.inline_chain);
  EXPECT_EQ(c.schema.joint_names, (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(c.control.level, ControlLevel::kVelocity);
  EXPECT_EQ(c.control.execution, ExecutionModel::kExact);
  EXPECT_EQ(c.control.dt, 0.01);
  EXPECT_EQ(c.schema.dt, 0.01);
  ASSERT_EQ(c.schema.joint_limits.size(), 2u);
  for (const JointParameters& p : c.schema.joint_limits) {
    EXPECT_EQ(p.q_min, -1.0);
    EXPECT_EQ(p.q_max, 1.0);
    EXPECT_EQ(p.qd_min, -1.5);
    EXPECT_EQ(p.qd_max, 1.5);
    EXPECT_EQ(p.qdd_min, -2.0);
    EXPECT_EQ(p.qdd_max, 2.0);
    EXPECT_TRUE(p.has_position && p.has_velocity && p.has_acceleration);
    EXPECT_FALSE(p.has_jerk);
  }
  ASSERT_EQ(c.obstacles.size(), 1u);
  EXPECT_EQ(c.obstacles[0].name, "post");
  EXPECT_EQ(c.obstacles[0].shape.kind, model::ShapeKind::kSphere);
  EXPECT_EQ(c.obstacles[0].shape.radius, 0.1);
  EXPECT_TRUE(c.obstacles[0].origin.translation().isApprox(Eigen::Vector3d(1, 1, 0)));
  EXPECT_EQ(c.obstacles[0].where.line, 34);
  EXPECT_EQ(c.schema.link_names, (std::vector<std::string>{"l1", "l2"}));
  EXPECT_EQ(c.schema.obstacle_names, (std::vector<std::string>{"post"}));
  EXPECT_EQ(c.schema.num_pairs(), 2);
  EXPECT_EQ(c.envelopes.joint, 0.0);
  EXPECT_EQ(c.envelopes.cartesian, 0.0);
  ASSERT_EQ(c.estate_constraints.size(), 1u);
  ASSERT_EQ(c.control_constraints.size(), 2u);
  EXPECT_EQ(c.control_constraints[0].builtin, "F_P");
  EXPECT_EQ(c.control_constraints[0].name, "F_P");
  EXPECT_EQ(c.control_constraints[0].for_each, ForEach::kJoint);
  EXPECT_EQ(c.control_constraints[0].where.line, 41);
  EXPECT_EQ(c.control_constraints[1].for_each, ForEach::kPair);
  // F_P: 2 rows per joint; F_O: one row per pair. f_P: 2 checks per joint.
  EXPECT_EQ(c.constraints.num_rows(), 2 * 2 + 2);
  EXPECT_EQ(c.constraints.num_checks(), 2 * 2);
  EXPECT_TRUE(c.initial.IsPoint());
  EXPECT_EQ(c.initial.q_min, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(c.initial.qd_max, Eigen::VectorXd::Zero(2));  // default: at rest
  EXPECT_EQ(c.initial.qdd_max, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(c.asb.kind, AsbKind::kNone);
  EXPECT_FALSE(c.asb.damper.has_value());
  // No referenced file: the hash of the normalised case alone.
  EXPECT_EQ(c.content_hash, Fnv1a64(internal::NormalisedText(YAML::Load(kBase), {"task"})));
  EXPECT_TRUE(c.referenced_files.empty());
}

TEST(ContentHash, IsFnv1a64WithTheStandardOffsetAndPrime) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
  EXPECT_EQ(Fnv1a64("bar", Fnv1a64("foo")), Fnv1a64("foobar"));
  EXPECT_EQ(FormatContentHash(0x85944171f73967e8ULL), "85944171f73967e8");
  EXPECT_EQ(FormatContentHash(0x1ULL), "0000000000000001");
}

TEST(ContentHash, CoversTheUrdfAfterTheCaseFile) {
  const std::string path = kSource + "/cases/01_case_study_1.yaml";
  model::LoadResult<Case> result = LoadCaseFile(path);
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const std::string urdf = ReadFile(kSource + "/cases/robots/arm_6dof.urdf");
  std::string size(8, '\0');
  for (int i = 0; i < 8; ++i) size[i] = static_cast<char>((urdf.size() >> (8 * i)) & 0xff);
  const std::string normalised = internal::NormalisedText(YAML::LoadFile(path), {"task"});
  const std::uint64_t expected = Fnv1a64(urdf, Fnv1a64(size, Fnv1a64(normalised)));
  EXPECT_EQ(result.value->content_hash, expected);
  ASSERT_EQ(result.value->referenced_files.size(), 1u);
  EXPECT_EQ(result.value->referenced_files[0], kSource + "/cases/robots/arm_6dof.urdf");
}

TEST(ContentHash, NormalisesTheYamlDataInDocumentOrder) {
  const auto text = [](const char* yaml) {
    return internal::NormalisedText(YAML::Load(yaml), {"task"});
  };
  EXPECT_EQ(text("a: 1\nb: [x, 'y']\nc:\ntask: {p: 1}\n"), "M3P1:aP1:1P1:bS2P1:xQ1:yP1:cN");
  EXPECT_EQ(text("a: !!str 1\n"), "M1P1:aT21:tag:yaml.org,2002:str:1:1");
  EXPECT_EQ(text("- {k: v}\n"), "S1M1P1:kP1:v");
}

// Issue 16: a comment or a reformatting must not invalidate a certificate.
TEST(ContentHash, IgnoresCommentsLayoutAndQuotingStyleButNotData) {
  const auto hash = [](const std::string& text) {
    model::LoadResult<Case> r = LoadCaseString(text, "case.yaml");
    EXPECT_TRUE(r.ok()) << r.diagnostics.Format();
    return r.ok() ? r.value->content_hash : 0;
  };
  const std::uint64_t base = hash(kBase);
  EXPECT_EQ(hash(Mutate({{"name: base", "# the base case\nname: base   # a comment"},
                         {"control:\n  level: velocity\n  dt: 0.01\n  execution: exact",
                          "control: {level: velocity,\n          dt: 0.01, execution: exact}"}})),
            base);
  // Single or double quotes are one style; a quoted scalar is not a plain one.
  EXPECT_EQ(hash(Mutate({{"name: base", "name: \"base\""}})),
            hash(Mutate({{"name: base", "name: 'base'"}})));
  EXPECT_NE(hash(Mutate({{"name: base", "name: 'base'"}})), base);
  EXPECT_EQ(hash(std::string(kBase) + "task:\n  point: {link: l2}\n  segments: [{until: 1, "
                                      "velocity: [0, 0, 0]}]\n"),
            base);
  EXPECT_NE(hash(Mutate({{"dt: 0.01", "dt: 0.010"}})), base);  // the text of a number
  EXPECT_NE(hash(Mutate({{"velocity: 1.5", "velocity: 1.25"}})), base);
  EXPECT_NE(
      hash(Mutate({{"  - builtin: F_P\n  - builtin: F_O", "  - builtin: F_O\n  - builtin: F_P"}})),
      base);  // the order of items
}

TEST(CaseFile, ReadsLimitsFromTheUrdf) {
  model::LoadResult<Case> result = LoadCaseFile(kSource + "/cases/10_panda_urdf_limits.yaml");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const EStateSchema& schema = result.value->schema;
  ASSERT_EQ(schema.num_joints(), 7);
  EXPECT_EQ(schema.joint_limits[3].q_min, -3.0718);  // panda_joint4, asymmetric
  EXPECT_EQ(schema.joint_limits[3].q_max, -0.0698);
  EXPECT_EQ(schema.joint_limits[4].qd_max, 2.61);
  EXPECT_EQ(schema.joint_limits[4].qd_min, -2.61);
  EXPECT_EQ(schema.joint_limits[1].qdd_max, 7.5);  // per joint, from the case file
}

TEST(CaseFile, ReadsAsymmetricAndPerJointLimits) {
  model::LoadResult<Case> result = LoadCaseString(
      Mutate({{"  velocity: 1.5\n", "  velocity: {j1: 1.5, j2: {min: -1, max: 2}}\n"},
              {"  acceleration: 2\n", "  acceleration: {min: -2, max: 3}\n  jerk: 50\n"}}),
      "case.yaml");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const auto& limits = result.value->schema.joint_limits;
  EXPECT_EQ(limits[0].qd_min, -1.5);
  EXPECT_EQ(limits[0].qd_max, 1.5);
  EXPECT_EQ(limits[1].qd_min, -1.0);
  EXPECT_EQ(limits[1].qd_max, 2.0);
  EXPECT_EQ(limits[1].qdd_min, -2.0);
  EXPECT_EQ(limits[1].qdd_max, 3.0);
  EXPECT_TRUE(limits[1].has_jerk);
  EXPECT_EQ(limits[1].qddd_min, -50.0);
}

TEST(CaseFile, ReadsAnInitialBox) {
  model::LoadResult<Case> result = LoadCaseString(
      Mutate({{"  q: [0, 0]\n", "  q: {min: [-0.5, 0], max: [0.5, 0.25]}\n  qd: [0.1, -0.1]\n"}}),
      "case.yaml");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const InitialSet& initial = result.value->initial;
  EXPECT_FALSE(initial.IsPoint());
  EXPECT_EQ(initial.q_min, Eigen::Vector2d(-0.5, 0));
  EXPECT_EQ(initial.q_max, Eigen::Vector2d(0.5, 0.25));
  EXPECT_EQ(initial.qd_min, Eigen::Vector2d(0.1, -0.1));
  EXPECT_EQ(initial.qd_max, Eigen::Vector2d(0.1, -0.1));
}

TEST(CaseFile, TakesTheDamperParametersOfFcFromTheAsb) {
  model::LoadResult<Case> result = LoadCaseString(
      Mutate({{"  - builtin: F_O\n", "  - builtin: F_O\n  - builtin: F_C\n    params: {a: 0.2}\n"},
              {"asb: none\n",
               "asb:\n  kind: mixable\n  alpha: 0.9\n  damper: {a: 0.1, d_s: 0.07, d_i: 0.15}\n"}}),
      "case.yaml");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const Case& c = *result.value;
  EXPECT_EQ(c.asb.kind, AsbKind::kMixable);
  EXPECT_EQ(c.asb.alpha, 0.9);
  EXPECT_EQ(c.asb.prediction_factor, 1.0);
  ASSERT_TRUE(c.asb.damper.has_value());
  EXPECT_EQ(c.asb.damper->d_i, 0.15);
  const ConstraintSpec& fc = c.control_constraints[2];
  EXPECT_EQ(fc.builtin, "F_C");
  EXPECT_EQ(fc.params, (std::vector<std::pair<std::string, double>>{
                           {"a", 0.2}, {"d_s", 0.07}, {"d_i", 0.15}}));
}

TEST(CaseFile, NormalisesAHalfSpaceWithoutChangingTheSet) {
  model::LoadResult<Case> result = LoadCaseString(
      Mutate({{"      shape: sphere\n      radius: 0.1\n",
               "      shape: half_space\n      normal: [0, 0, 2]\n      offset: -1\n"}}),
      "case.yaml");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const model::Shape& shape = result.value->obstacles[0].shape;
  EXPECT_EQ(shape.kind, model::ShapeKind::kHalfSpace);
  EXPECT_EQ(shape.normal, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(shape.offset, -0.5);
}

// The JSON writer threw on a name that was not UTF-8, after the certificate was written.
TEST(CaseFileDiagnostics, RefusesTextThatIsNotUtf8) {
  const std::string text = "ccert: 1\nname: \"bad\xFF\"\n";
  const model::LoadResult<Case> result = LoadCaseString(text, "case.yaml");
  EXPECT_FALSE(result.ok());
  const std::string message = result.diagnostics.Format();
  EXPECT_EQ(message.substr(0, message.find('\n')),
            "case.yaml:2:11: error: the case file is not valid UTF-8 here; expected UTF-8 text");
}

// A huge normal overflowed the plain norm and was normalised to 0 (an empty obstacle).
TEST(CaseFile, NormalisesAHugeHalfSpaceNormalWithoutOverflow) {
  model::LoadResult<Case> result =
      LoadCaseString(Mutate({{"      shape: sphere\n      radius: 0.1\n",
                              "      shape: half_space\n      normal: [1e308, 1e308, 1e308]\n      "
                              "offset: 1e308\n"}}),
                     "case.yaml");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const model::Shape& shape = result.value->obstacles[0].shape;
  EXPECT_NEAR(shape.normal.norm(), 1.0, 1e-15);
  EXPECT_NEAR(shape.normal.x(), 1.0 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(shape.offset, 1.0 / std::sqrt(3.0), 1e-15);
}

// SourceText.where is the first character of the expression itself, so that the DSL's
// column arithmetic lands on the right character whatever the YAML quoting.
TEST(CaseFile, PointsUserExpressionsAtTheirFirstCharacter) {
  const std::vector<std::string> styles = {"\"u[j] <= 1\"", "'u[j] <= 1'", "u[j] <= 1",
                                           "|\n      u[j] <= 1"};
  for (const std::string& style : styles) {
    const std::string text =
        Mutate({{"  - builtin: F_O\n",
                 "  - builtin: F_O\n  - name: mine\n    for_each: joint\n    expression: " + style +
                     "\n    when: \"q[j] >= 0\"\n"}});
    model::LoadResult<Case> result = LoadCaseString(text, "case.yaml");
    ASSERT_TRUE(result.ok()) << style << "\n" << result.diagnostics.Format();
    const SourceText& expression = result.value->control_constraints[2].expression;
    EXPECT_EQ(expression.text.substr(0, 9), "u[j] <= 1") << style;
    EXPECT_EQ(expression.where.file, "case.yaml");
    EXPECT_EQ(expression.where.line, style[0] == '|' ? 46 : 45) << style;
    ASSERT_GT(expression.where.column, 0);
    EXPECT_EQ(expression.source_line.substr(static_cast<size_t>(expression.where.column - 1), 4),
              "u[j]")
        << style;
    const SourceText& when = result.value->control_constraints[2].when;
    EXPECT_EQ(when.text, "q[j] >= 0");
    EXPECT_EQ(when.source_line.substr(static_cast<size_t>(when.where.column - 1), 4), "q[j]");
  }
}

TEST(CaseFile, LoadsEveryBundledCase) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/cases")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    model::LoadResult<Case> result = LoadCaseFile(entry.path().string());
    EXPECT_TRUE(result.ok()) << entry.path() << "\n" << result.diagnostics.Format();
    if (result.ok()) {
      EXPECT_GT(result.value->constraints.num_rows(), 0) << entry.path();
    }
  }
  EXPECT_GE(count, 10);
}

TEST(CaseFileDiagnostics, ReportsACaseFileThatCannotBeRead) {
  const std::string path = kData + "/no_such_case.yaml";
  model::LoadResult<Case> result = LoadCaseFile(path);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            path + ": error: cannot read case file: No such file or directory\n");
}

TEST(CaseFileDiagnostics, PassesThroughTheUrdfLoaderDiagnostics) {
  model::LoadResult<Case> result = LoadCaseFile(kData + "/bad_broken_urdf.yaml");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            kData +
                "/broken.urdf:13:5: error: joint 'j2': unknown parent link 'nowhere'\n"
                "        <parent link=\"nowhere\"/>\n"
                "        ^\n");
}

TEST(CaseFileDiagnostics, ReportsAMeshThatIsMissingOrBroken) {
  model::LoadResult<Case> result = LoadCaseFile(kData + "/bad_mesh_obstacle.yaml");
  EXPECT_FALSE(result.ok());
  const std::string file = kData + "/bad_mesh_obstacle.yaml";
  EXPECT_EQ(result.diagnostics.Format(),
            file + ":12:13: error: cannot open mesh file '" + kData +
                "/meshes/missing.stl': no such file\n"
                "          mesh: meshes/missing.stl\n"
                "                ^\n" +
                file + ":15:13: error: cannot read mesh file '" + kData +
                "/broken.urdf': No suitable reader found for the file format of file \"" + kData +
                "/broken.urdf\".\n"
                "          mesh: broken.urdf\n"
                "                ^\n");
}

// Found by tests/fuzz/case_file_fuzzer: yaml-cpp 0.7 looped forever on a control
// character followed by NUL inside a flow sequence.
TEST(CaseFileDiagnostics, RejectsControlCharactersBeforeParsing) {
  const std::string text("ccert: 1\nname: [a,\x17\0 b]\n", 24);
  EXPECT_EQ(ErrorsOf(text),
            "case.yaml:2:10: error: control character 0x17 is not allowed in a YAML file\n"
            "    name: [a,\x17" +
                std::string(1, '\0') +
                " b]\n"
                "             ^\n");
}

// Found by the fuzzer: YAML::LoadAll never returns on a document that is a stray `,`.
TEST(CaseFileDiagnostics, ReportsAStrayCommaInsteadOfHanging) {
  EXPECT_EQ(ErrorsOf(", x"),
            "case.yaml:1:1: error: the case file must be a mapping starting with 'ccert: 1', "
            "got nothing\n"
            "    , x\n"
            "    ^\n");
}

TEST(CaseFileDiagnostics, ReportsAYamlSyntaxErrorWithItsPosition) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  dt: 0.01\n", "  dt: [0.01\n"}})),
            R"diag(case.yaml:27:12: error: YAML syntax error: end of sequence flow not found
      execution: exact
               ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnUnknownKeyAndTheMissingOneItReplaces) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  dt: 0.01\n", "  dtt: 0.01\n"}})),
      R"diag(case.yaml:26:3: error: unknown key 'dtt' in control (did you mean 'dt'?); expected one of: level, dt, execution
      dtt: 0.01
      ^
case.yaml:25:3: error: control: missing required key 'dt'
      level: velocity
      ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAMissingRequiredKey) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  execution: exact\n", ""}})),
            R"diag(case.yaml:25:3: error: control: missing required key 'execution'
      level: velocity
      ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsADuplicateKey) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  dt: 0.01\n", "  dt: 0.01\n  dt: 0.02\n"}})),
            R"diag(case.yaml:27:3: error: duplicate key 'dt' in control
      dt: 0.02
      ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAQuotedNumberAsAString) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  dt: 0.01\n", "  dt: \"0.01\"\n"}})),
            R"diag(case.yaml:26:7: error: control.dt must be a number, got the string "0.01"
      dt: "0.01"
          ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsASequenceWhereANumberIsExpected) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  dt: 0.01\n", "  dt: [0.01]\n"}})),
            R"diag(case.yaml:26:7: error: control.dt must be a number, got a sequence
      dt: [0.01]
          ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsInfinityAsNonFinite) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  dt: 0.01\n", "  dt: .inf\n"}})),
            R"diag(case.yaml:26:7: error: control.dt must be a finite number, got .inf
      dt: .inf
          ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsNanAsNonFinite) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  velocity: 1.5\n", "  velocity: .nan\n"}})),
            R"diag(case.yaml:30:13: error: limits.velocity must be a finite number, got .nan
      velocity: .nan
                ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsANumberOutOfTheRangeOfADouble) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  acceleration: 2\n", "  acceleration: 1e999\n"}})),
      R"diag(case.yaml:31:17: error: limits.acceleration must be a finite number, got 1e999 (out of the range of a double)
      acceleration: 1e999
                    ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsAZeroPeriod) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  dt: 0.01\n", "  dt: 0\n"}})),
            R"diag(case.yaml:26:7: error: control.dt must be > 0 [s], got 0
      dt: 0
          ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsANegativePeriod) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  dt: 0.01\n", "  dt: -0.01\n"}})),
            R"diag(case.yaml:26:7: error: control.dt must be > 0 [s], got -0.01
      dt: -0.01
          ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsAnInvertedPositionRange) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  position: {min: -1, max: 1}\n", "  position: {min: 1, max: -1}\n"}})),
      R"diag(case.yaml:29:19: error: limits.position: min must be < max [rad], got min 1 and max -1
      position: {min: 1, max: -1}
                      ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsAScalarPositionLimit) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  position: {min: -1, max: 1}\n", "  position: 1\n"}})),
      R"diag(case.yaml:29:13: error: limits.position must be {min, max} [rad], from_urdf or from_urdf_soft, got '1'
      position: 1
                ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsANegativeVelocityLimit) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  velocity: 1.5\n", "  velocity: -1.5\n"}})),
            R"diag(case.yaml:30:13: error: limits.velocity must be > 0 [rad/s], got -1.5
      velocity: -1.5
                ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsAZeroAccelerationLimit) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  acceleration: 2\n", "  acceleration: 0\n"}})),
            R"diag(case.yaml:31:17: error: limits.acceleration must be > 0 [rad/s²], got 0
      acceleration: 0
                    ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsAnAsymmetricAccelerationThatExcludesZero) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  acceleration: 2\n", "  acceleration: {min: 1, max: 3}\n"}})),
            R"diag(case.yaml:31:23: error: limits.acceleration.min must be < 0 [rad/s²], got 1
      acceleration: {min: 1, max: 3}
                          ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsFromUrdfForAccelerationLimits) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  acceleration: 2\n", "  acceleration: from_urdf\n"}})),
      R"diag(case.yaml:31:17: error: limits.acceleration: from_urdf is only for position and velocity limits (a robot description has no acceleration limits)
      acceleration: from_urdf
                    ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsFromUrdfWhereTheRobotHasNoLimit) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  velocity: 1.5\n", "  velocity: from_urdf\n"}})),
      R"diag(case.yaml:30:13: error: limits.velocity: from_urdf, but the robot description gives joint 'j1' no velocity limit
      velocity: from_urdf
                ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnUnknownJointInPerJointLimits) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  velocity: 1.5\n", "  velocity: {j1: 1.5, j9: 1}\n"}})),
      R"diag(case.yaml:30:23: error: limits.velocity: unknown joint 'j9'; the active joints are j1, j2
      velocity: {j1: 1.5, j9: 1}
                          ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAJointMissingFromPerJointLimits) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  velocity: 1.5\n", "  velocity: {j1: 1.5}\n"}})),
      R"diag(case.yaml:30:13: error: limits.velocity: no velocity limit for joint j2 (a per-joint mapping must name every active joint)
      velocity: {j1: 1.5}
                ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnUnknownJointInAConstraintSubset) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: F_P\n", "  - builtin: F_P\n    joints: [j1, j7]\n"}})),
      R"diag(case.yaml:42:18: error: control_constraints[0].joints[1]: unknown joint 'j7'; the active joints are j1, j2
        joints: [j1, j7]
                     ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnUnknownLinkAndAnUnknownObstacleInPairs) {
  EXPECT_EQ(
      ErrorsOf(Mutate(
          {{"  - builtin: F_O\n", "  - builtin: F_O\n    pairs: [[l9, post], [l1, wall]]\n"}})),
      R"diag(case.yaml:43:14: error: control_constraints[1].pairs[0][0]: unknown link 'l9'; the links with collision geometry moved by an active joint are l1, l2
        pairs: [[l9, post], [l1, wall]]
                 ^
case.yaml:43:30: error: control_constraints[1].pairs[1][1]: unknown obstacle 'wall'; the obstacles are post
        pairs: [[l9, post], [l1, wall]]
                                 ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsJointsOnAPerPairConstraint) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: F_O\n", "  - builtin: F_O\n    joints: [j1]\n"}})),
      R"diag(case.yaml:43:13: error: control_constraints[1]: 'joints' applies to per-joint constraints; F_O is per pair
        joints: [j1]
                ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAWrongArrayLength) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  q: [0, 0]\n", "  q: [0, 0, 0]\n"}})),
      R"diag(case.yaml:44:6: error: initial.q must have 2 elements (one per active joint: j1, j2), got 3
      q: [0, 0, 0]
         ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAWrongLengthOfAnOriginVector) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"origin: {xyz: [0.4, 0, 0]}", "origin: {xyz: [0.4, 0]}"}})),
      R"diag(case.yaml:19:23: error: robot.chain.joints[1].origin.xyz must have 3 elements, got 2
            origin: {xyz: [0.4, 0]}
                          ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnInitialStateOutsideThePositionLimits) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  q: [0, 0]\n", "  q: [0, 1.2]\n"}})),
      R"diag(case.yaml:44:10: error: initial.q[1] = 1.2 is outside the position limits [-1, 1] of joint 'j2'
      q: [0, 1.2]
             ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnInitialBoxWithMinAboveMax) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  q: [0, 0]\n", "  q: {min: [0, 0.5], max: [0, 0.1]}\n"}})),
            R"diag(case.yaml:44:16: error: initial.q.min[1] = 0.5 is above initial.q.max[1] = 0.1
      q: {min: [0, 0.5], max: [0, 0.1]}
                   ^
)diag");
}

TEST(CaseFileDiagnostics, RejectsAnotherFormatVersion) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"ccert: 1\n", "ccert: 2\n"}})),
      R"diag(case.yaml:1:8: error: ccert (the case-file format version) must be 1, got '2'; this ccert reads version 1 only
    ccert: 2
           ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAMissingFormatVersion) {
  EXPECT_EQ(ErrorsOf(Mutate({{"ccert: 1\n", ""}})),
            R"diag(case.yaml:1:1: error: the case file: missing required key 'ccert'
    name: base
    ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnUnknownBuiltin) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: F_P\n", "  - builtin: F_Q\n"}})),
      R"diag(case.yaml:41:14: error: control_constraints[0].builtin: unknown built-in 'F_Q'; the control built-ins are F_P, F_V, F_A, F_P', F_P*, F_O, F_C, F_J
      - builtin: F_Q
                 ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnEStateBuiltinListedAsAControlConstraint) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: F_O\n", "  - builtin: f_O\n"}})),
      R"diag(case.yaml:42:14: error: control_constraints[1].builtin: f_O is an e-state constraint (f_*): list it under estate_constraints; the control built-ins are F_P, F_V, F_A, F_P', F_P*, F_O, F_C, F_J
      - builtin: f_O
                 ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAControlBuiltinListedAsAnEStateConstraint) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: f_P\n", "  - builtin: F_P\n"}})),
      R"diag(case.yaml:39:14: error: estate_constraints[0].builtin: F_P is a control constraint (F_*): list it under control_constraints; the e-state built-ins are f_P, f_V, f_A, f_J, f_O
      - builtin: F_P
                 ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnUnsupportedControlLevel) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  level: velocity\n", "  level: torque\n"}})),
      R"diag(case.yaml:25:10: error: control.level must be velocity (u = q̇(k+1), the only kinematic level supported now), got 'torque'
      level: torque
             ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnUnknownExecutionModel) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  execution: exact\n", "  execution: ideal\n"}})),
      R"diag(case.yaml:27:14: error: control.execution must be one of exact, zoh_velocity, linear_ramp, got 'ideal'
      execution: ideal
                 ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsADimensionThatDoesNotApplyToTheShape) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"      radius: 0.1\n", "      size: [1, 1, 1]\n"}})),
      R"diag(case.yaml:36:13: error: environment.obstacles[0]: 'size' does not apply to a sphere (it takes radius)
          size: [1, 1, 1]
                ^
case.yaml:34:7: error: environment.obstacles[0]: missing required key 'radius'
        - name: post
          ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsANonPositiveObstacleSize) {
  EXPECT_EQ(ErrorsOf(Mutate({{"      radius: 0.1\n", "      radius: -0.1\n"}})),
            R"diag(case.yaml:36:15: error: environment.obstacles[0].radius must be > 0 [m], got -0.1
          radius: -0.1
                  ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAMissingObstacleMesh) {
  EXPECT_EQ(ErrorsOf(Mutate({{"      shape: sphere\n      radius: 0.1\n",
                              "      shape: mesh\n      mesh: meshes/missing.stl\n"}})),
            R"diag(case.yaml:36:13: error: cannot open mesh file 'meshes/missing.stl': no such file
          mesh: meshes/missing.stl
                ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAMissingUrdfFile) {
  EXPECT_EQ(
      ErrorsOf(Mutate(
          {{"  chain:\n    name: two_link\n    joints:\n      - name: j1\n        link: l1\n       "
            " type: revolute\n        axis: [0, 0, 1]\n        collisions:\n          - shape: "
            "capsule\n            radius: 0.05\n            length: 0.4\n            origin: {xyz: "
            "[0.2, 0, 0], rpy: [0, 1.5707963267948966, 0]}\n      - name: j2\n        link: l2\n   "
            "     type: revolute\n        origin: {xyz: [0.4, 0, 0]}\n        axis: [0, 0, 1]\n    "
            "    collisions:\n          - shape: sphere\n            radius: 0.05\n",
            "  urdf: robots/missing.urdf\n"}})),
      R"diag(case.yaml:4:9: error: robot.urdf: cannot read URDF file 'robots/missing.urdf' (looked for robots/missing.urdf)
      urdf: robots/missing.urdf
            ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsBothUrdfAndChain) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"robot:\n", "robot:\n  urdf: robots/arm.urdf\n"}})),
      R"diag(case.yaml:4:3: error: robot must have exactly one of 'urdf' (a file) or 'chain' (an inline chain)
      urdf: robots/arm.urdf
      ^
)diag");
}

TEST(CaseFileDiagnostics, PassesThroughTheRobotModelDiagnosticsWithTheSourceLine) {
  EXPECT_EQ(ErrorsOf(Mutate({{"robot:\n", "robot:\n  locked: {j5: 0.1}\n"}})),
            R"diag(case.yaml:4:3: error: unknown locked joint 'j5'; the movable joints are: j1, j2
      locked: {j5: 0.1}
      ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsFcWithoutDamperParameters) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: F_O\n", "  - builtin: F_O\n  - builtin: F_C\n"}})),
      R"diag(case.yaml:43:14: error: control_constraints[2].builtin: F_C needs the parameters a, d_s, d_i: give asb.damper {a, d_s, d_i} or params
      - builtin: F_C
                 ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnUnknownBuiltinParameter) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: F_P\n", "  - builtin: F_P\n    params: {k: 1}\n"}})),
      R"diag(case.yaml:42:17: error: control_constraints[0].params.k: F_P has no parameter 'k'; it takes none
        params: {k: 1}
                    ^
)diag");
}

// A param named like a built-in of the language would never be read: an error, not ignored.
TEST(CaseFileDiagnostics, ReportsAParamThatShadowsABuiltinName) {
  const std::string errors = ErrorsOf(
      Mutate({{"estate_constraints:\n", "params: {dt: 0.5, gain: 2}\nestate_constraints:\n"}}));
  EXPECT_NE(errors.find("error: params.dt has the name of a built-in of the expression language"),
            std::string::npos)
      << errors;
  EXPECT_EQ(errors.find("params.gain"), std::string::npos) << errors;
}

TEST(CaseFileDiagnostics, ReportsFjWithoutJerkLimits) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: F_O\n", "  - builtin: F_O\n  - builtin: F_J\n"}})),
      R"diag(case.yaml:43:14: error: control_constraints[2].builtin: F_J needs jerk limits (limits.jerk)
      - builtin: F_J
                 ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnAsbThatIsNotKnown) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"asb: none\n", "asb: emergency_stop\n"}})),
      R"diag(case.yaml:45:6: error: asb must be one of none, max_deceleration, mixable, got 'emergency_stop'
    asb: emergency_stop
         ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsMixableAsbWithoutAlpha) {
  EXPECT_EQ(ErrorsOf(Mutate({{"asb: none\n", "asb: {kind: mixable}\n"}})),
            R"diag(case.yaml:45:6: error: asb: missing required key 'alpha'
    asb: {kind: mixable}
         ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnInvalidDamper) {
  EXPECT_EQ(ErrorsOf(Mutate(
                {{"asb: none\n", "asb: {kind: none, damper: {a: -1, d_s: 0.2, d_i: 0.1}}\n"}})),
            R"diag(case.yaml:45:31: error: asb.damper.a must be > 0 [m/s], got -1
    asb: {kind: none, damper: {a: -1, d_s: 0.2, d_i: 0.1}}
                                  ^
case.yaml:45:50: error: asb.damper.d_i must be > d_s = 0.2 [m], got 0.1
    asb: {kind: none, damper: {a: -1, d_s: 0.2, d_i: 0.1}}
                                                     ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnEmptyConstraintList) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"estate_constraints:\n  - builtin: f_P\n", "estate_constraints: []\n"}})),
      R"diag(case.yaml:38:21: error: estate_constraints must list at least one constraint
    estate_constraints: []
                        ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAUserConstraintWithoutForEach) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"  - builtin: F_O\n",
                        "  - builtin: F_O\n  - name: mine\n    expression: \"u[0] <= 1\"\n"}})),
      R"diag(case.yaml:43:5: error: control_constraints[2]: missing required key 'for_each'
      - name: mine
        ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsEveryErrorAtOnce) {
  EXPECT_EQ(ErrorsOf(Mutate({{"  dt: 0.01\n", "  dt: -1\n"},
                             {"  velocity: 1.5\n", "  velocity: .inf\n"},
                             {"  q: [0, 0]\n", "  q: [0]\n"},
                             {"asb: none\n", "asb: nothing\n"},
                             {"    - name: post\n", "    - name: post\n      colour: red\n"}})),
            R"diag(case.yaml:26:7: error: control.dt must be > 0 [s], got -1
      dt: -1
          ^
case.yaml:35:7: error: unknown key 'colour' in environment.obstacles[0]; expected one of: name, shape, size, radius, length, normal, offset, mesh, mesh_scale, pose
          colour: red
          ^
case.yaml:46:6: error: asb must be one of none, max_deceleration, mixable, got 'nothing'
    asb: nothing
         ^
case.yaml:30:13: error: limits.velocity must be a finite number, got .inf
      velocity: .inf
                ^
case.yaml:45:6: error: initial.q must have 2 elements (one per active joint: j1, j2), got 1
      q: [0]
         ^
)diag");
}

// The diagnostics of the valid case with a user constraint `mine` (`for_each`,
// `expression` as written in YAML) listed after the built-in `after` (F_O among the control
// constraints, f_P among the e-state ones).
std::string ErrorsWithUserConstraint(const std::string& after, const std::string& for_each,
                                     const std::string& expression) {
  const std::string entry = "  - builtin: " + after + "\n";
  return ErrorsOf(Mutate({{entry, entry + "  - name: mine\n    for_each: " + for_each +
                                      "\n    expression: " + expression + "\n"}}));
}

TEST(CaseFileDiagnostics, ReportsAnUnknownVariableInAUserExpression) {
  EXPECT_EQ(
      ErrorsWithUserConstraint("F_O", "joint", "\"u[j] <= qd_maxx[j]\""),
      R"diag(case.yaml:45:26: error: unknown indexed name `qd_maxx`; expected one of q, qd, qdd, u, q_min, q_max, qd_min, qd_max, qdd_min, qdd_max, qddd_min, qddd_max
        expression: "u[j] <= qd_maxx[j]"
                             ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnIndexOutOfRange) {
  EXPECT_EQ(ErrorsWithUserConstraint("F_O", "none", "'u[5] <= 1'"),
            R"diag(case.yaml:45:20: error: joint index 5 is out of range; expected 0 to 1
        expression: 'u[5] <= 1'
                       ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsADivisionByALiteralZero) {
  EXPECT_EQ(ErrorsWithUserConstraint("F_O", "joint", "u[j] <= q[j] / 0"),
            R"diag(case.yaml:45:32: error: division by zero; expected a non-zero denominator
        expression: u[j] <= q[j] / 0
                                   ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnExpressionNotAffineInU) {
  EXPECT_EQ(
      ErrorsWithUserConstraint("F_O", "joint", "\"u[j] * u[j] <= 1\""),
      R"diag(case.yaml:45:18: error: control constraint must be affine in u: `u[j] * u[j]` is a product of two terms that depend on u
        expression: "u[j] * u[j] <= 1"
                     ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAControlInAnEStateConstraint) {
  EXPECT_EQ(ErrorsWithUserConstraint("f_P", "joint", "\"u[j] <= 1\""),
            R"diag(case.yaml:42:18: error: e-state constraint must not depend on the control: `u[j]`
        expression: "u[j] <= 1"
                     ^
)diag");
}

TEST(CaseFileDiagnostics, PlacesTheCaretInsideABlockScalarExpression) {
  EXPECT_EQ(
      ErrorsWithUserConstraint("F_O", "joint", "|\n      u[j] <= qd_maxx[j]"),
      R"diag(case.yaml:46:15: error: unknown indexed name `qd_maxx`; expected one of q, qd, qdd, u, q_min, q_max, qd_min, qd_max, qdd_min, qdd_max, qddd_min, qddd_max
          u[j] <= qd_maxx[j]
                  ^
)diag");
}

TEST(CaseFileDiagnostics, ReportsAnEmptyFile) {
  EXPECT_EQ(
      ErrorsOf(""),
      R"diag(case.yaml:1:1: error: the case file must be a mapping starting with 'ccert: 1', got nothing
)diag");
}

TEST(CaseFileDiagnostics, ReportsTwoDocuments) {
  EXPECT_EQ(
      ErrorsOf(Mutate({{"asb: none\n", "asb: none\n---\nccert: 1\n"}})),
      R"diag(case.yaml:46:1: error: a case file holds one YAML document; remove this document marker and what follows
    ---
    ^
)diag");
}

// ---- task: (issue 14) ----

constexpr char kTask[] = R"yaml(task:
  point: {link: l2, xyz: [0.05, 0, 0]}
  regularisation: 1e-5
  segments:
    - {until: 1.5, velocity: [0, 0.2, 0]}
    - {until: 4, target: [0.3, 0.3, 0], gain: 2, max_speed: 0.4}
)yaml";

TEST(CaseFileTask, ReadsThePointTheRegularisationAndEverySegment) {
  model::LoadResult<Case> result = LoadCaseString(std::string(kBase) + kTask, "case.yaml");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  ASSERT_TRUE(result.value->task.has_value());
  const TaskSpec& task = *result.value->task;
  EXPECT_EQ(task.link, "l2");
  EXPECT_EQ(task.link_index, result.value->robot.FindLink("l2"));
  EXPECT_EQ(task.point, Eigen::Vector3d(0.05, 0, 0));
  EXPECT_EQ(task.regularisation, 1e-5);
  ASSERT_EQ(task.segments.size(), 2u);
  EXPECT_EQ(task.segments[0].kind, TaskSegmentKind::kVelocity);
  EXPECT_EQ(task.segments[0].until, 1.5);
  EXPECT_EQ(task.segments[0].velocity, Eigen::Vector3d(0, 0.2, 0));
  EXPECT_EQ(task.segments[1].kind, TaskSegmentKind::kTarget);
  EXPECT_EQ(task.segments[1].target, Eigen::Vector3d(0.3, 0.3, 0));
  EXPECT_EQ(task.segments[1].gain, 2.0);
  EXPECT_EQ(task.segments[1].max_speed, 0.4);
  EXPECT_EQ(task.duration(), 4.0);
  EXPECT_EQ(task.where.line, 47);
  EXPECT_FALSE(LoadCaseString(kBase, "case.yaml").value->task.has_value());
}

// The first line of the diagnostics of the base case with `task` appended.
std::string FirstTaskError(const std::string& task) {
  const std::string message = ErrorsOf(std::string(kBase) + task);
  return message.substr(0, message.find('\n'));
}

TEST(CaseFileTask, EveryMistakeIsLocated) {
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l9}\n  segments: [{until: 1, velocity: "
                           "[0, 0, 0]}]\n"),
            "case.yaml:47:17: error: task.point.link: the robot has no link 'l9'; its links are "
            "base, l1, l2");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: base}\n  segments: [{until: 1, "
                           "velocity: [0, 0, 0]}]\n"),
            "case.yaml:47:17: error: task.point.link: no active joint moves link "
            "'base', so the controller cannot move the task point");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l2}\n  segments:\n    - {until: 2, velocity: "
                           "[0, 0, 0]}\n    - {until: 2, velocity: [0, 0, 0]}\n"),
            "case.yaml:50:15: error: task.segments[1].until must be after the previous "
            "segment's end (2 s), got 2 [s]");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l2}\n  segments:\n    - {until: 2}\n"),
            "case.yaml:49:7: error: task.segments[0]: a segment needs velocity: [vx, vy, vz] "
            "(m/s, world frame) or target: [x, y, z] (m, world frame)");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l2}\n  segments:\n    - {until: 2, velocity: "
                           "[0, 0, 0], target: [1, 0, 0]}\n"),
            "case.yaml:49:47: error: task.segments[0].target: a segment has either a velocity "
            "or a target, not both");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l2}\n  segments:\n    - {until: 2, velocity: "
                           "[0, 0, 0], gain: 3}\n"),
            "case.yaml:49:45: error: task.segments[0].gain applies to a segment with a target, "
            "not to one with a velocity");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l2}\n  segments:\n    - {until: 2, target: "
                           "[0, 0, 0], max_speed: 0}\n"),
            "case.yaml:49:48: error: task.segments[0].max_speed must be > 0, got 0");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l2}\n  regularisation: 0\n  segments: "
                           "[{until: 1, velocity: [0, 0, 0]}]\n"),
            "case.yaml:48:19: error: task.regularisation must be > 0 [m²/rad²] (it makes the QP "
            "strictly convex), got 0");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l2}\n  segments: []\n"),
            "case.yaml:48:13: error: task.segments must list at least one segment");
  EXPECT_EQ(FirstTaskError("task:\n  point: {link: l2}\n  segment: []\n"),
            "case.yaml:48:3: error: unknown key 'segment' in task (did you mean 'segments'?); "
            "expected one of: point, "
            "regularisation, segments");
}

}  // namespace
}  // namespace ccert::constraints
