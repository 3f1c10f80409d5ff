#include "thread_pool.h"

namespace dynapack {

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { Work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

bool ThreadPool::TakeTask(size_t* index) {
  if (!task_ || next_ >= count_) return false;
  *index = next_++;
  ++running_;
  return true;
}

void ThreadPool::Work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    size_t index;
    if (TakeTask(&index)) {
      const std::function<void(size_t)>* task = task_;
      lock.unlock();
      (*task)(index);
      lock.lock();
      if (--running_ == 0 && next_ >= count_) done_.notify_all();
      continue;
    }
    if (stopping_) return;
    wake_.wait(lock);
  }
}

void ThreadPool::Run(size_t count, const std::function<void(size_t)>& task) {
  if (workers_.empty() || count <= 1) {
    for (size_t i = 0; i < count; ++i) task(i);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  task_ = &task;
  next_ = 0;
  count_ = count;
  ++batch_;
  wake_.notify_all();
  // The caller works too.
  size_t index;
  while (TakeTask(&index)) {
    lock.unlock();
    task(index);
    lock.lock();
    --running_;
  }
  done_.wait(lock, [this] { return running_ == 0 && next_ >= count_; });
  task_ = nullptr;
}

}  // namespace dynapack
