// What makes two pieces of output one result, and how a result was made: the identity hash
// that chunks, shards and a resumed run must share, and run.json's provenance.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/config.hpp"
#include "experiments/experiment.hpp"

namespace aspomdp {

struct PipelineOptions;

// 64-bit FNV-1a, as 16 hex digits: manifests' checksums and config identities.
class Fnv1a {
 public:
  void update(std::string_view text);
  std::string hex() const;

 private:
  uint64_t hash_ = 14695981039346656037ull;
};
std::string fnv1a_hex(std::string_view text);

// The files a run is built from beyond the experiment document, each with its FNV-1a: the
// domain and every file it extends, its KB (and what that extends), the KB's programs and the
// strategies' kernel files, in the order they are read. A JSON array of {"file", "fnv1a"}.
// `domain` is the config's, as loaded.
nlohmann::json input_files(const ExperimentConfig& config, const DomainConfig& domain);
// "" when `now` lists the same files with the same contents as `then`; else what changed, naming
// the file ("configs/domain_paper.json has changed").
std::string changed_input(const nlohmann::json& then, const nlohmann::json& now);

// The hash of what must agree for chunks, shards and a resumed run to belong to one result:
// the experiment document, its settings, the --set overrides, trials, seed and the contents of
// the input files.
std::string run_identity(const ExperimentConfig& config, const std::vector<std::string>& overrides,
                         const nlohmann::json& inputs);

// The wall clock of a run: when it started (UTC, for run.json) and how long it has taken.
class RunClock {
 public:
  RunClock();
  const std::string& started() const { return started_; }
  double seconds() const;

 private:
  std::string started_;
  double start_ = 0;
};

// run.json: how this result was made (summary.json stays free of machine and time).
nlohmann::json provenance(const PipelineOptions& options, const RunClock& clock);
// run.json's "answer_cache": the KB questions of this process and the share answered from
// memory (hits depend on which thread ran which job; the rows do not).
nlohmann::json answer_cache_json(const AnswerCacheStats& stats);

}  // namespace aspomdp
