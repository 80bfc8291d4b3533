#include "worker_pool.hpp"

#include <algorithm>

namespace nadc::controller {

WorkerPool::WorkerPool(unsigned threads) : size_(std::max(1u, threads)) {
  for (unsigned w = 1; w < size_; ++w) threads_.emplace_back([this, w] { workerLoop(w); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  threads_.clear();  // joins
}

void WorkerPool::runErased(const void* job, Trampoline call) {
  {
    std::lock_guard lock(mutex_);
    job_ = job;
    call_ = call;
    failure_ = nullptr;
    running_ = size_ - 1;
    ++generation_;
  }
  start_.notify_all();
  std::exception_ptr mine;
  try {
    call(job, 0);
  } catch (...) {
    mine = std::current_exception();
  }
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return running_ == 0; });
  if (mine) std::rethrow_exception(mine);
  if (failure_) std::rethrow_exception(failure_);
}

void WorkerPool::workerLoop(unsigned worker) {
  std::uint64_t seen = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    const void* job = job_;
    const Trampoline call = call_;
    lock.unlock();
    std::exception_ptr failure;
    try {
      call(job, worker);
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    if (failure && !failure_) failure_ = failure;
    if (--running_ == 0) done_.notify_one();
  }
}

}  // namespace nadc::controller
