#include "core/kb/clingo_watch.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "core/base/stop.hpp"

namespace aspomdp::asp {

struct Watch::Entry {
  const Budget* budget = nullptr;
  std::function<void()> interrupt;  // empty: a grounding
  std::chrono::steady_clock::time_point start;
  double start_megabytes = 0;
  std::atomic<int> interrupted_by{0};
};

namespace {

void default_exit(int status, const std::string& message) {
  const std::string line = "aspomdp: " + message + "\n";
  // write(2), not stdio: another thread may hold stderr's lock.
  for (size_t done = 0; done < line.size();) {
    const ssize_t n = ::write(2, line.data() + done, line.size() - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  std::_Exit(status);
}

std::atomic<BudgetExit> budget_exit{&default_exit};

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g s", seconds);
  return text;
}

// One thread for every watch of the process: groundings are few (one a knowledge base), solves
// many and short, so a watch costs a lock and a list entry, not a thread.
class Monitor {
 public:
  static Monitor& instance() {
    static Monitor* monitor = new Monitor;  // never destroyed: its thread outlives main
    return *monitor;
  }
  void add(Watch::Entry* entry) {
    const std::lock_guard<std::mutex> lock(mutex_);
    entries_.push_back(entry);
    if (!started_) {
      started_ = true;
      std::thread([this] { loop(); }).detach();
    }
    // Only a monitor asleep with nothing to watch is told. One between its 25 ms checks will
    // see the entry at the next: waking it there too would cost a context switch a solve,
    // thousands a run, and cut its checks short.
    if (asleep_) {
      asleep_ = false;  // here, not by the monitor: the solves before it runs must not wake it
      ++wakes_;
      wake_.notify_one();
    }
  }
  uint64_t wakes() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return wakes_;
  }
  void remove(Watch::Entry* entry) {
    const std::lock_guard<std::mutex> lock(mutex_);
    entries_.erase(std::find(entries_.begin(), entries_.end(), entry));
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (entries_.empty()) {
        asleep_ = true;
        wake_.wait(lock, [this] { return !asleep_; });
      }
      wake_.wait_for(lock, std::chrono::milliseconds(25));
      const int signal = stop_signal.load(std::memory_order_relaxed);
      // /proc is read only while a grounding with a memory budget is watched.
      const bool weighs = std::any_of(entries_.begin(), entries_.end(), [](const Watch::Entry* e) {
        return !e->interrupt && e->budget->megabytes > 0;
      });
      const double megabytes = weighs ? resident_megabytes() : 0.0;
      for (Watch::Entry* entry : entries_) check(*entry, signal, megabytes);
    }
  }

  static void check(Watch::Entry& e, int signal, double megabytes) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - e.start).count();
    const bool over_time = e.budget->seconds > 0 && elapsed > e.budget->seconds;
    if (e.interrupt) {
      if (e.interrupted_by.load() != 0 || !(signal != 0 || over_time)) return;
      e.interrupted_by.store(signal != 0 ? signal : Watch::kOverTime);
      e.interrupt();
      return;
    }
    const BudgetExit exit = budget_exit.load();
    if (signal != 0) {
      exit(128 + signal, std::string("stopped by ") + (signal == SIGINT ? "SIGINT" : "SIGTERM") +
                             " while " + e.budget->what +
                             " (clingo cannot interrupt a grounding, so the process ends here; "
                             "a run's checkpoint keeps the chunks it had saved)");
    } else if (over_time) {
      exit(2, e.budget->what + " took more than " + seconds_text(e.budget->seconds) +
                  e.budget->suspects +
                  "; the KB's \"grounding_seconds\" raises the limit if that is expected");
    } else if (e.budget->megabytes > 0 && megabytes - e.start_megabytes > e.budget->megabytes) {
      exit(2, e.budget->what + " exceeded " + std::to_string(std::lround(e.budget->megabytes)) +
                  " MB of memory after " + seconds_text(elapsed) + e.budget->suspects +
                  "; the KB's \"grounding_megabytes\" raises the limit if that is expected");
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Watch::Entry*> entries_;
  bool started_ = false;
  bool asleep_ = false;  // in the untimed wait, until an entry comes
  uint64_t wakes_ = 0;
};

}  // namespace

void set_budget_exit(BudgetExit exit) { budget_exit.store(exit != nullptr ? exit : &default_exit); }

double resident_megabytes() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (statm == nullptr) return 0;
  unsigned long size = 0, resident = 0;
  const bool read = std::fscanf(statm, "%lu %lu", &size, &resident) == 2;
  std::fclose(statm);
  return read ? static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) /
                    1048576.0
              : 0.0;
}

Watch::Watch(const Budget& budget, std::function<void()> interrupt) : entry_(new Entry) {
  entry_->budget = &budget;
  entry_->interrupt = std::move(interrupt);
  entry_->start = std::chrono::steady_clock::now();
  // A solve's memory is not watched, so it need not read /proc at every query.
  if (!entry_->interrupt && budget.megabytes > 0) entry_->start_megabytes = resident_megabytes();
  Monitor::instance().add(entry_);
}

Watch::~Watch() {
  Monitor::instance().remove(entry_);
  delete entry_;
}

uint64_t Watch::monitor_wakes() { return Monitor::instance().wakes(); }

int Watch::interrupted_by() const { return entry_->interrupted_by.load(); }

}  // namespace aspomdp::asp
