// ============================================================================================
// 3. Execution: worker threads and progress
// ============================================================================================
// parts/03_execution.hpp; the definitions: parts/03_execution_impl.hpp
//
// How a call runs: on how many threads, and whom it tells how far it is. Every function that
// computes fields, maps, matches, rankings or dense maps takes `const Execution& execution =
// {}` as its last argument, and the one call match() takes it in MatchOptions::execution (the
// options of every stage in one struct). Work is split by item (a source, a row, a pair of
// points), never by reduction, so results are bit-identical for every thread count; worker
// threads live only inside a call, and callbacks run on the caller's thread.
struct Execution {
  // Worker threads (0: one per hardware thread; BILATERAL_MAP_NO_THREADS: always the caller's).
  unsigned threads = 1;
  // Called from the calling thread with (done, total): `total` is the same in every call of
  // one function call, `done` never decreases, and the last call has done == total. Returning
  // false cancels the work, which then returns Error::cancelled. What it throws (or the work
  // throws in a worker, std::bad_alloc say) stops every worker, and once they have joined, the
  // call rethrows it.
  std::function<bool(std::size_t done, std::size_t total)> progress;
};
