#include "experiments/pipeline/run_identity.hpp"

#include <tbb/info.h>
#include <tbb/version.h>
#include <unistd.h>

#include <boost/version.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <set>

#include "core/kb/asp.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "experiments/pipeline/pipeline.hpp"
#include "sim/domain.hpp"

namespace aspomdp {

using nlohmann::json;
namespace fs = std::filesystem;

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

namespace {

// An input as the manifest names it: its resolved absolute path, so that a run started from
// another folder, or with a relative and then an absolute path, names the same file the same way.
std::string resolved_name(const fs::path& path) {
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return (ec ? path.lexically_normal() : resolved).string();
}

// A manifest's file as the user best recognises it: relative to the current folder when inside it.
std::string shown_name(const std::string& file) {
  std::error_code ec;
  const fs::path relative = fs::path(file).lexically_relative(fs::current_path(ec));
  if (ec || relative.empty() || *relative.begin() == "..") return file;
  return relative.string();
}

std::string describe(const json& entry) {
  return shown_name(entry.value("file", std::string("?"))) + " (fnv1a " +
         entry.value("fnv1a", std::string("?")) + ")";
}

}  // namespace

json input_files(const ExperimentConfig& config, const DomainConfig& domain) {
  std::vector<fs::path> paths = domain.files;
  for (const StrategyEntry& s : config.strategies) {
    if (s.options.has("kernel_file") && !s.options.text("kernel_file").empty())
      paths.emplace_back(s.options.text("kernel_file"));
  }
  json files = json::array();
  std::set<std::string> listed;
  for (const fs::path& p : paths) {
    const std::string name = resolved_name(p);
    if (!listed.insert(name).second) continue;
    files.push_back({{"file", name}, {"fnv1a", fnv1a_hex(read_file(p))}});
  }
  return files;
}

// Inputs are the same when their contents are, in the same order: where a file lies is not part
// of a result (a project folder moved, or a run started from elsewhere, reads the same bytes).
std::string changed_input(const json& then, const json& now) {
  if (!then.is_array()) return "the input files are not recorded (an older checkpoint?)";
  for (size_t i = 0; i < then.size() && i < now.size(); ++i) {
    if (then[i].value("fnv1a", json()) == now[i].value("fnv1a", json())) continue;
    if (resolved_name(then[i].value("file", std::string())) ==
        resolved_name(now[i].value("file", std::string()))) {
      return shown_name(then[i].value("file", std::string("?"))) + " has changed (fnv1a " +
             then[i].value("fnv1a", std::string("?")) + " then, " +
             now[i].value("fnv1a", std::string("?")) + " now)";
    }
    return describe(then[i]) + " was read then, " + describe(now[i]) +
           " is read now (the domain or KB names other files)";
  }
  if (then.size() == now.size()) return "";
  const json& longer = then.size() > now.size() ? then : now;
  return describe(longer[std::min(then.size(), now.size())]) +
         (then.size() > now.size() ? " is no longer read" : " is read now but was not then");
}

std::string run_identity(const ExperimentConfig& config, const std::vector<std::string>& overrides,
                         const json& inputs) {
  json contents = json::array();
  for (const json& file : inputs) contents.push_back(file.value("fnv1a", ""));
  const json identity = {{"experiment", config.name},   {"document", config.document},
                         {"settings", config.settings}, {"overrides", overrides},
                         {"trials", config.trials},     {"seed", config.seed},
                         {"inputs", contents}};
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
