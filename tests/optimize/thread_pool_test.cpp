// The worker pool: bounded size, and a thread that cannot start is an error
// message, never std::terminate.
#include "optimize/thread_pool.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace stepsynth::optimize {
namespace {

TEST(ThreadPool, RunsEveryIndexOnce) {
  ThreadPool pool(3);
  std::atomic<int> sum{0};
  pool.ParallelFor(100, [&](int i) { sum += i; });
  EXPECT_EQ(sum.load(), 4950);
}

TEST(ThreadPool, WorkerCountOutsideTheBoundIsRejected) {
  EXPECT_THROW(ThreadPool(-1), std::invalid_argument);
  EXPECT_THROW(ThreadPool(ThreadPool::kMaxWorkers + 1), std::invalid_argument);
  EXPECT_THROW(ThreadPool(100000), std::invalid_argument);
  EXPECT_LE(ThreadPool::HardwareThreads(), ThreadPool::kMaxWorkers);
}

#if defined(__SANITIZE_ADDRESS__)
#define STEPSYNTH_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define STEPSYNTH_UNDER_ASAN 1
#endif
#endif

TEST(ThreadPool, FailedThreadStartIsAnExceptionNotTerminate) {
#ifdef STEPSYNTH_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: RLIMIT_AS cannot apply";
#else
  // In a child: an address-space limit that leaves room for a few 8 MiB
  // thread stacks only, then ask for the most workers allowed.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    rlimit as{};
    ::getrlimit(RLIMIT_AS, &as);
    as.rlim_cur = 512ull << 20;  // far below 256 stacks of 8 MiB plus the program
    if (::setrlimit(RLIMIT_AS, &as) != 0) ::_exit(3);
    try {
      ThreadPool pool(ThreadPool::kMaxWorkers);
      ::_exit(4);  // every thread started: the limit did not bite
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      ::_exit(what.find("--threads") != std::string::npos ? 0 : 5);
    } catch (...) {
      ::_exit(6);
    }
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << WTERMSIG(status)
                                 << " (std::terminate aborts with SIGABRT)";
  if (WEXITSTATUS(status) == 4) GTEST_SKIP() << "the address-space limit did not stop a thread";
  EXPECT_EQ(WEXITSTATUS(status), 0);
#endif
}

}  // namespace
}  // namespace stepsynth::optimize
