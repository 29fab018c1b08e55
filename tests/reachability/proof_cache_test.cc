// Proofs shared between joints: equal problems get equal keys, a shared tree is re-checked
// against the joint's own rows before use (a tree of another problem is rejected and the
// obligation searched), and a caller waits for the one searching its key.
#include "reachability/proof_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "reachability/joint_induction.h"
#include "tests/reachability/joint_test_cases.h"

namespace ccert::reachability {
namespace {

using testing::Builtin;
using testing::Compile;
using testing::JointLimits;

// Joints named j0, j1, … with the given limits.
constraints::EStateSchema Schema(const std::vector<JointLimits>& joints) {
  constraints::EStateSchema s;
  for (size_t i = 0; i < joints.size(); ++i) {
    s.joint_names.push_back("j" + std::to_string(i));
    s.joint_limits.push_back(testing::OneJointSchema(joints[i]).joint_limits[0]);
  }
  s.dt = joints.front().dt;
  return s;
}

// Naive {F_P, F_V, F_A} at 100 Hz: compatible when the joint stops within one step
// (q̇_M ≤ |q̈_m| δt), not otherwise.
JointLimits Limits(double qd) {
  JointLimits l;
  l.dt = 0.01;
  l.qd_min = -qd, l.qd_max = qd;
  return l;
}

const std::array<Interval, kNumStateDims> kRest{Interval(0.0), Interval(0.0), Interval(0.0)};

TEST(ObligationKey, EqualForJointsWithTheSameProblemOnly) {
  const auto schema = Schema({Limits(0.01), Limits(0.01), Limits(0.02)});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  ASSERT_EQ(ex.joints.size(), 3u);
  const std::string k0 = ObligationKey(set, ex.joints[0], ex.joints[0].domain, 1);
  EXPECT_EQ(k0, ObligationKey(set, ex.joints[1], ex.joints[1].domain, 1));
  EXPECT_NE(k0, ObligationKey(set, ex.joints[2], ex.joints[2].domain, 1));  // other limit
  EXPECT_NE(k0, ObligationKey(set, ex.joints[0], ex.joints[0].domain, 2));  // other m
  EXPECT_NE(k0, ObligationKey(set, ex.joints[0], kRest, 1));                // other box
}

TEST(RemapTreeRows, MapsRowsByPositionAndRefusesForeignRows) {
  ProofNode cases;
  cases.kind = ProofNode::kCases;
  cases.rows = {4, 6};
  const std::vector<ProofNode> tree{cases, ProofNode{}, ProofNode{}};
  const auto mapped = RemapTreeRows(tree, {4, 5, 6}, {10, 11, 12});
  ASSERT_EQ(mapped.size(), 3u);
  EXPECT_EQ(mapped[0].rows, (std::vector<int>{10, 12}));
  EXPECT_TRUE(RemapTreeRows(tree, {4, 5}, {10, 11}).empty());     // row 6 is foreign
  EXPECT_TRUE(RemapTreeRows(tree, {4, 5, 6}, {10, 11}).empty());  // sizes differ
}

TEST(ProofCache, ASecondJointReChecksTheFirstJointsProof) {
  const auto schema = Schema({Limits(0.01), Limits(0.01)});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  ProofCache cache;
  InductionOptions options;
  options.cache = &cache;
  const BnbOutcome first = ProveObligation(set, ex.joints[0], ex.joints[0].domain, 1, options);
  ASSERT_EQ(first.status, BnbStatus::kProved);
  const BnbOutcome second = ProveObligation(set, ex.joints[1], ex.joints[1].domain, 1, options);
  ASSERT_EQ(second.status, BnbStatus::kProved);
  // The same proof, naming the second joint's rows, and valid for it on its own.
  EXPECT_EQ(second.boxes, first.boxes);
  EXPECT_EQ(second.leaves, first.leaves);
  EXPECT_EQ(second.min_margin_proved, first.min_margin_proved);
  EXPECT_EQ(second.min_width_sampled, first.min_width_sampled);
  ASSERT_EQ(second.tree.size(), first.tree.size());
  bool any_cases = false;
  for (const ProofNode& node : second.tree) {
    if (node.kind != ProofNode::kCases) continue;
    any_cases = true;
    for (int r : node.rows)
      EXPECT_NE(std::find(ex.joints[1].rows.begin(), ex.joints[1].rows.end(), r),
                ex.joints[1].rows.end());
  }
  EXPECT_TRUE(any_cases);
  EXPECT_TRUE(CheckProofTree(set, ex.joints[1], ex.joints[1].domain, 1, second.tree).ok);
  EXPECT_FALSE(CheckProofTree(set, ex.joints[1], ex.joints[1].domain, 1, first.tree).ok);
}

TEST(ProofCache, AProofOfAnotherProblemUnderTheKeyIsRejectedAndTheObligationSearched) {
  // Joint 0 stops within one step (compatible), joint 1 does not.
  const auto schema = Schema({Limits(0.01), Limits(1.5)});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  InductionOptions plain;
  const BnbOutcome proved = ProveObligation(set, ex.joints[0], ex.joints[0].domain, 1, plain);
  ASSERT_EQ(proved.status, BnbStatus::kProved);
  // A cache that wrongly files joint 0's proof under joint 1's key.
  ProofCache cache;
  const std::string key = ObligationKey(set, ex.joints[1], ex.joints[1].domain, 1);
  bool owner = false;
  ASSERT_EQ(cache.Claim(key, &owner), nullptr);
  ASSERT_TRUE(owner);
  cache.Publish(key, std::make_shared<const ProofCache::Proof>(
                         ProofCache::Proof{proved.tree, ex.joints[0].rows, {}}));
  InductionOptions options;
  options.cache = &cache;
  options.max_boxes = 20000;  // the search then runs out of budget: never a proof
  const BnbOutcome r = ProveObligation(set, ex.joints[1], ex.joints[1].domain, 1, options);
  EXPECT_NE(r.status, BnbStatus::kProved);
  EXPECT_GT(r.boxes, 1000);  // it searched
}

TEST(ProofCache, ACallerWaitsForTheOneSearchingItsKey) {
  ProofCache cache;
  bool owner = false;
  ASSERT_EQ(cache.Claim("k", &owner), nullptr);
  ASSERT_TRUE(owner);
  std::shared_ptr<const ProofCache::Proof> got;
  bool second_owner = true;
  std::atomic<bool> returned{false};
  std::thread waiter([&] {
    got = cache.Claim("k", &second_owner);
    returned = true;
  });
  // Publish only once the waiter is known to be blocked in Claim: it cannot have returned.
  cache.AwaitWaiters("k", 1);
  EXPECT_FALSE(returned);
  ProofNode leaf;
  cache.Publish("k", std::make_shared<const ProofCache::Proof>(ProofCache::Proof{{leaf}, {1}, {}}));
  waiter.join();
  EXPECT_TRUE(returned);
  EXPECT_FALSE(second_owner);
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(got->tree.size(), 1u);
  // An unproved key publishes null: the next caller searches itself without owning it.
  ASSERT_EQ(cache.Claim("other", &owner), nullptr);
  cache.Publish("other", nullptr);
  EXPECT_EQ(cache.Claim("other", &second_owner), nullptr);
  EXPECT_FALSE(second_owner);
}

}  // namespace
}  // namespace ccert::reachability
