// The worker queue of the experiment harness (internal): the runs of an experiment and the cells of
// the approximation study are independent tasks numbered 0 … n−1, run on a few threads.
//
//   run_indexed_tasks(n, threads, [&](std::size_t i) { results[i] = compute(i); });
//
// Each thread claims the next unclaimed index until none is left, so the tasks start in index order
// and every index runs exactly once. A task stores its result at its own index (and takes a lock of
// its own for anything shared, such as a progress counter): the thread count then changes the wall
// time and nothing else. When a task throws, no further task starts, the running ones finish, and
// the exception of the lowest failing index is rethrown — the same one for any thread count as long
// as a single task fails.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace ctopt::spacecraft::detail {

/// Runs task(i) for i = 0 … n − 1 on min(threads, n) threads (the calling thread alone if that is
/// ≤ 1) and rethrows the exception of the lowest failing index after every thread has stopped.
template <class Task>
void run_indexed_tasks(std::size_t n, int threads, const Task& task) {
  std::vector<std::exception_ptr> errors(n);  // errors[i] is written only by the thread running task i
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  const auto work = [&] {
    while (!stop.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  const std::size_t num_threads = std::min(static_cast<std::size_t>(std::max(threads, 1)), n);
  if (num_threads <= 1) {
    work();
  } else {
    std::vector<std::jthread> workers;  // joined on destruction, also if starting one throws
    workers.reserve(num_threads);
    for (std::size_t t = 0; t < num_threads; ++t) workers.emplace_back(work);
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace ctopt::spacecraft::detail
