// A run split into shards: shard K of N takes the K-th of N contiguous parts of the jobs, runs
// them with its own checkpoint and commits OUT/<experiment>/shards/K-of-N/ (rows.csv and a
// manifest with the rows' checksum); `aspomdp merge` checks the shards are of one run and
// cover every job exactly once, then commits them as a plain run's files.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/pipeline/cluster.hpp"

namespace aspomdp {

class Checkpoint;
struct PipelineOutcome;

struct ShardSpec {
  int index = 0;  // K in K/N
  int count = 1;  // N
};

std::string shard_name(const ShardSpec& shard);  // "K-of-N"
JobRange shard_range(const ShardSpec& shard, size_t jobs);

// A finished shard: rows.csv (its rows, in job order) and manifest.json, swapped in whole.
void commit_shard(const std::filesystem::path& shards_dir, const ShardSpec& shard,
                  nlohmann::json manifest, const Checkpoint& checkpoint, size_t chunks);

// A plain or --until run replaces its experiment's folder: refused while the folder holds
// the shards of a split run (InputError naming them and how to merge).
void refuse_beside_shards(const std::filesystem::path& experiment_dir);
// A shard of an N-way split refused where shards (or their checkpoints) of another split are:
// their job ranges would overlap and never merge.
void refuse_other_splits(const std::filesystem::path& shards_dir, const ShardSpec& shard);

// `aspomdp merge DIR/<experiment>`: the shards under DIR/<experiment>/shards/ checked for one
// configuration and every job exactly once, then committed as a plain run's files.
// `config_path`: where the experiment file is now, when not where the shards recorded it.
PipelineOutcome merge_shards(const std::filesystem::path& experiment_dir,
                             const std::filesystem::path& config_path,
                             const std::vector<std::string>& argv);

}  // namespace aspomdp
