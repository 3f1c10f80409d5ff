// A fixed set of worker threads that run a batch of independent tasks (the
// pieces of a frame, or the parts of one: its positions and each array) and
// wait for all of them.
//
// Batches come often (one per frame) and are short (a millisecond or less),
// so waking a sleeping thread, which takes tens of microseconds on a busy
// machine, would cost a good share of what running on two threads saves.
// A thread that runs out of work therefore spins a little (kSpin) on an
// atomic before it sleeps: a worker catches the next frame's batch, the
// caller the end of this one.
#ifndef DYNAPACK_THREAD_POOL_H_
#define DYNAPACK_THREAD_POOL_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace dynapack {

// A frame of this many values or more (positions and arrays) codes and
// decodes its parts on threads; below it the handoff costs about what it
// saves.
constexpr size_t kValuesWorthThreads = size_t(1) << 15;

class ThreadPool {
 public:
  // `threads` runs at once, the caller's included (0: the machine's
  // cores), but no more than `tasks`, the most a batch will have.
  ThreadPool(unsigned threads, size_t tasks);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Runs task(0) .. task(count - 1), each once, and returns when all have.
  // Tasks start in index order (put the longest first). A task that throws
  // (an allocation that fails) does not end the program on a worker: the
  // batch runs to its end and Run rethrows the first exception caught, as
  // running the tasks in the caller would have thrown.
  void Run(size_t count, const std::function<void(size_t)>& task);
  unsigned threads() const { return unsigned(workers_.size()) + 1; }

  // How long a thread out of work spins before it sleeps.
  static constexpr std::chrono::microseconds kSpin{200};

 private:
  void Work();
  bool TakeTask(size_t* index);
  void Finish();
  void RunTask(const std::function<void(size_t)>& task, size_t index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // Under mutex_:
  const std::function<void(size_t)>* task_ = nullptr;
  size_t next_ = 0, count_ = 0;
  size_t sleeping_ = 0;  // workers waiting on wake_
  std::exception_ptr error_;  // the batch's first exception
  bool stopping_ = false;
  // Also read while spinning:
  std::atomic<uint64_t> batch_{0};       // bumped by each Run
  std::atomic<size_t> unfinished_{0};    // the batch's tasks not done yet
  std::atomic<bool> stopping_flag_{false};
};

// Runs task(0) .. task(count - 1), the parts of one frame that holds
// `values` values: at once on *pool when the frame is worth it (the pool
// made then, `threads` threads for at most `most` tasks), else in order on
// the caller.
void RunFrameParts(std::unique_ptr<ThreadPool>* pool, unsigned threads, size_t most, size_t values, size_t count,
                   const std::function<void(size_t)>& task);

}  // namespace dynapack

#endif  // DYNAPACK_THREAD_POOL_H_
