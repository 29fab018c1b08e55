// report_view: the tolerant accessors every renderer reads report.json through, the verdict
// groups and the crossing rows.
#include "reports/internal/report_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ccert::reports::internal {
namespace {

TEST(ReportView, ParsesAnyJsonButOnlyAVersionOneReportAsAReport) {
  EXPECT_FALSE(ParseJson("not json {"));
  EXPECT_TRUE(ParseJson("[1, 2]"));
  EXPECT_THROW(ParseReport("[1, 2]"), std::invalid_argument);
  EXPECT_THROW(ParseReport("{\"ccert_report\": 2}"), std::invalid_argument);
  EXPECT_NO_THROW(ParseReport("{\"ccert_report\": 1}"));
}

TEST(ReportView, FindsMembersOnlyInObjectsAndChainsThroughNull) {
  const Json j = Json::parse(R"({"a": {"b": 1}, "s": "x"})");
  EXPECT_NE(Find(Find(&j, "a"), "b"), nullptr);
  EXPECT_EQ(Find(Find(&j, "missing"), "b"), nullptr);
  EXPECT_EQ(Find(j["s"], "b"), nullptr);
  EXPECT_NE(FindObject(j, "a"), nullptr);
  EXPECT_EQ(FindObject(j, "s"), nullptr);
}

TEST(ReportView, ShowsAnyValueAsTextWithObjectKeysSorted) {
  const Json j = Json::parse(R"({"s": "x", "n": 1.5, "o": {"z": 1, "a": 2}, "null": null,
                                 "list": ["a", 2, null, true]})");
  EXPECT_EQ(Text(j, "s"), "x");
  EXPECT_EQ(Text(j, "n"), "1.5");
  EXPECT_EQ(Text(j, "o"), "{\"a\":2,\"z\":1}");
  EXPECT_FALSE(Text(j, "null"));
  EXPECT_FALSE(Text(j, "absent"));
  EXPECT_EQ(Texts(j, "list"), (std::vector<std::string>{"a", "2", "true"}));
  EXPECT_EQ(Strings(j, "list"), (std::vector<std::string>{"a"}));
}

TEST(ReportView, ReadsBooleansAndNumberArraysTolerantly) {
  const Json j = Json::parse(R"({"t": true, "s": "true", "xs": [1, "inf", null, "x"]})");
  EXPECT_EQ(Bool(j, "t"), true);
  EXPECT_FALSE(Bool(j, "s"));
  const std::vector<double> xs = NumbersOrNaN(j, "xs");
  ASSERT_EQ(xs.size(), 4u);
  EXPECT_EQ(xs[0], 1.0);
  EXPECT_TRUE(std::isinf(xs[1]));
  EXPECT_TRUE(std::isnan(xs[2]));
  EXPECT_TRUE(std::isnan(xs[3]));
}

TEST(ReportView, GroupsEveryVerdictOfTheFormat) {
  EXPECT_EQ(GroupOf("certified"), VerdictGroup::kCertified);
  EXPECT_EQ(GroupOf("certified_with_asb"), VerdictGroup::kCertified);
  EXPECT_EQ(GroupOf("incompatible"), VerdictGroup::kFinding);
  EXPECT_EQ(GroupOf("asb_required"), VerdictGroup::kFinding);
  EXPECT_EQ(GroupOf("invalid"), VerdictGroup::kFinding);
  EXPECT_EQ(GroupOf("inconclusive"), VerdictGroup::kInconclusive);
  EXPECT_EQ(GroupOf("Certified"), VerdictGroup::kUnknown);
  EXPECT_EQ(GroupOf(""), VerdictGroup::kUnknown);
}

TEST(ReportView, ListsTheCrossingRowsLowerFirstAndLeavesOutUnnamedOnes) {
  const Json c = Json::parse(R"json({"upper_bound_constraint": "F_P(j1, upper)",
                                 "upper_bound_where": "case.yaml:14",
                                 "lower_bound_constraint": "F_A(j1, lower)"})json");
  const std::vector<CrossingBound> rows = CrossingBounds(c);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].side, "lower");
  EXPECT_EQ(rows[0].constraint, "F_A(j1, lower)");
  EXPECT_EQ(rows[0].where, "");
  EXPECT_EQ(rows[1].side, "upper");
  EXPECT_EQ(rows[1].where, "case.yaml:14");
  EXPECT_TRUE(CrossingBounds(Json::parse(R"({"lower_bound_constraint": ""})")).empty());
}

TEST(NumberText, PrintsNineDigitsForPeopleAndTheShortestExactText) {
  EXPECT_EQ(Short(0.1 + 0.2), "0.3");
  EXPECT_EQ(Short(1e-6), "1e-06");
  EXPECT_EQ(Short(-std::nan("")), "nan");
  EXPECT_EQ(Short(-INFINITY), "-inf");
  EXPECT_EQ(Exact(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(Significant(3.14159265, 4), "3.142");
  EXPECT_EQ(Significant(0.1 + 0.2, 9), Short(0.1 + 0.2));
}

}  // namespace
}  // namespace ccert::reports::internal
