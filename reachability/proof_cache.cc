#include "reachability/proof_cache.h"

#include <algorithm>
#include <bit>
#include <cstdint>

namespace ccert::reachability {
namespace {

void AppendNumber(std::int64_t x, std::string* key) {
  *key += std::to_string(x);
  *key += ',';
}

void AppendDouble(double x, std::string* key) { AppendNumber(std::bit_cast<std::int64_t>(x), key); }

// The instructions of `program`, min_over bodies inlined, with joint `self` as -1.
void AppendProgram(const constraints::ProgramStore& store, const constraints::ProgramRef& program,
                   int self, std::string* key) {
  using constraints::OpCode;
  *key += '{';
  for (std::int32_t i = program.begin; i < program.begin + program.size; ++i) {
    const constraints::Instruction& ins = store.code[static_cast<size_t>(i)];
    AppendNumber(static_cast<int>(ins.op), key);
    switch (ins.op) {
      case OpCode::kQ:
      case OpCode::kQd:
      case OpCode::kQdd:
      case OpCode::kU:
        AppendNumber(ins.a == self ? -1 : ins.a, key);
        AppendNumber(ins.b, key);
        AppendDouble(ins.value, key);
        break;
      case OpCode::kMinOver:
        AppendProgram(store, store.programs[static_cast<size_t>(ins.a)], self, key);
        AppendNumber(ins.b, key);
        AppendDouble(ins.value, key);
        break;
      default:
        AppendNumber(ins.a, key);
        AppendNumber(ins.b, key);
        AppendDouble(ins.value, key);
        break;
    }
  }
  *key += '}';
}

}  // namespace

std::string ObligationKey(const constraints::ConstraintSet& set, const JointSystem& system,
                          const std::array<Interval, kNumStateDims>& x0, int m) {
  std::string key = "m=";
  AppendNumber(m, &key);
  key += "dt=";
  AppendDouble(system.dt, &key);
  for (int d = 0; d < kNumStateDims; ++d) {
    const size_t i = static_cast<size_t>(d);
    key += system.tracked[i] ? 'T' : 'U';
    for (double x : {system.limit_lower[i], system.limit_upper[i], system.domain[i].lower(),
                     system.domain[i].upper()})
      AppendDouble(x, &key);
    if (system.tracked[i]) {
      AppendDouble(x0[i].lower(), &key);
      AppendDouble(x0[i].upper(), &key);
    }
  }
  const constraints::ProgramStore& store = set.store();
  for (int r : system.rows) {
    const constraints::RowProgram& p = set.row_programs()[static_cast<size_t>(r)];
    key += "row";
    if (p.guard.size > 0) AppendProgram(store, p.guard, system.joint, &key);
    key += 'b';
    AppendProgram(store, p.b, system.joint, &key);
    for (int c = p.coefficient_begin; c < p.coefficient_end; ++c) {
      const constraints::RowCoefficient& co = set.coefficients()[static_cast<size_t>(c)];
      if (co.joint != system.joint) continue;
      key += co.is_constant ? 'k' : 'p';
      if (co.is_constant) {
        AppendDouble(co.value, &key);
      } else {
        AppendProgram(store, co.program, system.joint, &key);
      }
    }
  }
  return key;
}

std::vector<ProofNode> RemapTreeRows(const std::vector<ProofNode>& tree,
                                     const std::vector<int>& from, const std::vector<int>& to) {
  if (from.size() != to.size()) return {};
  std::vector<ProofNode> out = tree;
  for (ProofNode& node : out) {
    for (int& row : node.rows) {
      const auto it = std::find(from.begin(), from.end(), row);
      if (it == from.end()) return {};
      row = to[static_cast<size_t>(it - from.begin())];
    }
  }
  return out;
}

std::shared_ptr<const ProofCache::Proof> ProofCache::Claim(const std::string& key, bool* owner) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto [it, inserted] = entries_.try_emplace(key);
  *owner = inserted;
  if (inserted) return nullptr;
  // A reference, not the structured binding `it`: C++17 lambdas cannot capture a binding
  // (clang 14 refuses it; C++20 allows it but clang implements that only from 16).
  Entry& entry = it->second;
  if (entry.pending) {
    ++entry.waiters;
    waiting_.notify_all();
    published_.wait(lock, [&entry] { return !entry.pending; });
    --entry.waiters;
  }
  return entry.proof;
}

void ProofCache::AwaitWaiters(const std::string& key, int count) {
  std::unique_lock<std::mutex> lock(mutex_);
  waiting_.wait(lock, [&] {
    const auto it = entries_.find(key);
    return it != entries_.end() && it->second.waiters >= count;
  });
}

void ProofCache::Publish(const std::string& key, std::shared_ptr<const Proof> proof) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& e = entries_[key];
    e.pending = false;
    e.proof = std::move(proof);
  }
  published_.notify_all();
}

}  // namespace ccert::reachability
