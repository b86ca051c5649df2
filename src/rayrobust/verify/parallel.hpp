// Work on a fixed number of threads, written once for the campaign and the ULP maps.
#pragma once

#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace rayrobust::verify {

// The most threads a run may ask for: far above any machine's cores, low enough that
// the per-thread accumulators always fit in memory.
inline constexpr unsigned max_threads = 1024;

// Runs work(t) for t = 0 .. n-1, thread 0 on the calling thread, and returns when all
// have finished. The first exception any of them throws is rethrown here, after
// stop() has asked the others to finish early and they have been joined. A thread that
// cannot be started (the system's limit, or memory) is such a failure too, reported as
// "cannot start thread k of n", never std::terminate on a joinable thread.
template <class Work, class Stop>
void run_on_threads(unsigned n, Work&& work, Stop&& stop) {
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto guarded = [&](unsigned t) {
    try {
      work(t);
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop();
    }
  };
  std::vector<std::thread> pool;
  try {
    pool.reserve(n > 0 ? n - 1 : 0);
    for (unsigned t = 1; t < n; ++t) pool.emplace_back(guarded, t);
  } catch (const std::exception& e) {
    std::lock_guard lock(failure_mutex);
    if (!failure)
      failure = std::make_exception_ptr(
          std::runtime_error("cannot start thread " + std::to_string(pool.size() + 1) + " of " +
                             std::to_string(n) + " (" + e.what() + "): use fewer --threads"));
    stop();
  }
  if (!failure) guarded(0);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace rayrobust::verify
