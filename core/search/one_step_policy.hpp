// The one-step policy, "one_step", the strategies' default (VS-POMDP, §III-B). Its ranking is
// also the beam the horizon planner and POUCT search within (best_viewpoints).
#pragma once

#include <string>
#include <vector>

#include "core/search/search_policy.hpp"

namespace aspomdp {

// The information-gain policy: the viewpoint of the largest expected entropy reduction per
// unit of time, value = I / (travel time + scene time), nats per time unit. (A difference
// I - c * distance needs c in nats per cell, which has no natural scale: too large and the
// robot stays put re-analysing an empty scene forever.) Ties go to the lowest cell index.
//
// The scan is pruned without changing the choice. A room's bound is SceneInformation::bound of
// the largest effective mass a viewpoint there can have (at most the room's mass, and at most
// its largest cell mass times the window's total visibility). A room (by its quick bound over
// a lower bound on the time to reach it, then by the tight bound over the exact time), a
// viewpoint (by its room's bound over its own time), or a viewpoint with its ring masses
// summed (by its own bound), that cannot beat the best value found so far is skipped; the room
// with the best quick value is scanned first. The bounds hold with a margin for rounding, so
// every viewpoint that could win is evaluated, with the same arithmetic as the full scan: the
// choice is the same (tests compare the two on random maps and beliefs).
//
// With a look model whose visibilities change look by look (correlated looks), each cell of a
// field of view has its own likelihood L_j, and I = h(P(z+)) - sum_j M_j h(L_j) - (1 - m) h(fp)
// is evaluated for every viewpoint: a look that cannot tell the cells of its view apart (after
// the same look was taken before) gains nothing.
class InformationGainPolicy final : public SearchPolicy {
 public:
  explicit InformationGainPolicy(bool prune = true) : prune_(prune) {}
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "one_step"; }
  bool reads_time_left() const override { return false; }
  // The expected information gain of every viewpoint (what next_scene ranks).
  static void information_gains(const SearchContext& context, Eigen::VectorXd& gains);
  // The `width` viewpoints of the largest one-step information per unit of time from the
  // robot's cell, best first (ties: the lower cell), into `out`: the beam the horizon planner
  // and POUCT search within. `gains`, `rate` and `distances` are the caller's buffers: `gains`
  // holds the exact gains and `rate` the rates of the viewpoints the ranking needed (the rest
  // NaN and upper bounds); `distances` is left reset at the robot's cell.
  static void best_viewpoints(const SearchContext& context, int width, Eigen::VectorXd& gains,
                              std::vector<double>& rate, DistancesFrom& distances,
                              std::vector<int>& out);
  // One viewpoint, computed from the posterior entropies (the reference the mutual-information
  // form is tested against).
  static double information_gain(const SearchContext& context, int cell, double sum_p_log_p);
  // Viewpoints whose ring masses the last next_scene summed, and whose logarithms it took
  // (of map.cells()).
  int last_scanned() const { return scanned_; }
  int last_evaluated() const { return evaluated_; }

 private:
  struct Best {
    double value;
    int cell;
  };
  int bound_rooms(const SearchContext& context, const SceneInformation& info, double scene_time);
  void scan_room(const SearchContext& context, int room, Best& best);
  // Correlated looks: every viewpoint with the look model's visibilities, each skipped only
  // when its own bound is beaten.
  int scan_with_looks(const SearchContext& context);
  struct LookScan;  // what scan_with_looks holds fixed over a decision
  void consider_with_looks(const LookScan& scan, int c, double time, Best& best);

  bool prune_;
  const SceneInformation* info_ = nullptr;  // for the last model seen
  int scanned_ = 0, evaluated_ = 0;
  DistancesFrom distances_;
  // Per room: the largest effective mass a viewpoint there can have, the quick bound on its
  // value, and the tight bound on I (set for the rooms that pass the quick one).
  std::vector<double> room_mass_, room_quick_, room_gain_bound_;
  std::vector<DistancesFrom::Portal> portals_;
};

}  // namespace aspomdp
