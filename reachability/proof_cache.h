// Proofs shared between joints whose decoupled problems are the same (the six joints of an arm
// with equal limits and constraints): the first joint to meet an obligation searches it, the
// others re-check its proof tree instead of searching again. Soundness never rests on the
// sharing: a shared tree is accepted only after CheckProofTree has re-analysed it against the
// joint's own rows; the key only decides which tree is worth re-checking.
// Depends on constraints/ and reachability/ only.
#pragma once

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "reachability/interval.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::reachability {

/// A canonical text of an obligation: the period, the tracked dimensions, the domain, the
/// box x0, m, and every row's compiled programs with the joint's own index written as "self".
/// Equal keys mean the same problem up to the joint's index (the row programs evaluate alike).
std::string ObligationKey(const constraints::ConstraintSet& set, const JointSystem& system,
                          const std::array<Interval, kNumStateDims>& x0, int m);

/// A proof tree with the ConstraintSet rows it names replaced by the rows at the same
/// positions of another joint's system: `from` and `to` are JointSystem::rows. Empty when a
/// row of the tree is not in `from` or the systems differ in size.
std::vector<ProofNode> RemapTreeRows(const std::vector<ProofNode>& tree,
                                     const std::vector<int>& from, const std::vector<int>& to);

/// Thread-safe store of proved obligations by key.
class ProofCache {
 public:
  struct Proof {
    std::vector<ProofNode> tree;
    std::vector<int> rows;  // JointSystem::rows of the joint it was proved for
    std::vector<double> min_width_point;
  };

  /// The proof stored under `key`, waiting while another caller is searching it. When there
  /// is none and nobody searches it, the caller becomes its owner (`*owner` = true, returns
  /// null) and must call Publish, whatever the outcome.
  std::shared_ptr<const Proof> Claim(const std::string& key, bool* owner);
  /// Ends the search of an owned key: `proof` is null when it was not proved.
  void Publish(const std::string& key, std::shared_ptr<const Proof> proof);

  /// For tests: blocks until `count` callers are blocked in Claim waiting for `key` to be
  /// published (a waiter counts from the moment it releases the lock to wait until it wakes).
  void AwaitWaiters(const std::string& key, int count);

 private:
  struct Entry {
    bool pending = true;
    int waiters = 0;  // callers blocked in Claim on this key
    std::shared_ptr<const Proof> proof;
  };
  std::mutex mutex_;
  std::condition_variable published_;
  std::condition_variable waiting_;  // a caller started waiting (AwaitWaiters)
  std::map<std::string, Entry> entries_;
};

}  // namespace ccert::reachability
