// Internal: a small fixed-size thread pool for parallel loops over fixed chunks.
//
// parallel_for(n, f) calls f(chunk, thread) for every chunk in [0, n) exactly once, spread over
// the pool's threads (the calling thread takes part, thread ids are 0 … num_threads − 1), and
// returns when all chunks are done. Chunks are handed out dynamically, so callers must make each
// chunk write only its own output; the results are then independent of the thread count. The
// first exception thrown by f is rethrown in the caller after all chunks finished.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace ctopt::detail {

class ThreadPool {
 public:
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return num_threads_; }

  template <class F>
  void parallel_for(int num_chunks, F&& f) {
    auto trampoline = [](void* ctx, int chunk, int thread) { (*static_cast<F*>(ctx))(chunk, thread); };
    run(num_chunks, &f, trampoline);
  }

 private:
  using Task = void (*)(void*, int, int);
  void run(int num_chunks, void* ctx, Task task);
  void work(int thread);
  void worker_loop(int thread);

  int num_threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  long long generation_ = 0;
  int running_ = 0;
  bool stop_ = false;
  void* ctx_ = nullptr;
  Task task_ = nullptr;
  int num_chunks_ = 0;
  std::atomic<int> next_chunk_{0};
  std::exception_ptr error_;
};

}  // namespace ctopt::detail
