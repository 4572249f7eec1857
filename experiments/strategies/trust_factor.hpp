// The trust factor's merge (ref. [2]) on its own, for tests that compute it by hand.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "core/agent/agent.hpp"

namespace aspomdp {

// (w a^r + (1 - w) b^r)^(1/r), renormalised, of the ASP belief a (`asp_cells`, one weight per
// cell) and the POMDP belief b; r = 0 is the weighted geometric mean, its limit.
std::unique_ptr<BeliefMerge> power_mean_merge(Eigen::VectorXd asp_cells, double w, double r);

}  // namespace aspomdp
