// A libFuzzer target for the three input parsers: the first byte picks the parser,
// the rest is the file's text.
//   0: a KB file, then its unique answer set through clingo (multi-shot), as `answer-set` does;
//   1: a domain file (its "kb" resolved in the configs folder, as the shipped domains do);
//   2: an experiment file, its sweep expanded and validated, as `run` does before any trial;
//   3: a KB's ASP program, in a folder kb/ beside a file and a FIFO it may not reach: once the
//      include check (core/kb/program_file.hpp) accepts it, clingo's own parser reads it, and a
//      file clingo reads that the check did not find is a finding (a FIFO it reaches, a hang).
// A refusal (InputError, KbError) is the expected way out for bad input; any other exception,
// a crash, a sanitizer report, a leak or a hang is a finding. scripts/fuzz builds and runs it.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string_view>

#include "core/agent/kb_prior.hpp"
#include "core/kb/asp.hpp"
#include "core/kb/kb_spec.hpp"
#include "core/kb/knowledge_base.hpp"
#include "core/kb/program_file.hpp"
#include "experiments/experiment.hpp"
#include "sim/domain.hpp"

namespace {

const std::filesystem::path configs_dir = ASPOMDP_CONFIGS_DIR;

// <tmp>/kb/ with in.lp and sub/in.lp; beside it outside.lp and a FIFO; made once per process.
const std::filesystem::path& sandbox() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("aspomdp_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d / "kb" / "sub");
    std::ofstream(d / "kb" / "in.lp") << "inside.\n";
    std::ofstream(d / "kb" / "sub" / "in.lp") << "inside_sub.\n#include \"../in.lp\".\n";
    std::ofstream(d / "outside.lp") << "outside.\n";
    ::mkfifo((d / "fifo").c_str(), 0600);
    return d;
  }();
  return dir;
}

void check_program_against_clingo(std::string_view text) {
  namespace fs = std::filesystem;
  const fs::path kb = sandbox() / "kb", main = kb / "main.lp";
  std::ofstream(main, std::ios::binary | std::ios::trunc) << text;
  std::vector<std::string> found = {fs::canonical(main).string()};
  for (const fs::path& f : aspomdp::check_program(main, {kb, false, "fuzz"}))
    found.push_back(fs::canonical(f).string());
  for (const std::string& read : aspomdp::asp::files_clingo_reads(main.string())) {
    std::error_code ec;
    const std::string real = fs::canonical(read, ec).string();
    if (std::find(found.begin(), found.end(), real) == found.end()) {
      std::fprintf(stderr, "clingo read %s, which the include check did not find\n", read.c_str());
      std::abort();
    }
  }
}

void parse_one(uint8_t which, std::string_view text) {
  using namespace aspomdp;
  switch (which % 4) {
    case 0: {
      KbSpec spec = parse_kb_text(text, "fuzz_kb.json", configs_dir);
      MultiShotKnowledgeBase kb(spec);
      kb.answer(initial_query(spec, true));
      break;
    }
    case 1:
      parse_domain(parse_json_text(text, "fuzz_domain.json"), "fuzz_domain.json", configs_dir);
      break;
    case 3:
      check_program_against_clingo(text);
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
