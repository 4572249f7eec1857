// One trial as `aspomdp trial` runs it (experiments/trial_request.hpp).
#include "experiments/trial_request.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/base/text.hpp"
#include "experiments/experiment.hpp"
#include "experiments/run_bounds.hpp"
#include "experiments/trial_runner.hpp"

namespace aspomdp {

namespace {

int parse_start(const DomainConfig& domain, const std::string& text) {
  int x = 0, y = 0;
  char comma = 0;
  std::istringstream in(text);
  if (!(in >> x >> comma >> y) || comma != ',' || !in.eof()) {
    throw InputError("--start \"" + text + "\": expected x,y (cell coordinates)");
  }
  const int cell = domain.map.cell_at(x, y);
  if (cell < 0) throw InputError("--start " + text + ": outside the map of " + domain.source);
  return cell;
}

nlohmann::json cell_json(const DomainConfig& d, int cell) {
  if (cell < 0) return nullptr;
  return {{"index", cell},
          {"x", d.map.cell_x(cell)},
          {"y", d.map.cell_y(cell)},
          {"room", d.kb.rooms[static_cast<size_t>(d.map.room_of(cell))]}};
}

// The strategy's options from the command line: the shorthand flags and --option name=value
// (a value that reads as JSON -- true, 0.5 -- is taken as such, anything else as text).
StrategyOptions cli_strategy_options(const TrialRequest& o, const Strategy& strategy) {
  nlohmann::json given = nlohmann::json::object();
  std::map<std::string, std::string> flag_of = {{"defaults", "--no-defaults"}};
  if (o.no_defaults) given["defaults"] = false;
  if (o.exclusions) {
    given["exclusions"] = true;
    flag_of["exclusions"] = "--exclusions";
  }
  if (!o.metareasoning.empty()) given["metareasoning"] = o.metareasoning;
  if (!o.prior.empty()) given["prior"] = o.prior;
  for (const std::string& assignment : o.options) {
    const size_t eq = assignment.find('=');
    if (eq == std::string::npos)
      throw InputError("--option " + assignment + ": expected name=value");
    const std::string name = assignment.substr(0, eq), text = assignment.substr(eq + 1);
    const nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
    given[name] = value.is_discarded() ? nlohmann::json(text) : value;
    flag_of[name] = "--option " + name;
  }
  return strategy_options(
      strategy, given,
      [&](const std::string& name) { return flag_of.count(name) ? flag_of[name] : "--" + name; },
      true);
}

// --set takes anything a row of an experiment has, so that any trial of a run can be rerun
// alone: a strategy option (as --option), target_classes (names joined by | or ,), or an
// experiment parameter. The name is checked before the value.
TrialRequest route_sets(TrialRequest o) {
  std::vector<std::string> parameters;
  const std::vector<std::string> options = option_names();
  for (const std::string& assignment : o.sets) {
    const size_t eq = assignment.find('=');
    if (eq == std::string::npos) throw InputError("--set " + assignment + ": expected key=value");
    const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
    if (std::find(options.begin(), options.end(), key) != options.end()) {
      o.options.push_back(assignment);
    } else if (key == "target_classes") {
      for (const std::string& name : split(value, "|,")) o.target_classes.push_back(name);
    } else {
      std::vector<std::string> known = parameter_names();
      known.insert(known.end(), options.begin(), options.end());
      known.push_back("target_classes");
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        throw InputError("--set: unknown parameter \"" + key + "\"" + did_you_mean(key, known) +
                         " (--set takes parameters, strategy options and target_classes)");
      }
      parameters.push_back(assignment);
    }
  }
  o.sets = parameters;
  return o;
}

TrialSettings cli_trial_settings(const TrialRequest& o, DomainConfig& domain) {
  PointSettings point;
  set_parameter_flag(point, "knowledge", o.knowledge, "--knowledge");
  set_parameter_flag(point, "p_target_absent", o.p_absent, "--p-absent");
  for (const std::string& assignment : o.sets) {
    const auto [key, value] = parse_assignment(assignment);
    set_parameter(point, key, value, "--set");  // refuses unknown names, with a suggestion
  }
  const std::string conflict = settings_conflict(point.trial);
  if (!conflict.empty()) throw InputError("--set: " + conflict);
  apply_domain_parameters(point, domain);
  TrialSettings settings = point.trial;
  for (const std::string& name : o.target_classes)
    settings.target_classes.push_back(domain.kb.require_class(name, "--target-class"));
  if (!o.start.empty()) settings.start_cell = parse_start(domain, o.start);
  return settings;
}

nlohmann::json trace_line(const DomainConfig& d, const TraceEvent& e, bool with_belief) {
  nlohmann::json top = nlohmann::json::array();
  for (const auto& [cell, p] : e.top) top.push_back({cell, p});
  nlohmann::json line = {
      {"t", e.time}, {"event", e.kind}, {"cell", e.cell}, {"entropy", e.entropy}, {"top", top}};
  if (e.cell >= 0) line["room"] = d.kb.rooms[static_cast<size_t>(d.map.room_of(e.cell))];
  if (e.present >= 0) line["present"] = e.present == 1;
  if (e.kind == "kb_revision") {
    nlohmann::json committed = nlohmann::json::array();
    for (const auto& [object, room] : e.committed) {
      committed.push_back(
          {d.kb.objects[static_cast<size_t>(object)].name, d.kb.rooms[static_cast<size_t>(room)]});
    }
    line["committed"] = committed;
  }
  if (with_belief) {
    std::vector<double> belief(static_cast<size_t>(e.belief->size()));
    for (int c = 0; c < e.belief->size(); ++c)
      belief[static_cast<size_t>(c)] = e.belief->probability(c);
    line["belief"] = belief;
    line["p_absent"] =
        std::isnan(e.p_absent) ? nlohmann::json(nullptr) : nlohmann::json(e.p_absent);
    if (e.result) {  // what a drawing of the search marks: the truth and the claim
      line["true_cell"] =
          e.result->true_cell >= 0 ? nlohmann::json(e.result->true_cell) : nlohmann::json(nullptr);
      line["reported_cell"] = e.result->reported_cell >= 0 ? nlohmann::json(e.result->reported_cell)
                                                           : nlohmann::json(nullptr);
      line["terminated_by"] = to_string(e.result->terminated_by);
    }
  }
  return line;
}

nlohmann::json record_json(const TrialRequest& o, const DomainConfig& domain,
                           const TrialSettings& settings, const StrategyOptions& options,
                           const TrialRecord& record) {
  const TrialResult& r = record.result;
  const World& w = record.world;
  const int target = w.searched_object;
  const Calibration& c = record.calibration;
  return {
      {"strategy", o.strategy},
      {"options", options.values()},
      {"metareasoning",
       options.has("metareasoning") ? options.values()["metareasoning"] : nlohmann::json()},
      {"seed", o.seed},
      {"trial", o.trial},
      {"knowledge", settings.knowledge},
      {"defaults", record.defaults_used},
      {"target", domain.kb.objects[static_cast<size_t>(target)].name},
      {"target_class", domain.kb.classes.name(w.target_class)},
      {"target_present", r.target_present},
      {"found", metric_value(record, "found") == 1},
      {"claimed_present", metric_value(record, "claimed_present") == 1},
      {"revisions", r.revisions},
      {"top1_correct", record.top1_correct},
      {"top2_correct", record.top2_correct},
      {"start_cell", cell_json(domain, w.start_cell)},
      {"true_cell", cell_json(domain, r.true_cell)},
      {"reported_cell", cell_json(domain, r.reported_cell)},
      {"error_cells",
       std::isnan(r.error_cells) ? nlohmann::json(nullptr) : nlohmann::json(r.error_cells)},
      {"accuracy", r.accuracy},
      {"time", r.time},
      {"events", r.events},
      {"scenes", r.scenes},
      {"terminated_by", to_string(r.terminated_by)},
      {"room_prior", record.room_prior},
      {"calibration",
       {{"true_positive", c.model.true_positive},
        {"false_positive", c.model.false_positive},
        {"scene_time", c.model.scene_time},
        {"visibility",
         {{"edge", c.model.visibility.edge}, {"diagonal", c.model.visibility.diagonal}}},
        {"camera_radius", c.model.camera_radius},
        {"scenes", c.scenes}}},
      // The history model's draws: the class's existence rate and the robot's record.
      {"history", settings.history_domains < 0 ? nlohmann::json(nullptr)
                                               : nlohmann::json{{"searches", w.history.searches},
                                                                {"found", w.history.found},
                                                                {"rate", w.history.rate}}}};
}

// What the trial gave clingo: the KB file's classes, defaults and rules, with the rooms the
// simulated world told the robot (the file's own among them), and the target's room unknown.
nlohmann::json kb_view(const DomainConfig& domain, const TrialRecord& record,
                       const StrategyOptions& options) {
  const KbSpec& kb = domain.kb;
  nlohmann::json observations = nlohmann::json::array();
  for (int o : record.world.known_objects) {
    const int room = domain.map.room_of(record.world.object_cell[static_cast<size_t>(o)]);
    observations.push_back("obs(in(" + kb.objects[static_cast<size_t>(o)].name + "," +
                           kb.rooms[static_cast<size_t>(room)] + "),1)");
  }
  nlohmann::json from_file = nlohmann::json::array();
  for (int o : record.world.known_objects) {
    if (domain.world.kb_facts.given[static_cast<size_t>(o)])
      from_file.push_back(kb.objects[static_cast<size_t>(o)].name);
  }
  nlohmann::json programs = nlohmann::json::array();
  for (const auto& p : kb.programs) programs.push_back(p.string());
  return {{"kb", kb.source},
          {"programs", programs},
          {"steps", 1},
          {"use_defaults", options.has("defaults") && options.flag("defaults")},
          {"observations", observations},
          {"rooms_given_by_kb", from_file},
          {"target_unknown", kb.objects[static_cast<size_t>(record.world.searched_object)].name}};
}

}  // namespace

nlohmann::json run_trial_request(
    const TrialRequest& given, const std::function<void(const nlohmann::json&)>& trace,
    const std::function<void(const std::vector<std::filesystem::path>& inputs)>& loaded) {
  const TrialRequest o = route_sets(given);
  const Strategy& strategy = find_strategy(o.strategy);
  const StrategyOptions options = cli_strategy_options(o, strategy);
  DomainConfig domain = load_domain(o.config);
  refuse_beyond_memory_limit(trial_memory(options, domain.map.cells()), o.config, "the trial",
                             "choose a smaller search, or --memory-limit GB to allow more");
  if (loaded) {
    std::vector<std::filesystem::path> inputs = domain.files;
    if (options.has("kernel_file") && !options.text("kernel_file").empty())
      inputs.emplace_back(options.text("kernel_file"));
    loaded(inputs);
  }
  const TrialSettings settings = cli_trial_settings(o, domain);
  TraceSink sink;
  if (o.trace_belief && !trace) throw InputError("--trace-belief needs --trace FILE");
  // The start line is for drawings: a plain trace stays as it was.
  if (trace) {
    sink = [&](const TraceEvent& e) {
      if (e.kind != "start") return trace(trace_line(domain, e, o.trace_belief));
      if (!o.trace_belief) return;
      // Which trial this is, so that two traces drawn as a pair can be checked to be one, and
      // the thresholds it stops at, which a drawing of it shows.
      nlohmann::json line = trace_line(domain, e, true);
      line["seed"] = o.seed;
      line["trial"] = o.trial;
      line["strategy"] = o.strategy;
      line["tau_plus"] = e.tau_plus;
      line["tau_minus"] = settings.tau_minus;
      trace(line);
    };
  }
  TrialContext context(domain, o.seed);
  const TrialRecord record =
      context.run(strategy, options, o.trial, settings, sink ? &sink : nullptr);
  nlohmann::json out = record_json(o, domain, settings, options, record);
  if (o.kb_view) out["kb_view"] = kb_view(domain, record, options);
  return out;
}

}  // namespace aspomdp
