#include "experiments/run_bounds.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/base/input_error.hpp"
#include "core/kb/knowledge_base.hpp"
#include "experiments/budget.hpp"
#include "experiments/strategies/search_policies.hpp"
#include "sim/domain.hpp"

namespace aspomdp {

namespace {

// Measured with /usr/bin/time -v (peak RSS) on `aspomdp run` of one heuristic strategy, one or
// four trials a point, --threads 1 and 2, against the same run without a sweep: 100 points on
// the paper's map (100 cells) cost 0.55 MiB a point, 100 points on 4 rooms of 50 x 50 cells
// (10 000 cells) 2.3 MiB a point; 1000 points on the paper's map 0.57 MiB. Each point keeps
// its own domain (the map's cell tables among it) and each thread that runs it a knowledge
// base of its own (0.05 MiB more a point for the second thread, four trials a point).
constexpr double kPointBytes = 0.56 * 1048576;
constexpr double kPointCellBytes = 180;
constexpr double kPointThreadBytes = 0.05 * 1048576;

double limit_gigabytes = 0;

std::string count_text(double n) {
  char text[48];
  std::snprintf(text, sizeof text, n < 1e7 ? "%.0f" : "%.3g", n);
  return text;
}

double available_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);) {
    double kilobytes = 0;
    if (std::sscanf(line.c_str(), "MemAvailable: %lf kB", &kilobytes) == 1) return kilobytes * 1024;
  }
  return static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
         static_cast<double>(::sysconf(_SC_PAGE_SIZE));
}

}  // namespace

void set_memory_limit_gb(double gigabytes) { limit_gigabytes = gigabytes; }

double memory_limit_bytes() {
  return limit_gigabytes > 0 ? limit_gigabytes * 1073741824.0 : available_bytes();
}

std::string memory_limit_source() {
  return limit_gigabytes > 0 ? "--memory-limit" : "this machine's available memory (MemAvailable)";
}

double policy_bytes(const StrategyOptions& options, double cells) {
  if (!options.has("policy")) return 0;
  const SearchPolicyKind& policy = find_search_policy(options.text("policy"));
  return policy.tree_bytes ? policy.tree_bytes(options, cells) : 0;
}

MemoryEstimate run_memory(const ExperimentConfig& config, double cells, int threads) {
  double points = 1;
  for (const SweepAxis& axis : config.sweep) points *= static_cast<double>(axis.values.size());
  const double sharing = std::min<double>(threads, config.trials);
  const double point = kPointBytes + cells * kPointCellBytes + (sharing - 1) * kPointThreadBytes;
  double policy = 0;
  for (const StrategyEntry& s : config.strategies)
    policy = std::max(policy, policy_bytes(s.options, cells));
  MemoryEstimate estimate{points * point + threads * policy, ""};
  estimate.detail = count_text(points) + " sweep points x " + size_text(point);
  if (policy > 0) {
    estimate.detail += " + " + std::to_string(threads) + " threads x " + size_text(policy) +
                       " for the largest search tree";
  }
  return estimate;
}

MemoryEstimate trial_memory(const StrategyOptions& options, double cells) {
  const double policy = policy_bytes(options, cells);
  return {kPointBytes + cells * kPointCellBytes + policy,
          "the domain, and " + size_text(policy) + " for the search tree"};
}

void refuse_beyond_memory_limit(const MemoryEstimate& estimate, const std::string& source,
                                const std::string& what, const std::string& advice) {
  const double limit = memory_limit_bytes();
  if (!(estimate.bytes > limit)) return;
  throw InputError(source + ": " + what + " needs about " + size_text(estimate.bytes) + " (" +
                   estimate.detail + "), more than the " + size_text(limit) + " of " +
                   memory_limit_source() + "; " + advice);
}

void check_run_bounds(const ExperimentConfig& config, int threads) {
  const DomainConfig domain = load_domain(config.domain_path);
  const int workers =
      threads > 0 ? threads : std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
  refuse_beyond_memory_limit(run_memory(config, domain.map.cells(), workers), config.source,
                             "the run",
                             "use fewer sweep points, fewer threads or a smaller search, or "
                             "--memory-limit GB to allow more");
  // What each thread grounds, once here, where the KB's grounding budget ends the process
  // before the run has made any folder or lock.
  const MultiShotKnowledgeBase grounded(domain.kb);
}

}  // namespace aspomdp
