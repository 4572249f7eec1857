// Statistics for paired experiments: summaries with 95 % confidence intervals, the paired
// t-test and the Wilcoxon signed-rank test. Pure math, no simulator.
#pragma once

#include <cstddef>
#include <span>

namespace aspomdp {

struct Summary {
  size_t n = 0;
  double mean = 0;
  double std = 0;      // sample standard deviation (n - 1); 0 when n < 2
  double ci_low = 0;   // 95 % CI of the mean: mean -/+ t_{0.975, n-1} * std / sqrt(n)
  double ci_high = 0;  // (both equal to the mean when n < 2)
};

Summary summarize(std::span<const double> values);

struct PairedTest {
  size_t n = 0;          // pairs
  double mean_diff = 0;  // mean of a - b
  double ci_low = 0;     // 95 % CI of the mean difference (t-based)
  double ci_high = 0;
  double t = 0;           // paired t statistic; 0 when n < 2 or all differences are zero,
                          // +/-inf when all equal the same non-zero value (as scipy)
  double p_t = 1;         // two-sided p of the paired t-test; 1 and 0 in those cases
  double wilcoxon_w = 0;  // min(W+, W-), zero differences dropped (scipy's "wilcox")
  double p_wilcoxon = 1;  // two-sided p of the Wilcoxon signed-rank test
};

// a[i] and b[i] are one pair (the same trial under two strategies). Throws
// std::invalid_argument when the sizes differ. A nan difference makes the mean, CI, t, p_t and
// Wilcoxon results nan (scipy's nan_policy='propagate'); it never throws for that.
PairedTest paired_test(std::span<const double> a, std::span<const double> b);

// Two-sided p-value of the Wilcoxon signed-rank test for the differences d, with the choices
// of scipy.stats.wilcoxon's defaults as of SciPy 1.10 (checked against its source):
//  * exact null distribution when there are at most 50 differences and none is zero. Ties do
//    NOT leave this path: scipy truncates the (possibly half-integer) rank sum W+ to an
//    integer and uses the untied distribution; so do we.
//  * otherwise (any zero, or more than 50) zeros are dropped and the normal approximation
//    with the tie correction and no continuity correction is used.
// *statistic receives min(W+, W-). With no non-zero difference (or none at all) the result is
// p 1, W 0, where scipy raises or returns nan.
double wilcoxon_signed_rank_p(std::span<const double> differences, double* statistic = nullptr);

}  // namespace aspomdp
