// Edit distance and "did you mean": the suggestions of unknown subcommands, options and keys.
#include "model/spelling.h"

#include <gtest/gtest.h>

namespace ccert::model {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndTranspositions) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("check", "check"), 0);
  EXPECT_EQ(EditDistance("", "lint"), 4);
  EXPECT_EQ(EditDistance("chek", "check"), 1);    // insertion
  EXPECT_EQ(EditDistance("checkk", "check"), 1);  // deletion
  EXPECT_EQ(EditDistance("chuck", "check"), 1);   // substitution
  EXPECT_EQ(EditDistance("jrek", "jerk"), 1);     // transposition
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("ca", "abc"), 3);  // optimal string alignment: no edit twice
  EXPECT_EQ(EditDistance("abc", "ca"), 3);
}

TEST(ClosestName, SuggestsOnlyWhatIsCloseEnoughToBeATypo) {
  const std::vector<std::string_view> commands = {"lint", "check", "verify-cert", "init"};
  EXPECT_EQ(ClosestName("chek", commands), "check");
  EXPECT_EQ(ClosestName("lnit", commands), "lint");  // ties: the first in order
  EXPECT_EQ(ClosestName("verify-crt", commands), "verify-cert");
  EXPECT_EQ(ClosestName("frobnicate", commands), std::nullopt);
  EXPECT_EQ(ClosestName("check", commands), std::nullopt);  // not a typo
  EXPECT_EQ(ClosestName("", commands), std::nullopt);
  // Short names: at most a third of the length (rounded down) may differ.
  const std::vector<std::string_view> keys = {"dt", "q", "level"};
  EXPECT_EQ(ClosestName("dtt", keys), "dt");
  EXPECT_EQ(ClosestName("dx", keys), std::nullopt);
  EXPECT_EQ(ClosestName("x", keys), std::nullopt);
  EXPECT_EQ(ClosestName("lvl", keys), std::nullopt);  // 2 edits in 5 letters: too far
  EXPECT_EQ(ClosestName("levle", keys), "level");
  EXPECT_EQ(ClosestName("verbos", {"quiet", "verbose"}), "verbose");
}

TEST(DidYouMean, IsTheOneWordingOfSuggestions) {
  EXPECT_EQ(DidYouMean("jrek", {"position", "velocity", "acceleration", "jerk"}),
            "did you mean 'jerk'?");
  EXPECT_EQ(DidYouMean("colour", {"name", "shape", "pose"}), "");
}

}  // namespace
}  // namespace ccert::model
