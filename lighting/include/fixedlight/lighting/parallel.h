// Work over threads: a large range split into contiguous parts, one per core. Each part runs
// under the caller's floating-point setting (or with flush-to-zero on, when asked: the float
// mode's setting is per thread), and each element is computed alone, so the result never depends
// on the thread count. Used by the fast lighting kernel and the raster stages.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

#include "fixedlight/lighting/fp_env.h"

namespace fl {

// Calls fn(begin, end) over [0, n): on the calling thread alone below 2 * min_per_thread.
// `denormals_are_zero`: the parts run with flush-to-zero on; otherwise with the caller's setting.
// `max_threads` caps the parts (0: one per core).
template <class F>
void parallel_for(std::size_t n, std::size_t min_per_thread, bool denormals_are_zero, F&& fn,
                  unsigned max_threads = 0) {
  const std::size_t most = min_per_thread ? n / min_per_thread : 1;
  if (most < 2) {
    const DenormalsAreZero env(denormals_are_zero);
    fn(std::size_t(0), n);
    return;
  }
  static const unsigned cores = std::max(1u, std::thread::hardware_concurrency());  // a system call: once
  const std::size_t parts = std::min<std::size_t>(max_threads ? max_threads : cores, most);
  if (parts < 2) {
    const DenormalsAreZero env(denormals_are_zero);
    fn(std::size_t(0), n);
    return;
  }
  const std::size_t per = (n + parts - 1) / parts;
#ifdef FL_HAVE_MXCSR
  const unsigned caller_csr = _mm_getcsr();
#endif
  auto run = [&](std::size_t begin, std::size_t end) {
#ifdef FL_HAVE_MXCSR
    const unsigned saved = _mm_getcsr();
    _mm_setcsr(caller_csr);
#endif
    {
      const DenormalsAreZero env(denormals_are_zero);
      fn(begin, end);
    }
#ifdef FL_HAVE_MXCSR
    _mm_setcsr(saved);
#endif
  };
  std::vector<std::thread> pool;
  for (std::size_t p = 1; p < parts; ++p) {
    const std::size_t begin = std::min(n, p * per), end = std::min(n, begin + per);
    if (begin < end) pool.emplace_back(run, begin, end);
  }
  run(0, std::min(n, per));
  for (std::thread& t : pool) t.join();
}

}  // namespace fl
