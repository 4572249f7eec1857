// Building blocks the strategy files share: option specs and the composition of a searching
// robot from its roles.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "experiments/strategy.hpp"

namespace aspomdp {

OptionSpec boolean_option(const std::string& name, bool fallback, const std::string& doc);
OptionSpec number_option(const std::string& name, double fallback, double low, double high,
                         const std::string& doc);
// One of `choices`; `kind` names them in errors ("unknown prior \"x\"").
OptionSpec choice_option(const std::string& name, const std::string& fallback,
                         const std::vector<std::string>& choices, const std::string& kind,
                         const std::string& doc);
OptionSpec defaults_option();       // "defaults": reason with the KB's default rules
OptionSpec metareasoning_option();  // "metareasoning": an approach of core/scene/metareasoning.hpp
OptionSpec exclusions_option();     // "exclusions": negative knowledge zeroes a room's support
OptionSpec integer_option(const std::string& name, int fallback, int low, int high,
                          const std::string& doc);

std::vector<double> uniform_rooms(int rooms);

// A searching robot: its belief starts from `cell_prior` (any positive weights), it picks
// scenes with `policy`, and, when the "metareasoning" option names an approach that can give
// up, an existence monitor with (Eq. 8) alpha' = the history's alpha + kb_evidence if
// `uses_kb` and the answer set places an instance of the target's class from what the robot
// was told (not by a default), beta' = the history's beta.
std::unique_ptr<Agent> search_agent(const StrategyInputs& in, const Eigen::VectorXd& cell_prior,
                                    std::unique_ptr<SearchPolicy> policy, bool uses_kb);

}  // namespace aspomdp
