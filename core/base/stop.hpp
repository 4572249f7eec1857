// A request to stop, set from a signal handler (SIGINT, SIGTERM, or Python's Ctrl-C) and read
// by the loops that can run long: each job of a run before it starts, and a trial's event loop
// at every event, so that the first signal stops a run within moments wherever it is.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace aspomdp {

// 0, or the signal that asked to stop. Lock-free, so a handler may store to it.
inline std::atomic<int> stop_signal{0};

// A run stopped by a signal: what finished before it is kept (a run's checkpoint says how
// much).
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& message)
      : std::runtime_error(message), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

inline void stop_if_asked() {
  if (const int signal = stop_signal.load(std::memory_order_relaxed)) throw Interrupted(signal, "");
}

// The same for a flag handed to a role of core/ (null: never asked), which so reads no global
// unless its owner wires one in.
inline void stop_if_set(const std::atomic<int>* flag) {
  if (flag == nullptr) return;
  if (const int signal = flag->load(std::memory_order_relaxed)) throw Interrupted(signal, "");
}

}  // namespace aspomdp
