// Whether POUCT converges to the optimal first look: on floors small enough for the exact
// values of its own episodes (core/search/episode_expectimax.hpp), each of its settings decides
// at growing simulation budgets over many seeds, and each decision is scored against the exact
// values. What `aspomdp pouct-convergence` writes and a test bounds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/search/pouct_policy.hpp"

namespace aspomdp {

// One way to run POUCT: its reward and its exploration constant's units.
struct ConvergenceSetting {
  std::string name;        // a CSV cell: letters, digits and '_'
  PouctSettings settings;  // simulations are the sweep's
};

// The settings compared: time_c100, today's (the time reward, c = 100 in time units);
// time_spread, the same reward with c = sqrt 2 in the returns' spread; claims_c100, COS-POMDP's
// reward with its c = 100; claims_spread, that reward with c = sqrt 2 in the spread.
std::vector<ConvergenceSetting> convergence_settings();

// A small problem: a floor, a belief, the robot's cell and model, and the trial's stop rules.
struct ConvergenceProblem {
  std::string name;  // a CSV cell: no comma
  GridMap map;
  CellBelief belief;
  SceneSensorModel model;
  int robot;
  double p_absent, tau_minus, time_left;
  SearchContext context() const;  // tau+ 0.8, one time unit a cell's walk
};

// The problems, numbered from 0.
int convergence_problems();
const ConvergenceProblem& convergence_problem(int problem);

struct ConvergenceRow {
  std::string setting;
  int problem = 0;
  int simulations = 0;
  uint64_t seed = 0;
  int choice = 0;           // POUCT's first look
  int best = 0;             // the exact best first look
  double regret = 0;        // exact value of the best first look minus that of the choice
  double estimate = 0;      // POUCT's mean return of its choice
  double choice_value = 0;  // the exact value of its choice
};

// Every (setting, problem, budget, seed) in that order; seeds 0 .. seeds-1. On every core; the
// rows are the same on any number.
std::vector<ConvergenceRow> pouct_convergence(const std::vector<int>& budgets, int seeds,
                                              const std::vector<ConvergenceSetting>& settings);

}  // namespace aspomdp
