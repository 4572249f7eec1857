#include "experiments/strategy.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/base/text.hpp"
#include "experiments/strategies/builtin.hpp"

namespace aspomdp {

const nlohmann::json& StrategyOptions::value(const std::string& name) const {
  if (!values_.contains(name))
    throw std::logic_error("strategy option \"" + name + "\" was not declared");
  return values_[name];
}

namespace {

std::vector<Strategy>& registry() {
  static std::vector<Strategy> all = builtin_strategies();
  return all;
}

bool accepts(const Strategy& s, const std::string& option) {
  return std::any_of(s.options.begin(), s.options.end(),
                     [&](const OptionSpec& o) { return o.name == option; });
}

// Why `strategy` refuses `option`, worded from the strategies that do take it.
std::string scope_problem(const Strategy& strategy, const std::string& option, bool cli) {
  std::vector<std::string> takers;
  bool every_search_strategy = true;
  for (const Strategy& s : strategies()) {
    if (accepts(s, option)) takers.push_back(s.name);
    if (s.searches && !accepts(s, option)) every_search_strategy = false;
  }
  if (!strategy.searches && every_search_strategy) {
    return "applies to the search strategies; " + strategy.name + " does not search";
  }
  if (takers.size() == 1)
    return cli ? "applies to --strategy " + takers[0] + " only"
               : "applies to the " + takers[0] + " strategy only";
  return (cli ? "applies to --strategy " : "applies to the strategies ") + join(takers);
}

}  // namespace

const std::vector<Strategy>& strategies() { return registry(); }

void register_strategy(Strategy strategy) {
  for (const Strategy& s : registry()) {
    if (s.name == strategy.name)
      throw std::logic_error("strategy \"" + s.name + "\" is registered twice");
  }
  registry().push_back(std::move(strategy));
}

std::vector<std::string> strategy_names() { return names_of(strategies()); }

const Strategy& find_strategy(const std::string& name) {
  return find_named(strategies(), name, "strategy");
}

std::vector<std::string> option_names() {
  std::vector<std::string> names;
  for (const Strategy& s : strategies()) {
    for (const OptionSpec& o : s.options) {
      if (std::find(names.begin(), names.end(), o.name) == names.end()) names.push_back(o.name);
    }
  }
  return names;
}

StrategyOptions strategy_options(const Strategy& strategy, const nlohmann::json& given,
                                 const std::function<std::string(const std::string&)>& label,
                                 bool cli) {
  nlohmann::json values = nlohmann::json::object();
  for (const auto& [name, value] : given.items()) {
    if (!accepts(strategy, name)) {
      const std::vector<std::string> known = option_names();
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        throw InputError(label(name) + ": not an option of any strategy" +
                         did_you_mean(name, known) + "; " + strategy.name + " takes: " + [&] {
                           std::vector<std::string> own;
                           for (const OptionSpec& o : strategy.options) own.push_back(o.name);
                           return own.empty() ? std::string("none") : join(own);
                         }());
      }
      throw InputError(label(name) + " " + scope_problem(strategy, name, cli));
    }
  }
  for (const OptionSpec& o : strategy.options) {
    const nlohmann::json& value = given.contains(o.name) ? given[o.name] : o.fallback;
    const std::string problem = o.check ? o.check(value) : "";
    if (!problem.empty()) throw InputError(label(o.name) + ": " + problem);
    values[o.name] = value;
  }
  for (const OptionSpec& o : strategy.options) {
    const std::string problem = o.check_together ? o.check_together(values[o.name], values) : "";
    if (!problem.empty()) throw InputError(label(o.name) + ": " + problem);
  }
  return StrategyOptions(std::move(values));
}

std::string strategy_table_markdown(const std::vector<Strategy>& list) {
  std::string out = "| name | options | what |\n|---|---|---|\n";
  for (const Strategy& s : list) {
    std::vector<std::string> options;
    for (const OptionSpec& o : s.options) options.push_back("`" + o.name + "`");
    out += "| `" + s.name + "` | " + (options.empty() ? "" : join(options)) + " | " +
           s.description + " |\n";
  }
  return out;
}

}  // namespace aspomdp
