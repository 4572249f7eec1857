// Progress on stderr for long runs.
#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

namespace aspomdp {

// Progress on stderr: a bar with rate and ETA on a terminal, a plain line every ~10 %
// otherwise (logs stay readable).
class Progress {
 public:
  Progress(size_t total, bool enabled, std::string label)
      : total_(total),
        enabled_(enabled),
        label_(std::move(label)),
        tty_(::isatty(2) != 0),
        start_(std::chrono::steady_clock::now()) {
    if (enabled_) thread_ = std::thread([this] { loop(); });
  }
  ~Progress() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (enabled_) print(true);
  }
  void add(size_t n) { done_.fetch_add(n, std::memory_order_relaxed); }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(tty_ ? 200 : 1000),
                           [this] { return stop_; })) {
      print(false);
    }
  }
  void print(bool final) {
    const size_t done = done_.load();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = seconds > 0 ? done / seconds : 0;
    // No estimate before the first trial is done: "ETA 0s" there would say the opposite.
    char eta[32] = "ETA --";
    if (done > 0 && rate > 0)
      std::snprintf(eta, sizeof eta, "ETA %.0fs", static_cast<double>(total_ - done) / rate);
    const int percent = total_ ? static_cast<int>(100.0 * done / total_) : 100;
    if (tty_) {
      const int width = 30, filled = width * percent / 100;
      std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %zu/%zu trials %.0f/s %-10s%s", label_.c_str(),
                   filled, "##############################", width - filled, "", percent, done,
                   total_, rate, eta, final ? "\n" : "");
    } else if (final || percent >= last_percent_ + 10) {
      last_percent_ = percent;
      std::fprintf(stderr, "%s: %d%% (%zu/%zu trials, %.0f/s, %s)\n", label_.c_str(), percent, done,
                   total_, rate, eta);
    }
    std::fflush(stderr);
  }
  size_t total_;
  bool enabled_;
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<size_t> done_{0};
  int last_percent_ = -10;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace aspomdp
