#pragma once
// A fixed set of worker threads that run one job together and wait for each other: the
// controller's pass over its robots with --threads K (controller_core.hpp). The caller is
// worker 0, so K threads are K − 1 of these plus the caller. No allocation per job.
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace nadc::controller {

class WorkerPool {
 public:
  /// `threads` ≥ 1 workers in all (the caller included).
  explicit WorkerPool(unsigned threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  unsigned size() const { return size_; }
  /// Runs job(w) for every worker w = 0 … size() − 1 at once (w = 0 on this thread) and returns
  /// when all are done; rethrows the first exception a worker threw.
  template <typename Job>
  void run(const Job& job) {
    runErased(&job, [](const void* j, unsigned w) { (*static_cast<const Job*>(j))(w); });
  }

 private:
  using Trampoline = void (*)(const void*, unsigned);
  void runErased(const void* job, Trampoline call);
  void workerLoop(unsigned worker);

  unsigned size_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t generation_{0};  ///< jobs started
  unsigned running_{0};          ///< background workers still in the current job
  bool stopping_{false};
  const void* job_{nullptr};
  Trampoline call_{nullptr};
  std::exception_ptr failure_;
  std::vector<std::jthread> threads_;
};

}  // namespace nadc::controller
