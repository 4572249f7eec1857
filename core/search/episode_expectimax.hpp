// The exact values of the episodes POUCT samples (pouct_policy.hpp), by expectimax over every
// history up to the episode's depth: what its estimates should converge to as simulations grow.
//
// POUCT draws the target (a cell, or absent with p(not E | o)) from the root's belief and each
// answer from the target; averaged over those draws, an answer's probability after a history is
// its likelihood summed over the target's posterior, absent included. Here that sum is taken
// instead of the draws: the belief after each answer is the simulated one (Eq. 6), the odds of
// absence follow by Bayes (Eq. 11's odds), and each viewpoint's value is its reward plus the
// discounted best value of the history it leads to, with POUCT's stop rules, depth charge and
// reward (PouctSettings::Reward). Every cell is a viewpoint at every history, as in plain POUCT
// (width 0). The cost grows as (2 cells)^depth: for floors of a few cells and short depths.
#pragma once

#include <vector>

#include "core/search/pouct_policy.hpp"

namespace aspomdp {

struct EpisodeValues {
  std::vector<double> first;  // by cell: the value of a first look there, then playing best
  int best = 0;               // the cell of the largest value (ties: the lowest cell)
  double value = 0;           // first[best]
};

// The settings' depth, discount and reward; simulations, exploration, rollout and width are the
// search's own and play no part. Throws std::invalid_argument where the tree would have more
// than `max_histories` nodes.
EpisodeValues exact_episode_values(const SearchContext& context, const PouctSettings& settings,
                                   double max_histories = 1e7);

}  // namespace aspomdp
