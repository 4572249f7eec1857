// What `aspomdp prior` and `aspomdp answer-set` compute, for the CLI and the Python module
// alike: a knowledge base file queried through clingo, as the JSON `--json` prints.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aspomdp {

struct KbRequest {
  std::string kb_path;
  std::vector<std::string> extra_programs;  // .lp files added to the KB's own
  bool no_defaults = false;
  bool fresh = false;       // a new clingo control (the reference path) instead of multi-shot
  bool exclusions = false;  // prior only
  std::string filter;       // answer-set only: keep literals containing this text
};

// {"rooms", "alpha", "prior", "prior_mixed", "answer_set_size", "target", "epsilon",
//  "defaults", "excluded"}; bad input throws InputError or KbError with the CLI's message.
nlohmann::json prior_report(const KbRequest& request, const std::string& target, double epsilon);
// {"answer_set": [literals, sorted], "size"}.
nlohmann::json answer_set_report(const KbRequest& request);

}  // namespace aspomdp
