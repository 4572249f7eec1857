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

using Label = std::function<std::string(const std::string&)>;

bool lists(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool accepts(const Strategy& s, const std::string& option) {
  return std::any_of(s.options.begin(), s.options.end(), [&](const OptionSpec& o) {
    return o.name == option || lists(o.former_names, option);
  });
}

const OptionSpec& governing(const OptionSpec& o, const nlohmann::json& given,
                            const std::string& key) {
  return o.follows ? o.follows(given, key) : o;
}

void check_value(const OptionSpec& spec, const nlohmann::json& value, const std::string& label) {
  const std::string problem = spec.check ? spec.check(value) : "";
  if (!problem.empty()) throw InputError(label + ": " + problem);
}

// Option `o` from `given`, or its default, as the spec that governs it says. A former name that
// spec does not list belongs to another spec (another search policy's option): it is checked as
// that one says and not read, as an option of a policy not chosen is.
nlohmann::json option_value(const OptionSpec& o, const nlohmann::json& given, const Label& label) {
  const OptionSpec& spec = governing(o, given, o.name);
  std::string key = given.contains(o.name) ? o.name : "";
  for (const std::string& former : o.former_names) {
    if (!given.contains(former)) continue;
    const OptionSpec& own = governing(o, given, former);
    if (&own != &spec || !lists(spec.former_names, former)) {
      check_value(own, given[former], label(former));
      continue;
    }
    if (!key.empty()) {
      throw InputError(label(former) + ": the former name of " + label(o.name) +
                       "; give one of the two");
    }
    key = former;
  }
  const nlohmann::json& value = key.empty() ? spec.fallback : given[key];
  check_value(spec, value, label(key.empty() ? o.name : key));
  return value;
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
      if (!lists(names, o.name)) names.push_back(o.name);
      for (const std::string& former : o.former_names) {
        if (!lists(names, former)) names.push_back(former);
      }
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
  for (const OptionSpec& o : strategy.options) values[o.name] = option_value(o, given, label);
  for (const OptionSpec& o : strategy.options) {
    const OptionSpec& spec = governing(o, given, o.name);
    const std::string problem =
        spec.check_together ? spec.check_together(values[o.name], values) : "";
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
