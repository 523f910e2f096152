#include "core/sim/batch_simulator.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "core/sim/hybrid_simulator.hpp"

namespace stepsynth {

std::vector<Result> SimulateBatch(const std::vector<Scenario>& scenarios, const BatchOptions& options) {
  if (options.threads < 0)
    throw std::invalid_argument(fmt::format("batch threads = {}: must be >= 0 (0 = all cores)", options.threads));
  std::vector<Result> results(scenarios.size());
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(scenarios.size())));
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::string first_error;
  size_t first_index = scenarios.size();
  std::exception_ptr other;
  // Work stealing by index: runs differ in length (a stall ends early), so a
  // static split would leave a thread idle.
  auto work = [&]() {
    for (size_t i = next++; i < scenarios.size() && !failed; i = next++) {
      try {
        results[i] = Simulate(scenarios[i]);
      } catch (const std::invalid_argument& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < first_index) first_index = i, first_error = e.what();
        failed = true;
      } catch (...) {  // e.g. std::bad_alloc: rethrown as it is, after the join
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!other) other = std::current_exception();
        failed = true;
      }
    }
  };
  if (threads == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int k = 0; k < threads; ++k) pool.emplace_back(work);
    for (std::thread& th : pool) th.join();
  }
  if (other) std::rethrow_exception(other);
  if (failed)
    throw std::invalid_argument(fmt::format("scenario {} of the batch: {}", first_index, first_error));
  return results;
}

}  // namespace stepsynth
