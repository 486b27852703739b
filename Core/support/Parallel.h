#pragma once
/// \file Parallel.h
/// The one place where the core touches a threading library. Loops run on
/// oneTBB when it is available and serially otherwise; the thread count is
/// chosen per call through an arena, so a filter's NumberOfThreads setting
/// never changes the process-wide pool.

#include "support/Progress.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <iterator>

#ifdef LEAVEN_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>
#elif defined(LEAVEN_PARALLEL_STD_THREADS)
// The ThreadSanitizer build's backend (LEAVEN_SANITIZE=thread): the same
// contract on plain std::threads, started and joined per loop, so the
// sanitizer sees every fork and join. With TBB, whose library it cannot
// instrument, it reports TBB's own task hand-offs as races.
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>
#endif

namespace leaven {

/// The number of threads a request of \p requested (0 = all) stands for:
/// never more than are available (TBB's default concurrency, which follows the
/// CPU affinity mask), as more only adds overhead to these compute-bound loops.
/// (validateOptions() warns about a request above it.)
inline int effectiveThreadCount(int requested) {
#ifdef LEAVEN_HAVE_TBB
  const int available = tbb::info::default_concurrency();
#elif defined(LEAVEN_PARALLEL_STD_THREADS)
  const int available = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#else
  const int available = 1;
#endif
  return requested <= 0 ? available : std::min(requested, available);
}

#if !defined(LEAVEN_HAVE_TBB) && defined(LEAVEN_PARALLEL_STD_THREADS)
namespace detail {
/// Threads of the innermost withThreads() (0: all); -1 inside a loop's body,
/// where nested loops run serially.
inline int& stdThreadsOfThisThread() {
  thread_local int threads = 0;
  return threads;
}
} // namespace detail
#endif

/// Runs \p f with at most \p threads worker threads (0 = all) for every
/// parallelFor() it calls.
template <class F> decltype(auto) withThreads(int threads, F&& f) {
#ifdef LEAVEN_HAVE_TBB
  tbb::task_arena arena(effectiveThreadCount(threads));
  return arena.execute(std::forward<F>(f));
#elif defined(LEAVEN_PARALLEL_STD_THREADS)
  struct Restore {
    int saved = detail::stdThreadsOfThisThread();
    ~Restore() { detail::stdThreadsOfThisThread() = saved; }
  } restore;
  if (restore.saved >= 0)
    detail::stdThreadsOfThisThread() = effectiveThreadCount(threads);
  return f();
#else
  (void)threads;
  return f();
#endif
}

/// Calls body(first, last) on disjoint sub-ranges covering [begin, end).
/// The partition is not fixed, so body must not depend on it.
template <class Body> void parallelFor(std::size_t begin, std::size_t end, const Body& body, std::size_t grain = 1) {
  if (begin >= end)
    return;
#ifdef LEAVEN_HAVE_TBB
  tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, std::max<std::size_t>(grain, 1)),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
#elif defined(LEAVEN_PARALLEL_STD_THREADS)
  // Chunks of at least grain items, about four per thread, dealt out in turn
  // (chunk c to thread c mod threads: every thread works, however short the
  // loop, so that the sanitizer sees their accesses side by side); the first
  // exception stops the loop and is rethrown here.
  int& mode = detail::stdThreadsOfThisThread();
  const std::size_t g = std::max<std::size_t>(grain, 1), n = end - begin;
  const int threads =
      mode < 0 ? 1 : static_cast<int>(std::min<std::size_t>(effectiveThreadCount(mode), (n + g - 1) / g));
  if (threads <= 1) {
    const int saved = mode;
    mode = -1;
    try {
      body(begin, end);
    } catch (...) {
      mode = saved;
      throw;
    }
    mode = saved;
    return;
  }
  const std::size_t chunk = std::max(g, n / (4 * static_cast<std::size_t>(threads)));
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&](int t) {
    detail::stdThreadsOfThisThread() = -1;
    try {
      const std::size_t stride = chunk * static_cast<std::size_t>(threads);
      for (std::size_t b = begin + chunk * static_cast<std::size_t>(t); b < end && !stop.load();
           b += std::min(stride, end - b))
        body(b, std::min(end, b + chunk));
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error)
        error = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t)
    workers.emplace_back(work, t);
  const int saved = mode;
  work(0);
  mode = saved;
  for (std::thread& w : workers)
    w.join();
  if (error)
    std::rethrow_exception(error);
#else
  (void)grain;
  body(begin, end);
#endif
}

/// Sorts [first, last) by \p less; the comparison must be a strict total
/// order on the values present (break ties with an index), so the result
/// is the same whatever the thread count.
template <class It, class Less> void parallelSort(It first, It last, const Less& less) {
#ifdef LEAVEN_HAVE_TBB
  tbb::parallel_sort(first, last, less);
#else
  std::sort(first, last, less);
#endif
}

/// parallelFor over [0, n) in chunks that take about \p seconds each (sized
/// from the speed of the chunks before), calling \p between(done) from the
/// calling thread after each chunk, with done the items finished so far. For
/// abort checks and progress reports: \p between may throw (Aborted), and
/// the loop then stops after the chunk in flight. So an abort is answered
/// within about \p seconds whatever the items cost. The chunks are not fixed,
/// so body must not depend on them (as for parallelFor).
template <class Body, class Between>
void parallelForChunked(std::size_t n, const Body& body, const Between& between, std::size_t grain = 1,
                        double seconds = 0.1) {
  using Clock = std::chrono::steady_clock;
  // At least a grain per thread, so that every chunk keeps all threads busy.
  const std::size_t smallest = std::max<std::size_t>(grain, 1) * static_cast<std::size_t>(effectiveThreadCount(0));
  std::size_t step = smallest;
  for (std::size_t b = 0; b < n;) {
    const std::size_t e = std::min(n, b + step);
    const auto t0 = Clock::now();
    parallelFor(b, e, body, grain);
    const double took = std::chrono::duration<double>(Clock::now() - t0).count();
    b = e;
    between(b);
    // Aim the next chunk at the target time, growing at most fourfold, and
    // at most 1/64 of the loop (the items' cost may change along it), but
    // never below a grain per thread.
    const double scale = took > 0.0 ? std::min(4.0, seconds / took) : 4.0;
    step = std::min(static_cast<std::size_t>(static_cast<double>(step) * scale), n / 64);
    step = std::max(step, smallest);
  }
}

/// parallelFor over [0, n) in chunks of about 0.1 s, reporting the fraction
/// done on \p progress (and so checking for an abort) between them, from the
/// calling thread.
template <class Body>
void parallelForWithProgress(std::size_t n, const Body& body, const Progress& progress, std::size_t grain = 1) {
  parallelForChunked(
      n, body, [&](std::size_t done) { progress.report(static_cast<double>(done) / static_cast<double>(n)); }, grain);
}

} // namespace leaven
