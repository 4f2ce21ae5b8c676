#pragma once
// A fixed set of worker threads for VectorEnv: run(tasks, f) calls f(0..tasks-1), spread over
// the workers and the calling thread, and returns when all are done; the first exception a
// task threw is rethrown. No Python object is touched inside (the GIL is released around it).
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace marblebot::python {

class WorkerPool {
 public:
  /// threads >= 1 in all, the caller included (threads - 1 workers are started).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void run(std::size_t tasks, const std::function<void(std::size_t)>& task);
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void work();
  void drain();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::size_t tasks_ = 0, next_ = 0, done_ = 0;
  std::size_t generation_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
};

}  // namespace marblebot::python
