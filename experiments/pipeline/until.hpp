// --until METRIC:ci95<X: trials added in batches of the file's count until every point's 95 %
// CI half-width of METRIC is below X for every strategy that defines METRIC. The rows of trial
// t do not depend on how many trials there are, so the result equals a plain run with the
// final count.
#pragma once

#include <string>

#include "experiments/config.hpp"

namespace aspomdp {

struct PipelineOptions;
struct PipelineOutcome;

struct UntilRule {
  std::string metric;  // of the metric table
  double half_width = 0;
  int max_trials = 0;  // 0: 100 batches
};
UntilRule parse_until(const std::string& text, int max_trials);

// The run of `options.until` in one process (no shards, ranks or checkpoint).
PipelineOutcome run_until(ExperimentConfig& config, const PipelineOptions& options);

}  // namespace aspomdp
