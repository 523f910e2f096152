#include "optimize/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace stepsynth::optimize {

ThreadPool::ThreadPool(int workers) {
  if (workers < 0 || workers > kMaxWorkers) {
    throw std::invalid_argument(fmt::format(
        "thread pool: {} worker threads requested; allowed 0 to {}", workers, kMaxWorkers));
  }
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i) {
    try {
      threads_.emplace_back([this] { WorkerLoop(); });
    } catch (const std::system_error& e) {
      // The destructor does not run for a half-built object, and a joinable
      // std::thread destroyed unjoined calls std::terminate: stop and join
      // the workers that did start, then report.
      StopAndJoin();
      throw std::runtime_error(fmt::format(
          "cannot start worker thread {} of {} ({}); use fewer threads (--threads, "
          "solver.threads)",
          i + 1, workers, e.what()));
    }
  }
}

ThreadPool::~ThreadPool() { StopAndJoin(); }

void ThreadPool::StopAndJoin() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

int ThreadPool::HardwareThreads() {
  return std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, kMaxWorkers);
}

void ThreadPool::Submit(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    tasks_.push(std::move(task));
  }
  wake_.notify_one();
}

void ThreadPool::WorkerLoop() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;  // stopping and drained
      task = std::move(tasks_.front());
      tasks_.pop();
    }
    task();
  }
}

namespace {

// Shared by the caller and the helpers; a helper that starts after the loop
// is over finds next >= n and never touches fn (which may be gone by then).
struct LoopState {
  int n = 0;
  const std::function<void(int)>* fn = nullptr;
  std::atomic<int> next{0};
  std::mutex mutex;
  std::condition_variable finished;
  int done = 0;
  std::exception_ptr error;

  void Drain() {
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      std::exception_ptr e;
      try {
        (*fn)(i);
      } catch (...) {
        e = std::current_exception();
      }
      std::lock_guard lock(mutex);
      if (e && !error) error = e;
      if (++done == n) finished.notify_all();
    }
  }
};

}  // namespace

void ThreadPool::ParallelFor(int n, const std::function<void(int)>& fn) {
  if (n <= 0) return;
  if (threads_.empty() || n == 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  auto state = std::make_shared<LoopState>();
  state->n = n;
  state->fn = &fn;
  const int helpers = std::min(workers(), n - 1);
  for (int h = 0; h < helpers; ++h) Submit([state] { state->Drain(); });
  state->Drain();
  std::unique_lock lock(state->mutex);
  state->finished.wait(lock, [&] { return state->done == n; });
  if (state->error) std::rethrow_exception(state->error);
}

}  // namespace stepsynth::optimize
