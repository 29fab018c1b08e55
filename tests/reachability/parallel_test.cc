// ParallelFor runs every index exactly once and rethrows a task's exception on the caller.
#include "reachability/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace ccert::reachability {
namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnce) {
  for (size_t count : {0u, 1u, 7u, 1000u}) {
    std::vector<std::atomic<int>> runs(count);
    ParallelFor(count, [&](size_t i) { ++runs[i]; });
    for (size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << i << " of " << count;
  }
}

TEST(ParallelFor, RethrowsTheFirstExceptionAfterEveryThreadJoined) {
  std::atomic<int> finished{0};
  EXPECT_THROW(ParallelFor(8,
                           [&](size_t i) {
                             if (i == 0) throw std::runtime_error("task 0");
                             std::this_thread::sleep_for(std::chrono::milliseconds(20));
                             ++finished;
                           }),
               std::runtime_error);
  // Every thread has joined: no task still runs after the call returned.
  const int at_return = finished.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_EQ(finished.load(), at_return);
  EXPECT_LT(at_return, 8);
}

}  // namespace
}  // namespace ccert::reachability
