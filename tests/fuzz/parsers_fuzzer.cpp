// A libFuzzer target for the three input parsers: the first byte picks the parser,
// the rest is the file's text.
//   0: a KB file, then its unique answer set through clingo (multi-shot), as `answer-set` does;
//   1: a domain file (its "kb" resolved in the configs folder, as the shipped domains do);
//   2: an experiment file, its sweep expanded and validated, as `run` does before any trial.
// A refusal (InputError, KbError) is the expected way out for bad input; any other exception,
// a crash, a sanitizer report, a leak or a hang is a finding. scripts/fuzz builds and runs it.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "core/agent/kb_prior.hpp"
#include "core/kb/kb_spec.hpp"
#include "core/kb/knowledge_base.hpp"
#include "experiments/experiment.hpp"
#include "sim/domain.hpp"

namespace {

const std::filesystem::path configs_dir = ASPOMDP_CONFIGS_DIR;

void parse_one(uint8_t which, std::string_view text) {
  using namespace aspomdp;
  switch (which % 3) {
    case 0: {
      KbSpec spec = parse_kb_text(text, "fuzz_kb.json", configs_dir);
      MultiShotKnowledgeBase kb(spec);
      kb.answer(initial_query(spec, true));
      break;
    }
    case 1:
      parse_domain(parse_json_text(text, "fuzz_domain.json"), "fuzz_domain.json", configs_dir);
      break;
    default:
      parse_experiment(parse_json_text(text, "fuzz_experiment.json"), "fuzz_experiment.json",
                       configs_dir);
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  try {
    parse_one(data[0], std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
  } catch (const aspomdp::InputError&) {
  } catch (const aspomdp::KbError&) {
  } catch (const std::exception& e) {
    // What the CLI would report as an internal error (exit 1): a finding.
    std::fprintf(stderr, "internal error: %s\n", e.what());
    std::abort();
  }
  return 0;
}
