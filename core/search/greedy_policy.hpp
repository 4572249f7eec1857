// The heuristic strategy's policy, which POUCT also rolls out with.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/search/search_policy.hpp"

namespace aspomdp {

// Greedy heuristic (Table I): head for the most probable cell; ties go to the nearest.
class GreedyPolicy final : public SearchPolicy {
 public:
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "greedy"; }
  bool reads_time_left() const override { return false; }

 private:
  struct Choice {
    double p = -1;      // the best cell's probability
    int cell = 0;       // the best cell
    int distance = -1;  // the walk to it, taken when a tie needs it
  };
  // The cells begin .. end - 1 in order, each taken when more probable (or as probable and
  // nearer) than the choice so far.
  void scan(const SearchContext& context, int begin, int end, Choice& choice);
  int room_floor(const GridMap& map, int cell);  // the walk to cell's room, once per decision
  // The same choice with the map's walk table: each walk a load.
  static int choose_by_table(const SearchContext& context, const WalkTable& walks);
  static WalkTable::Nearest nearest_top(const SearchContext& context, const WalkTable& walks, int r,
                                        int begin, int end);
  static void scan(const CellBelief& belief, std::span<const uint16_t> walk, int begin, int end,
                   Choice& choice);

  DistancesFrom distances_;
  std::vector<int> room_floor_;  // -1: not yet taken
};

}  // namespace aspomdp
