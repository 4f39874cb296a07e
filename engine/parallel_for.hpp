#pragma once
// A loop over [0, n) on `threads` OpenMP threads, or on the calling thread alone.
//
// Why not just `#pragma omp parallel for if (threads > 1)`: libgomp enters GOMP_parallel even
// when the if clause is false and builds a team for the one thread (a malloc and, from threads
// it did not start, futex traffic). The calibration runs its virtual tests on std::thread
// workers with one engine thread each, so every stage of every step paid that: a third of a
// test batch's time went to libgomp, malloc and the kernel. With threads <= 1 these helpers
// never touch OpenMP.

namespace bpmcal::engine {

// schedule(static): each thread a contiguous range, so any order-dependent result inside an
// item stays the same for every thread count.
template <class F>
inline void parallel_for(long n, int threads, F&& body) {
  if (threads <= 1) {
    for (long i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long i = 0; i < n; ++i) body(i);
}

// schedule(dynamic, 256): for items of very uneven cost (neighbour search in a dense corner).
template <class F>
inline void parallel_for_dynamic(long n, int threads, F&& body) {
  if (threads <= 1) {
    for (long i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
  for (long i = 0; i < n; ++i) body(i);
}

}  // namespace bpmcal::engine
