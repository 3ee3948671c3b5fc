// ============================================================================================
// 3. Execution: worker threads and progress
// ============================================================================================
// parts/03_execution.hpp; the definitions: parts/03_execution_impl.hpp
//
// The functions that do much work take these options. Work is split by item (a source, a row,
// a pair of points), never by reduction, so results are bit-identical for every thread count;
// worker threads live only inside a call, and callbacks run on the caller's thread.

struct BatchOptions {
  // Worker threads for the batch functions (0: one per hardware thread). Results are
  // bit-identical for every count: work is split by source or by row, never by reduction.
  unsigned threads = 1;
  // Called from the calling thread with (done, total); returning false cancels the work,
  // which then returns Error::cancelled. What it throws (or the work throws in a worker,
  // std::bad_alloc say) stops every worker, and once they have joined, the call rethrows it.
  std::function<bool(std::size_t done, std::size_t total)> progress;
};
