// SPDX-License-Identifier: BSD-3-Clause
/// @file worker.hpp
/// @brief One persistent helper thread that shares the chunks of a parallel loop with the
/// caller, so that a frame can use both cores without creating threads (or allocating)
/// per frame.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif

namespace abcm::perception::detail {

/// @brief A persistent second thread. run(f, n) calls f(part, c) for every chunk c in
/// [0, n), each exactly once: part 0 on the caller, part 1 on the helper, the chunks
/// handed out one at a time from a shared counter. So a helper that the operating system
/// runs late (a busy machine) takes fewer chunks instead of holding the caller up; one
/// that has not started when the caller has finished does not join at all.
/// Between jobs the helper spins for a short while (the passes of one frame follow each
/// other within microseconds), then sleeps. Not copyable; joins on destruction.
class WorkerPair {
 public:
  WorkerPair() : thread_([this] { loop(); }) {}
  WorkerPair(const WorkerPair&) = delete;
  WorkerPair& operator=(const WorkerPair&) = delete;
  ~WorkerPair() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true);
    }
    wake_.notify_one();
    thread_.join();
  }

  /// Calls `f(part, c)` for c in [0, chunks) on this thread (part 0) and the helper
  /// (part 1); returns when every chunk is done and the helper has left the job.
  template <class F>
  void run(F& f, int chunks) {
    task_ = &call<F>;
    arg_ = &f;
    chunks_ = chunks;
    next_.store(0, std::memory_order_relaxed);
    {
      std::lock_guard<std::mutex> lock(mutex_);  // no lost wake-up of a sleeping helper
      state_.store(kPosted, std::memory_order_release);
    }
    wake_.notify_one();
    for (int c = next_.fetch_add(1); c < chunks; c = next_.fetch_add(1))
      f(0, c);
    int expected = kPosted;
    if (state_.compare_exchange_strong(expected, kIdle)) return;  // the helper never joined
    // the helper is on its last chunk: spin, then give it the core if it was preempted
    for (int i = 0; state_.load(std::memory_order_acquire) != kLeft; ++i)
      if (i < 4096)
        pause();
      else
        std::this_thread::yield();
    state_.store(kIdle, std::memory_order_relaxed);
  }

 private:
  enum : int { kIdle = 0, kPosted = 1, kJoined = 2, kLeft = 3 };

  template <class F>
  static void call(void* f, int part, int chunk) {
    (*static_cast<F*>(f))(part, chunk);
  }
  static void pause() {
#if defined(__SSE2__) || defined(_M_X64)
    _mm_pause();
#else
    std::this_thread::yield();
#endif
  }

  // Waits for a posted job: spins up to ~200 us, then sleeps. False when stopping.
  bool wait_for_job() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
    for (int i = 0; state_.load(std::memory_order_acquire) != kPosted; ++i) {
      if (stop_.load()) return false;
      if ((i & 63) == 63 && std::chrono::steady_clock::now() > until) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return state_.load() == kPosted || stop_.load(); });
        return !stop_.load();
      }
      pause();
    }
    return true;
  }

  void loop() {
    for (;;) {
      if (!wait_for_job()) return;
      int expected = kPosted;
      if (!state_.compare_exchange_strong(expected, kJoined)) continue;  // caller finished
      for (int c = next_.fetch_add(1); c < chunks_; c = next_.fetch_add(1))
        task_(arg_, 1, c);
      state_.store(kLeft, std::memory_order_release);
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  void (*task_)(void*, int, int) = nullptr;
  void* arg_ = nullptr;
  int chunks_ = 0;
  std::atomic<int> next_{0}, state_{kIdle};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace abcm::perception::detail
