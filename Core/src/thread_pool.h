// A fixed set of worker threads that run a batch of independent tasks (one
// per piece) and wait for all of them: pieces code and decode at once.
#ifndef DYNAPACK_THREAD_POOL_H_
#define DYNAPACK_THREAD_POOL_H_

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dynapack {

class ThreadPool {
 public:
  // `threads` runs at once, the caller's included; 0: the machine's cores.
  explicit ThreadPool(unsigned threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Runs task(0) .. task(count - 1), each once, and returns when all have.
  // Tasks must not throw.
  void Run(size_t count, const std::function<void(size_t)>& task);
  unsigned threads() const { return unsigned(workers_.size()) + 1; }

 private:
  void Work();
  bool TakeTask(size_t* index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(size_t)>* task_ = nullptr;
  size_t next_ = 0, count_ = 0, running_ = 0;
  uint64_t batch_ = 0;
  bool stopping_ = false;
};

}  // namespace dynapack

#endif  // DYNAPACK_THREAD_POOL_H_
