// A budget for clingo's grounding and solving, kept by one monitor thread.
//
// clingo 5.4 can interrupt a solve from another thread (clingo_control_interrupt) but not a
// grounding: an explosive program (q(X+1) :- q(X).) grows inside clingo_control_ground until
// the machine runs out of memory, and a stop signal only sets a flag nobody reads. So while a
// grounding runs, the monitor checks every 25 ms its time, the process's resident memory
// (/proc/self/statm) and core/base/stop.hpp's stop_signal, and ends the process when one is
// exceeded or set: a grounding thread cannot be cancelled, and nothing else would stop it.
// That is a clean end for the CLI (its outputs are written to temporary files and renamed
// only when complete, and a run's checkpoint survives a kill), and a hard one for a program
// that embeds core/: set_budget_exit replaces what happens then.
//
// A solve is interrupted instead: over its time or on a stop signal the monitor calls the
// watch's `interrupt`, and the solving thread reports which (interrupted_by()).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace aspomdp::asp {

struct Budget {
  double seconds = 0;    // the longest one grounding or one solve may take; 0: no limit
  double megabytes = 0;  // the most the process's resident memory may grow while grounding
  std::string what;      // "grounding kb.json's programs": the message's subject
  std::string suspects;  // " (extra.lp?)": what the message blames, or ""
};

// What the monitor does once a grounding is over budget (`status` 2) or a stop signal came
// (128 + the signal): by default writes "aspomdp: <message>" on stderr and calls _Exit.
using BudgetExit = void (*)(int status, const std::string& message);
void set_budget_exit(BudgetExit exit);

// Watched while it lives. With `interrupt` empty it watches a grounding (the process ends on
// a breach), otherwise a solve (interrupt is called once, from the monitor's thread).
// `budget` must outlive the watch: it is read, not copied (a KB query solves thousands of times).
class Watch {
 public:
  Watch(const Budget& budget, std::function<void()> interrupt = {});
  ~Watch();
  Watch(const Watch&) = delete;
  Watch& operator=(const Watch&) = delete;

  // 0, the stop signal that interrupted the solve, or kOverTime.
  static constexpr int kOverTime = -1;
  int interrupted_by() const;

  // How often a new watch has woken the monitor from its sleep with nothing to watch: once a
  // burst of solves, not once a solve (a wake is a context switch, thousands a run).
  static uint64_t monitor_wakes();

  struct Entry;

 private:
  Entry* entry_;
};

// The process's resident memory now, in MB (0 where /proc is not mounted).
double resident_megabytes();

}  // namespace aspomdp::asp
