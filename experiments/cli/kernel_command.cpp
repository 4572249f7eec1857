// `aspomdp learn-kernel`: the convolutional policy kernel (core/search/kernel_policy.hpp) learned
// from the horizon planner on one small room, with the domain's learned scene model.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/search/kernel_policy.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/experiment.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "experiments/trial_runner.hpp"

namespace aspomdp::cli {

namespace {

struct LearnKernelCli {
  std::string domain = "configs/domain_paper.json";
  std::string out;
  KernelTraining training;
};

// The robot's scene model for the training: the mean over the target classes the domain's
// objects use of what calibration learns for each (a trial uses its class's own).
SceneSensorModel mean_learned_model(const DomainConfig& domain, uint64_t seed) {
  TrialContext context(domain, seed);
  SceneSensorModel mean{.true_positive = 0,
                        .false_positive = 0,
                        .scene_time = 0,
                        .visibility = {.edge = 0, .diagonal = 0}};
  int classes = 0;
  for (int c = 0; c < static_cast<int>(domain.kb.classes.size()); ++c) {
    bool used = false;
    for (const auto& o : domain.kb.objects) used |= o.cls == c;
    if (!used) continue;
    const SceneSensorModel& m = context.calibration(c).model;
    mean.true_positive += m.true_positive;
    mean.false_positive += m.false_positive;
    mean.scene_time += m.scene_time;
    mean.visibility.edge += m.visibility.edge;
    mean.visibility.diagonal += m.visibility.diagonal;
    ++classes;
  }
  mean.true_positive /= classes;
  mean.false_positive /= classes;
  mean.scene_time /= classes;
  mean.visibility.edge /= classes;
  mean.visibility.diagonal /= classes;
  return mean;
}

int learn_kernel(LearnKernelCli& o) {
  if (o.training.horizon < 1 || o.training.horizon > LookaheadPolicy::kMaxHorizon) {
    throw InputError("--horizon must lie in [1, 4]");
  }
  if (o.training.radius < 0 || o.training.radius > 10)
    throw InputError("--radius must lie in [0, 10]");
  if (o.training.beliefs < 10) throw InputError("--beliefs must be at least 10");
  if (o.training.room_width < 1 || o.training.room_height < 1 ||
      o.training.room_width * o.training.room_height > 64) {
    throw InputError(
        "--room-width times --room-height must lie in [1, 64] (the planner is exact there)");
  }
  const DomainConfig domain = load_domain(o.domain);
  OutputFile file(o.out, domain.files);  // refused before the training, not after
  KernelTraining& t = o.training;
  t.model = mean_learned_model(domain, t.seed);
  t.move_time = domain.world.move_time;
  const KernelFit fit = fit_policy_kernel(t);
  PolicyKernel kernel = fit.kernel;
  kernel.provenance = {
      {"command", "aspomdp learn-kernel --domain " + o.domain + " --horizon " +
                      std::to_string(t.horizon) + " --radius " + std::to_string(t.radius) +
                      " --beliefs " + std::to_string(t.beliefs) + " --seed " +
                      std::to_string(t.seed) + " --out " + o.out},
      {"planner",
       {{"policy", "lookahead"}, {"horizon", t.horizon}, {"width", "every cell (exact)"}}},
      {"region", {{"width", t.room_width}, {"height", t.room_height}}},
      {"scene_model",
       {{"true_positive", t.model.true_positive},
        {"false_positive", t.model.false_positive},
        {"scene_time", t.model.scene_time},
        {"move_time", t.move_time},
        {"fov_edge", t.model.visibility.edge},
        {"fov_diagonal", t.model.visibility.diagonal}}},
      {"beliefs",
       {{"training", t.beliefs},
        {"held_out", t.beliefs},
        {"max_observations", t.max_observations}}},
      {"fit",
       {{"log_likelihood_per_belief", fit.log_likelihood},
        {"training_agreement", fit.training_agreement},
        {"held_out_agreement", fit.held_out_agreement},
        {"held_out_value_share", fit.held_out_value_share},
        {"one_step_held_out_agreement", fit.one_step_agreement},
        {"one_step_held_out_value_share", fit.one_step_value_share}}},
      {"revision", git_revision()}};
  const std::string text = kernel.to_json().dump(2) + "\n";
  file.write(text);
  file.commit();
  std::cout << "learned a radius-" << t.radius << " kernel from the horizon-" << t.horizon
            << " planner on " << t.beliefs << " beliefs: log-likelihood " << fit.log_likelihood
            << " a belief; it takes"
               " the planner's choice on "
            << 100 * fit.training_agreement << " % of training and " << 100 * fit.held_out_agreement
            << " % of held-out beliefs, " << 100 * fit.held_out_value_share
            << " % of its plan rate (the one-step policy: " << 100 * fit.one_step_agreement
            << " %, " << 100 * fit.one_step_value_share << " %) -> " << o.out << "\n";
  return 0;
}

}  // namespace

void add_kernel_command(CLI::App& app, Runner& run) {
  auto options = std::make_shared<LearnKernelCli>();
  CLI::App* command = app.add_subcommand("learn-kernel",
                                         "learn the convolutional policy kernel from the horizon "
                                         "planner on a small room (§III-B, ref. [28])");
  command
      ->add_option("--domain", options->domain,
                   "domain whose learned scene model, speed and field of view to use")
      ->capture_default_str();
  command
      ->add_option("--out", options->out,
                   "kernel file to write (configs/policy_kernel.json is the built-in one)")
      ->required();
  command->add_option("--horizon", options->training.horizon, "the planner's horizon")
      ->capture_default_str();
  command->add_option("--radius", options->training.radius, "kernel radius in cells")
      ->capture_default_str();
  command
      ->add_option("--beliefs", options->training.beliefs,
                   "training beliefs (as many again are held out)")
      ->capture_default_str();
  command->add_option("--seed", options->training.seed, "seed of the beliefs and the calibration")
      ->capture_default_str()
      ->check(unsigned_64());
  command->add_option("--room-width", options->training.room_width, "training room width")
      ->capture_default_str();
  command->add_option("--room-height", options->training.room_height, "training room height")
      ->capture_default_str();
  command->callback([&run, options] { run = [options] { return learn_kernel(*options); }; });
}

}  // namespace aspomdp::cli
