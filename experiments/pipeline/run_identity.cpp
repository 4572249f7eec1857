#include "experiments/pipeline/run_identity.hpp"

#include <tbb/info.h>
#include <tbb/version.h>
#include <unistd.h>

#include <boost/version.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>

#include "core/kb/asp.hpp"
#include "experiments/outputs.hpp"
#include "experiments/pipeline/pipeline.hpp"

namespace aspomdp {

using nlohmann::json;

void Fnv1a::update(std::string_view text) {
  for (unsigned char c : text) {
    hash_ ^= c;
    hash_ *= 1099511628211ull;
  }
}

std::string Fnv1a::hex() const {
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(hash_));
  return out;
}

std::string fnv1a_hex(std::string_view text) {
  Fnv1a hash;
  hash.update(text);
  return hash.hex();
}

std::string run_identity(const ExperimentConfig& config,
                         const std::vector<std::string>& overrides) {
  const json identity = {{"experiment", config.name},   {"document", config.document},
                         {"settings", config.settings}, {"overrides", overrides},
                         {"trials", config.trials},     {"seed", config.seed}};
  return fnv1a_hex(identity.dump());
}

namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

RunClock::RunClock() : start_(steady_seconds()) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  started_ = text;
}

double RunClock::seconds() const { return steady_seconds() - start_; }

json provenance(const PipelineOptions& options, const RunClock& clock) {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  json run = {{"argv", options.argv},
              {"threads", options.threads > 0 ? options.threads
                                              : static_cast<int>(tbb::info::default_concurrency())},
              {"ranks", options.cluster ? options.cluster->size() : 1},
              {"started", clock.started()},
              {"wall_seconds", clock.seconds()},
              {"host", host},
              {"git_revision", git_revision()},
              {"versions",
               {{"clingo", asp::clingo_version()},
                {"onetbb", TBB_VERSION_STRING},
                {"boost", BOOST_LIB_VERSION},
                {"compiler", __VERSION__}}}};
  if (options.shard)
    run["shard"] =
        std::to_string(options.shard->index) + "/" + std::to_string(options.shard->count);
  return run;
}

json answer_cache_json(const AnswerCacheStats& stats) {
  const double rate = stats.lookups > 0
                          ? static_cast<double>(stats.hits) / static_cast<double>(stats.lookups)
                          : 0.0;
  return {{"lookups", stats.lookups}, {"hits", stats.hits}, {"hit_rate", rate}};
}

}  // namespace aspomdp
