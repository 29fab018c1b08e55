// Runs independent tasks (the joints of a case) on every core. Standard library only.
#pragma once

#include <cstddef>
#include <functional>

namespace ccert::reachability {

/// Calls task(i) for i = 0 … count − 1 on up to hardware_concurrency threads (the calling
/// thread is one of them), each index exactly once, and returns when all are done. When a
/// task throws, no further index is started and the first exception is rethrown here, on the
/// calling thread, after every thread has joined.
void ParallelFor(size_t count, const std::function<void(size_t)>& task);

}  // namespace ccert::reachability
