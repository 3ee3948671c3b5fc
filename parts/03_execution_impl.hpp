// --------------------------------------------------------------------------------------------
// 3. Execution, definitions
// --------------------------------------------------------------------------------------------
// parts/03_execution_impl.hpp; the declarations: parts/03_execution.hpp

namespace detail {

// The workers a call runs on: execution.threads (0: one per hardware thread), never more than
// there are items; one without threads (BILATERAL_MAP_NO_THREADS).
inline unsigned worker_count(const Execution& options, std::size_t items) {
#ifdef BILATERAL_MAP_NO_THREADS
  (void)options;
  (void)items;
  return 1;
#else
  const unsigned threads =
      options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  return static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(items, 1)));
#endif
}

// The first exception any worker throws, kept until every worker has joined and then
// rethrown on the caller's thread; the others stop at their next item. Without exceptions
// there is nothing to catch.
class FirstException {
 public:
  template <class Body>
  void run(std::atomic<bool>& stop, Body&& body) {
#if BILATERAL_MAP_EXCEPTIONS
    try {
      body();
    } catch (...) {
      if (!claimed_.exchange(true)) error_ = std::current_exception();
      stop.store(true);
    }
#else
    (void)stop;
    body();
#endif
  }
  void rethrow() const {
#if BILATERAL_MAP_EXCEPTIONS
    if (error_) std::rethrow_exception(error_);
#endif
  }

 private:
#if BILATERAL_MAP_EXCEPTIONS
  std::atomic<bool> claimed_{false};
  std::exception_ptr error_;
#endif
};

// Runs `work(worker, item)` for items 0..count-1 on `threads` workers (the caller's thread
// is worker 0). Items are handed out one at a time; each item's result depends only on the
// item, so the split never changes a bit. Progress is reported from the caller's thread.
template <class Work>
Status parallel_for(std::size_t count, const Execution& options, Work&& work) {
  const unsigned threads = worker_count(options, count);
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false}, cancel{false};
  FirstException error;
  auto worker = [&](unsigned w) {
    error.run(stop, [&] {
      for (std::size_t item; !stop.load(std::memory_order_relaxed) &&
                             (item = next.fetch_add(1, std::memory_order_relaxed)) < count;) {
        work(w, item);
        done.fetch_add(1, std::memory_order_release);
        if (w == 0 && options.progress &&
            !options.progress(done.load(std::memory_order_acquire), count)) {
          cancel.store(true);
          stop.store(true);
        }
      }
    });
  };
#ifdef BILATERAL_MAP_NO_THREADS
  (void)threads;
  worker(0);
#else
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  // A thread that cannot start (std::system_error) stops the others like a throwing item.
  error.run(stop, [&] {
    for (unsigned w = 1; w < threads; ++w) pool.emplace_back(worker, w);
  });
  worker(0);
  for (auto& t : pool) t.join();
#endif
  error.rethrow();
  if (cancel.load()) return cancelled();
  if (options.progress && !options.progress(count, count)) return cancelled();
  return {};
}

// Progress of one phase of a longer job, on the job's scale: the phase's own (done, count)
// becomes begin + (end - begin) * done / count, out of `total`. Phases that follow one another
// over [0, total) report a count that never decreases.
inline Execution phase_of(const Execution& execution, std::size_t begin, std::size_t end,
                          std::size_t total) {
  Execution out;
  out.threads = execution.threads;
  if (execution.progress) {
    out.progress = [&execution, begin, end, total](std::size_t done, std::size_t count) {
      const double share =
          count > 0 ? static_cast<double>(std::min(done, count)) / static_cast<double>(count) : 1.0;
      return execution.progress(
          begin + static_cast<std::size_t>(share * static_cast<double>(end - begin)), total);
    };
  }
  return out;
}

// The same execution without progress: for a step too short to report on its own.
inline Execution quiet(const Execution& execution) {
  Execution out;
  out.threads = execution.threads;
  return out;
}

}  // namespace detail
