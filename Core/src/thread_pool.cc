#include "thread_pool.h"

#include <algorithm>

namespace dynapack {
namespace {

// Calls done() until it is true or kSpin has passed; true when it was.
template <typename Done>
bool SpinUntil(const Done& done) {
  const auto until = std::chrono::steady_clock::now() + ThreadPool::kSpin;
  for (unsigned i = 1;; ++i) {
    if (done()) return true;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
    if (i % 64 == 0 && std::chrono::steady_clock::now() > until) return false;
  }
}

}  // namespace

ThreadPool::ThreadPool(unsigned threads, size_t tasks) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<size_t>(threads, std::max<size_t>(1, tasks)));
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { Work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    stopping_flag_.store(true, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

bool ThreadPool::TakeTask(size_t* index) {
  if (!task_ || next_ >= count_) return false;
  *index = next_++;
  return true;
}

// A task is done: the last one of the batch wakes the caller if it sleeps
// (under the lock, so that the wake cannot come between its check and its
// wait).
void ThreadPool::Finish() {
  if (unfinished_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_.notify_all();
  }
}

void ThreadPool::RunTask(const std::function<void(size_t)>& task, size_t index) {
  try {
    task(index);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
  Finish();
}

void ThreadPool::Work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    size_t index;
    if (TakeTask(&index)) {
      const std::function<void(size_t)>* task = task_;
      lock.unlock();
      RunTask(*task, index);
      lock.lock();
      continue;
    }
    if (stopping_) return;
    const uint64_t seen = batch_.load(std::memory_order_relaxed);
    lock.unlock();
    const bool woken = SpinUntil([&] {
      return batch_.load(std::memory_order_acquire) != seen || stopping_flag_.load(std::memory_order_acquire);
    });
    lock.lock();
    if (woken || (task_ && next_ < count_) || stopping_) continue;
    ++sleeping_;
    wake_.wait(lock);
    --sleeping_;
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
  unfinished_.store(count, std::memory_order_relaxed);
  batch_.fetch_add(1, std::memory_order_release);
  if (sleeping_) wake_.notify_all();
  // The caller works too.
  size_t index;
  while (TakeTask(&index)) {
    lock.unlock();
    RunTask(task, index);
    lock.lock();
  }
  lock.unlock();
  if (!SpinUntil([&] { return unfinished_.load(std::memory_order_acquire) == 0; })) {
    lock.lock();
    done_.wait(lock, [this] { return unfinished_.load(std::memory_order_acquire) == 0; });
    lock.unlock();
  }
  lock.lock();
  task_ = nullptr;
  if (error_) {
    std::exception_ptr error = error_;
    error_ = nullptr;
    lock.unlock();
    std::rethrow_exception(error);
  }
}

void RunFrameParts(std::unique_ptr<ThreadPool>* pool, unsigned threads, size_t most, size_t values, size_t count,
                   const std::function<void(size_t)>& task) {
  if (count > 1 && values >= kValuesWorthThreads) {
    if (!*pool) pool->reset(new ThreadPool(threads, most));
    (*pool)->Run(count, task);
    return;
  }
  for (size_t i = 0; i < count; ++i) task(i);
}

}  // namespace dynapack
