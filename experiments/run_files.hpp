// The files of a run, and how they reach the disk: trials.csv rows as text, summary.json built
// from those rows (so a summary from chunks, shards or ranks equals one from memory), durable
// writes, and the commit that swaps a complete result in.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/experiment.hpp"

namespace aspomdp {

std::string csv_header(const std::vector<Column>& columns);
std::string csv_line(const std::vector<Column>& columns, const ExperimentRow& row);  // no newline

// Calls its argument once per trials.csv row, in order; may be called again for another pass.
using LineSource = std::function<void(const std::function<void(std::string_view)>&)>;

// One metric's part of summary.json from trials.csv rows given in order (point-major): per
// point, its summary per strategy and its paired tests. Memory: that metric of one point.
class SummaryBuilder {
 public:
  SummaryBuilder(const ExperimentConfig& config, const std::vector<Column>& columns, size_t metric);
  void set_points(const std::vector<PointSettings>& points) { points_ = &points; }
  void add_line(std::string_view line);
  void finish(const std::vector<PointSettings>& points);
  const std::vector<std::vector<nlohmann::json>>& summaries() const { return summaries_; }  // [point][strategy]
  const std::vector<std::vector<nlohmann::json>>& pairs() const { return pairs_; }  // [point][a<b], null: none

 private:
  void flush_point();
  const ExperimentConfig& config_;
  size_t metric_;
  const std::vector<PointSettings>* points_ = nullptr;
  size_t point_column_ = 0, strategy_column_ = 0, metric_column_ = 0;
  std::map<std::string, size_t> strategy_index_;
  std::vector<std::vector<double>> values_;  // [strategy][row of the point]
  long current_point_ = -1;
  std::vector<std::vector<nlohmann::json>> summaries_, pairs_;
};

// The metrics summary.json pairs between strategies.
const std::vector<std::string>& paired_metrics();

// summary.json from the rows: one pass over them a metric (`first_pass_also` sees every line
// of the first pass, so the CSV is written in the same read).
nlohmann::json build_summary(const ExperimentConfig& config, const ExperimentResult& layout,
                             const std::vector<Column>& columns, const LineSource& lines,
                             const std::function<void(std::string_view)>& first_pass_also);

// A file written in pieces and made durable by close(): every write, the fsync and the close
// are checked and errno reported. Without close() nothing is promised.
class DurableFile {
 public:
  explicit DurableFile(std::filesystem::path path);
  ~DurableFile();
  DurableFile(const DurableFile&) = delete;
  DurableFile& operator=(const DurableFile&) = delete;
  void write(std::string_view text);
  void close();

 private:
  void flush();
  std::filesystem::path path_;
  std::string buffer_;
  int fd_ = -1;
};

void write_durably(const std::filesystem::path& path, std::string_view text);
// Why bytes cannot be written and synced in `dir` ("" when they can).
std::string write_problem(const std::filesystem::path& dir);
void sync_directory(const std::filesystem::path& dir);
// Puts the complete folder `fresh` where `target` is, atomically where the filesystem can.
void swap_in(const std::filesystem::path& fresh, const std::filesystem::path& target);

// Writes trials.csv (header + lines), summary.json and, unless null, run.json into a fresh
// folder and swaps it in for directory/<experiment>; `carried` subfolders of the old result
// (a merge's shards) move into the new one.
void commit_results(const ExperimentConfig& config, const ExperimentResult& layout, const LineSource& lines,
                    const std::filesystem::path& directory, const nlohmann::json& run_info,
                    const std::vector<std::string>& carried);

}  // namespace aspomdp
