#pragma once
// The commands' --jobs: body(i) for every i in [0, n) on a few threads, each taking the next index when it is
// free, so that runs of unequal cost share the cores (the sweep and the limit-cycle table). Written here rather
// than taken from oneTBB: a loop of this size did not need its shared library, which cost every start of the tool
// a few milliseconds (bench/README.md, session 12).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace wheelset::cli {

/// The threads for --jobs N: N, or one per core for N <= 0.
inline unsigned job_threads(int jobs) {
  return jobs > 0 ? static_cast<unsigned>(jobs) : std::max(1u, std::thread::hardware_concurrency());
}

/// Calls body(i) for i = 0 .. n-1 on min(threads, n) threads (on the calling one when that is one). The first
/// exception a call throws ends the loop (the calls begun finish, no new one begins) and is rethrown; so is a
/// failure to start a thread, after the threads started have ended.
template <class Body>
void parallel_for(std::size_t n, unsigned threads, Body&& body) {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto fail = [&] {
    const std::lock_guard lock(mutex);
    if (!error) error = std::current_exception();
    next = n;
  };
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) {
      try {
        body(i);
      } catch (...) {
        fail();
      }
    }
  };
  const std::size_t count = std::min<std::size_t>(threads, n);
  if (count <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(count);
    try {
      for (std::size_t k = 0; k < count; ++k) pool.emplace_back(worker);
    } catch (...) {  // std::system_error: the threads started finish what they took
      fail();
    }
    for (std::thread& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace wheelset::cli
