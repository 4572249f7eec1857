#include "experiments/pipeline/cluster.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <thread>

#include "experiments/outputs.hpp"
#include "experiments/pipeline/checkpoint.hpp"
#include "experiments/progress.hpp"

namespace aspomdp {

std::vector<JobRange> chunks_of(JobRange range, size_t chunk_jobs) {
  std::vector<JobRange> chunks;
  for (size_t b = range.begin; b < range.end; b += chunk_jobs)
    chunks.push_back({b, std::min(range.end, b + chunk_jobs)});
  return chunks;
}

namespace {

// Over MPI only the main thread may call MPI, and one decision of a trial can take seconds: so
// the jobs run on another thread while the main thread looks for another rank's stop every few
// milliseconds (a stop it finds sets stop_signal, which every job and planner checks).
void with_stop_polling(Cluster& cluster, const std::function<void()>& work) {
  std::exception_ptr failure;
  std::atomic<bool> finished{false};
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    finished = true;
  });
  while (!finished) {
    cluster.poll_stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  worker.join();
  if (failure) std::rethrow_exception(failure);
}

// Runs jobs [range) with every thread and returns their trials.csv lines, in job order.
std::string run_chunk(const ExperimentPlan& plan, const ExperimentConfig& config,
                      const std::vector<Column>& columns, JobRange range, Progress& progress,
                      Cluster* cluster, const std::atomic<int>& stop) {
  const size_t strategies = config.strategies.size();
  std::vector<ExperimentRow> rows(range.size() * strategies);
  auto run_jobs = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(range.begin, range.end, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                        for (size_t job = r.begin(); job != r.end(); ++job) {
                          if (const int signal = stop.load()) throw Interrupted(signal, "");
                          plan.run_job(job, &rows[(job - range.begin) * strategies]);
                          progress.add(1);
                        }
                      });
  };
  if (cluster) {
    with_stop_polling(*cluster, run_jobs);
  } else {
    run_jobs();
  }
  std::string text;
  for (const ExperimentRow& row : rows) {
    text += csv_line(columns, row);
    text += '\n';
  }
  return text;
}

// The chunks still to do that this rank runs, in order. They go round the ranks, fixed before
// any arrives, so every rank agrees. Where points share a trial's simulation
// (ExperimentPlan::shares_trials), the chunks of one trial range at the different points run
// one after another, on one rank, so that a shared simulation is kept only until the same
// range's chunks at the other points have taken their rows.
std::vector<size_t> chunks_of_rank(const ExperimentPlan& plan, const ExperimentConfig& config,
                                   const std::vector<JobRange>& chunks,
                                   const std::vector<uint8_t>& done, int rank, int ranks) {
  std::vector<size_t> pending;
  for (size_t c = 0; c < chunks.size(); ++c) {
    if (!done[c]) pending.push_back(c);
  }
  const auto trials = static_cast<size_t>(config.trials);
  const bool by_range = plan.shares_trials();
  if (by_range) {
    std::stable_sort(pending.begin(), pending.end(), [&](size_t a, size_t b) {
      return chunks[a].begin % trials < chunks[b].begin % trials;
    });
  }
  const size_t range_jobs = std::max<size_t>(chunks.empty() ? 1 : chunks[0].size(), 1);
  std::vector<size_t> mine;
  for (size_t i = 0; i < pending.size(); ++i) {
    const size_t turn = by_range ? chunks[pending[i]].begin % trials / range_jobs : i;
    if (turn % static_cast<size_t>(ranks) == static_cast<size_t>(rank)) mine.push_back(pending[i]);
  }
  return mine;
}

}  // namespace

void run_chunks(const ExperimentPlan& plan, const ExperimentConfig& config,
                const std::vector<JobRange>& chunks, Checkpoint* checkpoint,
                std::vector<uint8_t>& done, Cluster* cluster, Progress& progress,
                const std::atomic<int>& stop) {
  const std::vector<Column> columns = trial_columns(config, plan.layout());
  const int rank = cluster ? cluster->rank() : 0, ranks = cluster ? cluster->size() : 1;
  auto store_arrivals = [&](bool wait) {
    size_t chunk = 0;
    std::string rows;
    while (cluster && cluster->receive_chunk(chunk, rows, wait)) {
      checkpoint->write(chunk, std::move(rows));
      progress.add(chunks[chunk].size());
      wait = false;
    }
  };
  const std::vector<size_t> mine = chunks_of_rank(plan, config, chunks, done, rank, ranks);
  std::vector<std::pair<size_t, size_t>> expected;
  for (size_t c : mine) expected.emplace_back(chunks[c].begin, chunks[c].end);
  plan.expect_jobs(expected);
  for (size_t c : mine) {
    std::string rows = run_chunk(plan, config, columns, chunks[c], progress, cluster, stop);
    if (rank == 0) {
      checkpoint->write(c, std::move(rows));
      store_arrivals(false);
    } else {
      cluster->send_chunk(c, rows);
    }
  }
  while (rank == 0 && std::count(done.begin(), done.end(), 0) > 0) {
    if (const int signal = stop.load()) throw Interrupted(signal, "");
    store_arrivals(true);
  }
  if (!cluster) return;
  cluster->finish();
  // A worker signalled after its last chunk has asked rank 0 to stop; it stops too.
  if (const int signal = stop.load(); signal && rank != 0) throw Interrupted(signal, "");
}

}  // namespace aspomdp
