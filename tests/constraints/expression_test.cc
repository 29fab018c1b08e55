// Bad input to the constraint DSL: every error is a diagnostic `FILE:LINE:COL: error: …`
// with the caret under the offending sub-expression, and all errors are collected. Each
// test compares the whole diagnostic text.
#include "constraints/expression.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "constraints/constraint_set.h"

namespace ccert::constraints {
namespace {

// Two joints (elbow without a position limit), one (link, obstacle) pair, one user parameter.
EStateSchema Schema() {
  EStateSchema s;
  for (int i = 0; i < 2; ++i) {
    s.joint_names.push_back(i == 0 ? "shoulder" : "elbow");
    JointParameters p;
    p.q_min = -1, p.q_max = 1, p.qd_min = -1.5, p.qd_max = 1.5, p.qdd_min = -2, p.qdd_max = 2;
    p.has_position = i == 0;
    p.has_velocity = p.has_acceleration = true;
    if (i == 1) p.q_min = -JointParameters::kInf, p.q_max = JointParameters::kInf;
    s.joint_limits.push_back(p);
  }
  s.dt = 0.01;
  s.link_names = {"link6"};
  s.obstacle_names = {"wheel"};
  s.pairs = {{0, 0}};
  s.params = {{"margin", 0.1, {}}};
  return s;
}

// The expression as it sits in a case file line `    expr: "TEXT"`: its first character
// is at column 12.
ConstraintSpec UserSpec(const std::string& text) {
  ConstraintSpec spec;
  spec.name = "c";
  spec.expression.text = text;
  spec.expression.where = {"case.yaml", 12, 12};
  spec.expression.source_line = "    expr: \"" + text + "\"";
  spec.where = {"case.yaml", 11, 5};
  return spec;
}

std::string ControlDiagnostics(const std::string& text) {
  auto result = CompileConstraints(Schema(), {UserSpec(text)}, {});
  EXPECT_FALSE(result.ok());
  return result.diagnostics.Format();
}

std::string EStateDiagnostics(const std::string& text) {
  auto result = CompileConstraints(Schema(), {}, {UserSpec(text)});
  EXPECT_FALSE(result.ok());
  return result.diagnostics.Format();
}

TEST(ExpressionDiagnostics, ProductOfTwoControlsIsNotAffine) {
  EXPECT_EQ(ControlDiagnostics("u[0]*u[1] <= 1"),
            "case.yaml:12:12: error: control constraint must be affine in u: `u[0]*u[1]` is a "
            "product of two terms that depend on u\n"
            "        expr: \"u[0]*u[1] <= 1\"\n"
            "               ^\n");
}

TEST(ExpressionDiagnostics, SquareRootOfTheControlIsNotAffine) {
  EXPECT_EQ(ControlDiagnostics("sqrt(u[0]) <= 1"),
            "case.yaml:12:12: error: control constraint must be affine in u: `sqrt(u[0])` applies "
            "`sqrt` to a term that depends on u\n"
            "        expr: \"sqrt(u[0]) <= 1\"\n"
            "               ^\n");
}

TEST(ExpressionDiagnostics, DivisionByTheControlIsNotAffine) {
  EXPECT_EQ(ControlDiagnostics("q[0]/u[0] <= 1"),
            "case.yaml:12:12: error: control constraint must be affine in u: `q[0]/u[0]` divides "
            "by a term that depends on u\n"
            "        expr: \"q[0]/u[0] <= 1\"\n"
            "               ^\n");
}

TEST(ExpressionDiagnostics, PowerOfTheControlIsNotAffine) {
  EXPECT_EQ(ControlDiagnostics("u[0] ^ 2 <= 1"),
            "case.yaml:12:12: error: control constraint must be affine in u: `u[0] ^ 2` raises a "
            "term that depends on u to the power 2\n"
            "        expr: \"u[0] ^ 2 <= 1\"\n"
            "               ^\n");
}

TEST(ExpressionDiagnostics, EStateConstraintMustNotReadTheControl) {
  EXPECT_EQ(EStateDiagnostics("u[0] <= 1"),
            "case.yaml:12:12: error: e-state constraint must not depend on the control: `u[0]`\n"
            "        expr: \"u[0] <= 1\"\n"
            "               ^\n");
}

// Written, not folded: `0 * u[0]` folds to 0 but an e-state constraint must not mention u.
TEST(ExpressionDiagnostics, EStateConstraintMustNotMentionTheControlEvenTimesZero) {
  EXPECT_EQ(EStateDiagnostics("q[0] + 0 * u[0] <= 1"),
            "case.yaml:12:23: error: e-state constraint must not depend on the control: `u[0]`\n"
            "        expr: \"q[0] + 0 * u[0] <= 1\"\n"
            "                          ^\n");
}

TEST(ExpressionDiagnostics, UnknownNameIsReported) {
  EXPECT_EQ(ControlDiagnostics("foo + u[0] <= 1"),
            "case.yaml:12:12: error: unknown name `foo`; expected a parameter, a `let` name, dt, "
            "or an indexed variable\n"
            "        expr: \"foo + u[0] <= 1\"\n"
            "               ^\n");
}

TEST(ExpressionDiagnostics, UnknownFunctionIsReported) {
  EXPECT_EQ(ControlDiagnostics("bar(q[0]) + u[0] <= 1"),
            "case.yaml:12:12: error: unknown function `bar`; expected one of sqrt, abs, min, max, "
            "floor, ceil, min_over, distance, jab, jab_u\n"
            "        expr: \"bar(q[0]) + u[0] <= 1\"\n"
            "               ^\n");
}

// equal_forms (two forms of one function, their enclosures intersected) is the prelude's: a
// case's text that claimed two different expressions equal would make the analysis unsound.
TEST(ExpressionDiagnostics, EqualFormsIsNotACaseFunction) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= equal_forms(q[0], q[0])"),
            "case.yaml:12:20: error: `equal_forms` is reserved for the built-ins (`ccert lint` "
            "prints it in their text): it claims its two arguments are one function, which a "
            "case cannot prove; expected one of the two forms\n"
            "        expr: \"u[0] <= equal_forms(q[0], q[0])\"\n"
            "                       ^\n");
}

TEST(ExpressionDiagnostics, UnknownJointIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[wrist] <= 1"),
            "case.yaml:12:14: error: unknown joint `wrist`; expected one of shoulder, elbow, an "
            "integer or `j`\n"
            "        expr: \"u[wrist] <= 1\"\n"
            "                 ^\n");
}

TEST(ExpressionDiagnostics, JointIndexOutOfRangeIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[7] <= 1"),
            "case.yaml:12:14: error: joint index 7 is out of range; expected 0 to 1\n"
            "        expr: \"u[7] <= 1\"\n"
            "                 ^\n");
}

TEST(ExpressionDiagnostics, WrongArityIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= min(q[0])"),
            "case.yaml:12:20: error: `min` expects 2 arguments, got 1\n"
            "        expr: \"u[0] <= min(q[0])\"\n"
            "                       ^\n");
}

TEST(ExpressionDiagnostics, DivisionByALiteralZeroIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= q[0] / 0"),
            "case.yaml:12:27: error: division by zero; expected a non-zero denominator\n"
            "        expr: \"u[0] <= q[0] / 0\"\n"
            "                              ^\n");
}

TEST(ExpressionDiagnostics, UnclosedParenthesisIsASyntaxError) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= (q[0] + 1"),
            "case.yaml:12:29: error: expected `)`, got end of expression\n"
            "        expr: \"u[0] <= (q[0] + 1\"\n"
            "                                ^\n");
}

TEST(ExpressionDiagnostics, NonFiniteNumberIsRejected) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= 1e999"),
            "case.yaml:12:20: error: number `1e999` is not finite; expected a finite number\n"
            "        expr: \"u[0] <= 1e999\"\n"
            "                       ^\n");
}

TEST(ExpressionDiagnostics, UnknownLinkAndObstacleAreBothReported) {
  EXPECT_EQ(ControlDiagnostics("jab_u(link9, wheel) <= distance(link6, moon)"),
            "case.yaml:12:18: error: unknown link `link9`; expected one of link6\n"
            "        expr: \"jab_u(link9, wheel) <= distance(link6, moon)\"\n"
            "                     ^\n"
            "case.yaml:12:51: error: unknown obstacle `moon`; expected one of wheel\n"
            "        expr: \"jab_u(link9, wheel) <= distance(link6, moon)\"\n"
            "                                                      ^\n");
}

TEST(ExpressionDiagnostics, EveryErrorOfAnExpressionIsCollected) {
  EXPECT_EQ(ControlDiagnostics("foo + u[9] <= bar(1)"),
            "case.yaml:12:12: error: unknown name `foo`; expected a parameter, a `let` name, dt, "
            "or an indexed variable\n"
            "        expr: \"foo + u[9] <= bar(1)\"\n"
            "               ^\n"
            "case.yaml:12:20: error: joint index 9 is out of range; expected 0 to 1\n"
            "        expr: \"foo + u[9] <= bar(1)\"\n"
            "                       ^\n"
            "case.yaml:12:26: error: unknown function `bar`; expected one of sqrt, abs, min, max, "
            "floor, ceil, min_over, distance, jab, jab_u\n"
            "        expr: \"foo + u[9] <= bar(1)\"\n"
            "                             ^\n");
}

TEST(ExpressionDiagnostics, LoopJointOutsideForEachIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[j] <= 1"),
            "case.yaml:12:14: error: `j` is only defined inside `for_each: joint`; expected a "
            "joint name or an integer\n"
            "        expr: \"u[j] <= 1\"\n"
            "                 ^\n");
}

TEST(ExpressionDiagnostics, MissingComparisonIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[0] + 1"),
            "case.yaml:12:20: error: expected `<=` or `>=` after the left-hand side, got end of "
            "expression\n"
            "        expr: \"u[0] + 1\"\n"
            "                       ^\n");
}

TEST(ExpressionDiagnostics, SecondComparisonIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= 1 <= 2"),
            "case.yaml:12:22: error: expected end of expression (one comparison per constraint), "
            "got `<=`\n"
            "        expr: \"u[0] <= 1 <= 2\"\n"
            "                         ^\n");
}

TEST(ExpressionDiagnostics, ControlConstraintWithoutControlIsReported) {
  EXPECT_EQ(ControlDiagnostics("q[0] <= 1"),
            "case.yaml:12:12: error: control constraint does not depend on u; expected an "
            "inequality on the control u (or write it as an e-state constraint)\n"
            "        expr: \"q[0] <= 1\"\n"
            "               ^\n");
}

TEST(ExpressionDiagnostics, MissingLimitIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[1] <= q_max[elbow]"),
            "case.yaml:12:20: error: `q_max[1]` is not given: joint `elbow` has no position limit; "
            "expected a joint with one\n"
            "        expr: \"u[1] <= q_max[elbow]\"\n"
            "                       ^\n");
}

TEST(ExpressionDiagnostics, MinOverWithVariableWidthIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= min_over(n, q[0], q[0]*2, n)"),
            "case.yaml:12:38: error: `min_over` upper bound must be the lower bound plus a "
            "constant between 0 and 1000; expected e.g. `n0 + 1` for lower bound `n0`\n"
            "        expr: \"u[0] <= min_over(n, q[0], q[0]*2, n)\"\n"
            "                                         ^\n");
}

TEST(ExpressionDiagnostics, LetHidingANameIsReported) {
  EXPECT_EQ(ControlDiagnostics("let x = 2; let x = 3; u[0] <= x"),
            "case.yaml:12:27: error: `let x` would hide an existing name; expected a new name\n"
            "        expr: \"let x = 2; let x = 3; u[0] <= x\"\n"
            "                              ^\n");
}

TEST(ExpressionDiagnostics, DanglingOperatorIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= 2 *"),
            "case.yaml:12:23: error: expected an expression, got end of expression\n"
            "        expr: \"u[0] <= 2 *\"\n"
            "                          ^\n");
}

TEST(ExpressionDiagnostics, UnexpectedCharacterIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= q[0] # hi"),
            "case.yaml:12:25: error: unexpected character `#`; expected an expression\n"
            "        expr: \"u[0] <= q[0] # hi\"\n"
            "                            ^\n");
}

TEST(ExpressionDiagnostics, NonIntegerExponentIsReported) {
  EXPECT_EQ(ControlDiagnostics("u[0] <= q[0]^1.5"),
            "case.yaml:12:25: error: expected an integer exponent between -64 and 64 after `^`, "
            "got `1.5`\n"
            "        expr: \"u[0] <= q[0]^1.5\"\n"
            "                            ^\n");
}

TEST(ExpressionDiagnostics, SyntaxErrorsOfSeveralStatementsAreAllReported) {
  EXPECT_EQ(ControlDiagnostics("let a = ; let b = (1; u[0] <= 1"),
            "case.yaml:12:20: error: expected an expression, got `;`\n"
            "        expr: \"let a = ; let b = (1; u[0] <= 1\"\n"
            "                       ^\n"
            "case.yaml:12:32: error: expected `)`, got `;`\n"
            "        expr: \"let a = ; let b = (1; u[0] <= 1\"\n"
            "                                   ^\n");
}

TEST(ExpressionDiagnostics, DeepNestingIsAnErrorNotACrash) {
  const std::string text = "u[0] <= " + std::string(200, '(') + "1" + std::string(200, ')');
  const std::string message = ControlDiagnostics(text);
  EXPECT_EQ(message.substr(0, message.find('\n')),
            "case.yaml:12:68: error: expression nested too deeply; expected at most 48 levels");
}

TEST(ExpressionDiagnostics, LaterLinesOfAMultiLineExpressionGetTheirOwnLineAndColumn) {
  ConstraintSpec spec = UserSpec("u[0] <=\n  foo");
  spec.expression.source_line = "    expr: |";
  auto result = CompileConstraints(Schema(), {spec}, {});
  EXPECT_EQ(result.diagnostics.Format(),
            "case.yaml:13:3: error: unknown name `foo`; expected a parameter, a `let` name, dt, or "
            "an indexed variable\n"
            "      foo\n"
            "      ^\n");
}

TEST(ExpressionDiagnostics, LetsThatDoubleTheTreeAreBoundedNotExponential) {
  std::string text;
  for (int i = 0; i < 40; ++i)
    text += "let a" + std::to_string(i + 1) + " = " + (i ? "a" + std::to_string(i) : "q[0]") +
            " + " + (i ? "a" + std::to_string(i) : "q[0]") + "; ";
  text += "u[0] <= a40";
  const std::string message = ControlDiagnostics(text);
  // Reported once, at `a14` (the first let over the limit); later lets using it are quiet.
  EXPECT_EQ(message.find("error:"), message.rfind("error:"));
  EXPECT_EQ(message.substr(0, message.find('\n')),
            "case.yaml:12:264: error: expression too large once `let`s are expanded; expected at "
            "most 20000 operations, 200 levels and 100000 operations per evaluation (a min_over "
            "body counts once per value of its variable)");
}

// A sum of 20,000 terms is 20,000 levels deep: refused while parsing, before any recursive
// pass can overflow the stack (it crashed the binder).
TEST(ExpressionDiagnostics, ALongSumIsRefusedWhileParsingNotACrash) {
  std::string text = "u[0] <= q[0]";
  for (int i = 0; i < 20000; ++i) text += " + q[0]";
  const std::string message = ControlDiagnostics(text);
  EXPECT_EQ(message.substr(0, message.find('\n')),
            "case.yaml:12:20: error: expression too deep: more than 200 nested operations (a sum "
            "or product of N terms is N levels); simplify it");
  std::string fine = "u[0] <= q[0]";
  for (int i = 0; i < 150; ++i) fine += " + q[0]";
  EXPECT_TRUE(CompileConstraints(Schema(), {UserSpec(fine)}, {}).ok());
}

// Constant folding in doubles must not hand an infinite or NaN bound to the analyses (check
// exited 4 on "Interval: invalid bounds [nan, nan]"): a located error, as 1/0 is.
TEST(ExpressionDiagnostics, NonFiniteConstantsAndZeroToANegativePowerAreErrors) {
  const std::string nan = ControlDiagnostics("u[0] <= 1e308*10 - 1e308*10");
  EXPECT_EQ(nan.substr(0, nan.find('\n')),
            "case.yaml:12:20: error: a constant sub-expression evaluates to NaN in double "
            "precision; expected finite constants");
  const std::string inf = ControlDiagnostics("1e300*1e300*u[0] <= 1");
  EXPECT_EQ(inf.substr(0, inf.find('\n')),
            "case.yaml:12:12: error: a constant sub-expression evaluates to +infinity in double "
            "precision; expected finite constants");
  const std::string pow = ControlDiagnostics("u[0] <= 0^-1");
  EXPECT_EQ(pow.substr(0, pow.find('\n')),
            "case.yaml:12:20: error: zero to a negative power; expected a non-zero base");
  EXPECT_TRUE(CompileConstraints(Schema(), {UserSpec("u[0] <= 2^-1 + 1e308 * 1.5")}, {}).ok());
}

// Nested min_overs multiply their spans: 1001³ evaluations of the body per row evaluation
// would stall every analysis (and the time budget cannot interrupt one evaluation).
TEST(ExpressionDiagnostics, MinOverNestingBeyondTheEvaluationCostIsAnError) {
  const std::string nested =
      "u[0] <= min_over(a, 0, 1000, min_over(b, 0, 1000, min_over(c, 0, 1000, a + b + c)))";
  EXPECT_NE(ControlDiagnostics(nested).find("100000 operations per evaluation"), std::string::npos);
  EXPECT_TRUE(
      CompileConstraints(Schema(), {UserSpec("u[0] <= min_over(a, 0, 1000, q[0] + a)")}, {}).ok());
}

// A built-in as its case-file entry at line 20, column 7.
ConstraintSpec BuiltinSpec(const std::string& name) {
  ConstraintSpec spec;
  spec.builtin = name;
  spec.where = {"case.yaml", 20, 7};
  return spec;
}

std::string ControlDiagnostics(const ConstraintSpec& spec) {
  auto result = CompileConstraints(Schema(), {spec}, {});
  EXPECT_FALSE(result.ok());
  return result.diagnostics.Format();
}

TEST(BuiltinDiagnostics, UnknownBuiltinListsTheKnownOnes) {
  ConstraintSpec spec = BuiltinSpec("F_X");
  EXPECT_EQ(ControlDiagnostics(spec),
            "case.yaml:20:7: error: unknown built-in 'F_X'; the control built-ins are F_P, F_V, "
            "F_A, F_P', F_P*, F_O, F_C, F_J\n");
}

TEST(BuiltinDiagnostics, DamperWithoutParametersNamesTheUnknownAndTheMissingOnes) {
  ConstraintSpec spec = BuiltinSpec("F_C");
  spec.params = {{"a", 0.5}, {"speed", 1.0}};
  EXPECT_EQ(ControlDiagnostics(spec),
            "case.yaml:20:7: error: F_C has no parameter 'speed'; it takes a, d_s, d_i\n"
            "case.yaml:20:7: error: F_C needs the parameters d_s, d_i: give asb.damper {a, d_s, "
            "d_i} or params\n");
}

TEST(BuiltinDiagnostics, EStateBuiltinInTheControlListIsReported) {
  ConstraintSpec spec = BuiltinSpec("f_P");
  EXPECT_EQ(ControlDiagnostics(spec),
            "case.yaml:20:7: error: f_P is an e-state constraint (f_*): list it under "
            "estate_constraints; the control built-ins are F_P, F_V, F_A, F_P', F_P*, F_O, F_C, "
            "F_J\n");
}

TEST(BuiltinDiagnostics, MissingLimitOfABuiltinIsReportedAtTheSpec) {
  ConstraintSpec spec = BuiltinSpec("F_P");
  spec.joints = {"elbow"};
  EXPECT_EQ(ControlDiagnostics(spec),
            "case.yaml:20:7: error: in built-in `F_P`: `q_max[1]` is not given: joint `elbow` has "
            "no position limit; expected a joint with one\n"
            "case.yaml:20:7: error: in built-in `F_P`: `q_min[1]` is not given: joint `elbow` has "
            "no position limit; expected a joint with one\n");
}

TEST(BuiltinDiagnostics, UnknownJointInTheSubsetIsReported) {
  ConstraintSpec spec = BuiltinSpec("F_V");
  spec.joints = {"wrist"};
  EXPECT_EQ(
      ControlDiagnostics(spec),
      "case.yaml:20:7: error: unknown joint 'wrist'; the active joints are shoulder, elbow\n");
}

TEST(BuiltinDiagnostics, WhenOnABuiltinIsReportedAtTheGuard) {
  ConstraintSpec spec = BuiltinSpec("F_V");
  spec.when.text = "q[0] >= 0";
  spec.when.where = {"case.yaml", 21, 13};
  spec.when.source_line = "      when: \"q[0] >= 0\"";
  EXPECT_EQ(ControlDiagnostics(spec),
            "case.yaml:21:13: error: 'when' is for user constraints; built-in F_V is per joint\n"
            "          when: \"q[0] >= 0\"\n"
            "                ^\n");
}

TEST(BuiltinDiagnostics, AnotherLoopOnABuiltinIsReported) {
  ConstraintSpec spec = BuiltinSpec("F_O");
  spec.for_each = ForEach::kJoint;
  EXPECT_EQ(
      ControlDiagnostics(spec),
      "case.yaml:20:7: error: 'for_each' is for user constraints; built-in F_O is per pair\n");
}

TEST(BuiltinDiagnostics, UnknownLinkAndObstacleOfAListedPairAreReported) {
  ConstraintSpec spec = BuiltinSpec("F_O");
  spec.pairs = {{"link9", "moon"}};
  EXPECT_EQ(ControlDiagnostics(spec),
            "case.yaml:20:7: error: unknown link 'link9'; the links with collision geometry moved "
            "by an active joint are link6\n"
            "case.yaml:20:7: error: unknown obstacle 'moon'; the obstacles are wheel\n");
}

TEST(GuardDiagnostics, GuardMustNotReadTheControl) {
  ConstraintSpec spec = UserSpec("u[0] <= 1");
  spec.when.text = "u[1] <= 0";
  spec.when.where = {"case.yaml", 13, 12};
  spec.when.source_line = "    when: \"u[1] <= 0\"";
  auto result = CompileConstraints(Schema(), {spec}, {});
  EXPECT_EQ(result.diagnostics.Format(),
            "case.yaml:13:12: error: `when` guard must not depend on the control: `u[1]`\n"
            "        when: \"u[1] <= 0\"\n"
            "               ^\n");
}

TEST(GuardDiagnostics, DistanceWithoutPairOutsideAPairLoopIsReported) {
  EXPECT_EQ(ControlDiagnostics("jab_u() <= distance() / dt"),
            "case.yaml:12:12: error: `jab_u()` without a pair is only defined inside `for_each: "
            "pair`; expected `jab_u(LINK, OBSTACLE)`\n"
            "        expr: \"jab_u() <= distance() / dt\"\n"
            "               ^\n"
            "case.yaml:12:23: error: `distance()` without a pair is only defined inside "
            "`for_each: pair`; expected `distance(LINK, OBSTACLE)`\n"
            "        expr: \"jab_u() <= distance() / dt\"\n"
            "                          ^\n");
}

}  // namespace
}  // namespace ccert::constraints
