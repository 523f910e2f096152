// A fixed set of worker threads for evaluating independent points (the
// stencil of a finite-difference gradient) in parallel.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <queue>
#include <thread>
#include <vector>

namespace stepsynth::optimize {

class ThreadPool {
 public:
  /// The most workers a pool starts (the bound of --threads / solver.threads).
  static constexpr int kMaxWorkers = 256;

  /// workers = 0: no threads, ParallelFor runs everything on the caller.
  /// Throws std::invalid_argument for workers outside [0, kMaxWorkers], and
  /// std::runtime_error (after joining the ones started) if a thread cannot
  /// be started, e.g. under a low memory or process limit.
  explicit ThreadPool(int workers);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int workers() const { return static_cast<int>(threads_.size()); }

  /// Runs fn(i) for every i in [0, n) on the workers and on the calling
  /// thread, and returns when all are done. Safe to call from several
  /// threads at once and from inside fn (the caller always takes part, so
  /// it cannot deadlock). The first exception thrown by fn is rethrown here.
  void ParallelFor(int n, const std::function<void(int)>& fn);

  /// std::thread::hardware_concurrency(), clamped to [1, kMaxWorkers].
  static int HardwareThreads();

 private:
  void Submit(std::function<void()> task);
  void StopAndJoin();
  void WorkerLoop();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::queue<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace stepsynth::optimize
