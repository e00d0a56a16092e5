// SPDX-License-Identifier: BSD-3-Clause
/// @file worker.hpp
/// @brief One persistent helper thread that runs half of a parallel loop, so that a
/// frame can use both cores without creating threads (or allocating) per frame.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace abcm::perception::detail {

/// @brief A persistent second thread: run(f) calls f(1) on the helper and f(0) on the
/// caller, and returns when both are done. Not copyable; joins on destruction.
class WorkerPair {
 public:
  WorkerPair() : thread_([this] { loop(); }) {}
  WorkerPair(const WorkerPair&) = delete;
  WorkerPair& operator=(const WorkerPair&) = delete;
  ~WorkerPair() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      ++generation_;
    }
    wake_.notify_one();
    thread_.join();
  }

  /// Runs `f(0)` here and `f(1)` on the helper thread; returns when both finished.
  template <class F>
  void run(F& f) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      task_ = &call<F>;
      arg_ = &f;
      busy_ = true;
      ++generation_;
    }
    wake_.notify_one();
    f(0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return !busy_; });
  }

 private:
  template <class F>
  static void call(void* f, int part) {
    (*static_cast<F*>(f))(part);
  }
  void loop() {
    unsigned long seen = 0;
    for (;;) {
      void (*task)(void*, int) = nullptr;
      void* arg = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return generation_ != seen; });
        seen = generation_;
        if (stop_) return;
        task = task_;
        arg = arg_;
      }
      task(arg, 1);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        busy_ = false;
      }
      done_.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  void (*task_)(void*, int) = nullptr;
  void* arg_ = nullptr;
  unsigned long generation_ = 0;
  bool busy_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace abcm::perception::detail
