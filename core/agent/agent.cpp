#include "core/agent/agent.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aspomdp {

ExistenceMonitor::ExistenceMonitor(std::unique_ptr<ExistenceReasoner> reasoner,
                                   std::unique_ptr<ExistenceReasoner> reference, double tau_minus)
    : reasoner_(std::move(reasoner)), reference_(std::move(reference)), tau_minus_(tau_minus) {}

bool ExistenceMonitor::observe(const CellBelief& before, std::span<const FovCell> fov,
                               std::span<const double> inside, double outside) {
  const FovLikelihood in_view = fov_likelihood(before, fov, inside);
  // Under "not E" every scene is an empty one: O(o | not E) = O(o | target outside the view).
  const StepLikelihood step = step_likelihood(
      true, in_view.likelihood, std::max(0.0, 1 - in_view.mass), outside, outside);  // Eq. (9)
  reasoner_->observe(step);
  if (reference_) {
    reference_->observe(step);
    error_sum_ += std::abs(reasoner_->p_absent() - reference_->p_absent());
    ++error_steps_;
  }
  return reasoner_->stop(tau_minus_);
}

double ExistenceMonitor::p_absent() const { return reasoner_->p_absent(); }

double ExistenceMonitor::mean_error() const {
  return error_steps_ > 0 ? error_sum_ / error_steps_ : std::nan("");
}

Agent::Agent(const GridMap& map, double move_time, CellBelief belief,
             std::unique_ptr<SearchPolicy> policy, SceneSensorModel model, double tau_plus,
             std::unique_ptr<LookModel> looks)
    : map_(map),
      move_time_(move_time),
      belief_(std::move(belief)),
      policy_(std::move(policy)),
      model_(model),
      tau_plus_(tau_plus),
      looks_(looks ? std::move(looks) : std::make_unique<IndependentLooks>(model)) {
  // Room masses and the mode in O(rooms) a scene instead of O(cells) (the room bound, tau+).
  if (belief_.size() == map_.cells()) belief_.track_regions(map_.room_first_cells());
}

void Agent::merge_with(std::unique_ptr<BeliefMerge> merge,
                       std::unique_ptr<MergeFeedback> feedback) {
  if (merge && !feedback) throw std::invalid_argument("agent: a belief merge needs its feedback");
  merge_ = std::move(merge);
  feedback_ = std::move(feedback);
  merged_stale_ = true;
  // Taken now rather than at the first decision, so that a fed-back merge starts from the
  // prior's merge whichever question the robot is asked first.
  decision_belief();
}

// The merge is O(N) with a log and an exp per cell; it is taken once per belief change, not
// once for the tau+ check and again for the next plan. Once per change is also what makes a
// fed-back merge compound once per step, not once per question.
const CellBelief& Agent::decision_belief() {
  if (!merge_) return belief_;
  if (merged_stale_) {
    merged_.emplace(merge_->merge(belief_));
    merged_->track_regions(map_.room_first_cells());  // as belief_, for the policy's room bound
    feedback_->taken(belief_, *merged_);
  }
  merged_stale_ = false;
  return *merged_;
}

int Agent::next_viewpoint(int robot_cell, double time_left) {
  SearchContext context{.map = map_,
                        .belief = decision_belief(),
                        .model = model_,
                        .robot_cell = robot_cell,
                        .move_time = move_time_,
                        .looks = looks_.get(),
                        .tau_plus = tau_plus_,
                        .time_left = time_left};
  if (existence_) {
    context.p_absent = existence_->p_absent();
    context.tau_minus = existence_->tau_minus();
  }
  return policy_->next_scene(context);
}

Agent::Verdict Agent::observe(const SceneReport& report) {
  const auto& fov = map_.field_of_view(report.viewpoint);
  if (fov.size() > 16) throw std::invalid_argument("agent: field of view larger than 16 cells");
  double visibility[16], inside[16];
  looks_->visibilities(report.viewpoint, fov, std::span<double>(visibility, fov.size()));
  for (size_t j = 0; j < fov.size(); ++j)
    inside[j] = model_.likelihood(visibility[j], report.present);
  const std::span<const double> likelihoods(inside, fov.size());
  const double outside = model_.outside_likelihood(report.present);
  const bool give_up = existence_ && existence_->observe(belief_, fov, likelihoods, outside);
  belief_.observe(fov, likelihoods, outside);  // Eq. (6)
  looks_->observe(report.viewpoint, fov, report.present);
  merged_stale_ = true;
  if (reviser_) reviser_->sensed(report);
  const CellBelief& deciding = decision_belief();
  const int mode = deciding.mode();
  if (deciding.probability(mode) > tau_plus_) {
    claimed_ = mode;
    return Verdict::claim;
  }
  if (give_up) return Verdict::give_up;
  // The claim rule's own confidence, turned round: a robot more than tau+ sure that no looks
  // could justify a claim stops looking (only a look model with cells it cannot tell apart
  // says so).
  if (looks_->claimable_below(deciding, tau_plus_, 1 - tau_plus_)) return Verdict::settle;
  return Verdict::search_on;
}

bool Agent::revise(int revision) {
  std::optional<Eigen::VectorXd> prior = reviser_->revise(revision);
  if (!prior) return false;
  if (reviser_->discards_observations()) belief_.discard_observations();
  belief_.set_prior(*prior);  // Eq. (7)
  merged_stale_ = true;
  return true;
}

int Agent::best_guess() { return decision_belief().mode(); }

int Agent::best_guess_unchanged() const {
  if (!merge_) return belief_.mode();
  if (!merged_stale_) return merged_->mode();
  return CellBelief(merge_->merge(belief_)).mode();
}

double Agent::p_absent() const { return existence_ ? existence_->p_absent() : std::nan(""); }

double Agent::existence_error() const {
  return existence_ ? existence_->mean_error() : std::nan("");
}

}  // namespace aspomdp
