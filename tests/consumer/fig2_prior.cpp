// The paper's Fig. 2 worked example through the installed library: the answer set of the KB
// file given on the command line, and the printer's prior over rooms (Eq. 2-5).
#include <cstdio>

#include "core/kb/kb_spec.hpp"
#include "core/kb/knowledge_base.hpp"
#include "core/kb/prior.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fig2_prior KB.json\n");
    return 2;
  }
  const aspomdp::KbSpec kb = aspomdp::load_kb(argv[1]);
  aspomdp::MultiShotKnowledgeBase solver(kb);
  const aspomdp::asp::AnswerSet answer = solver.answer(aspomdp::initial_query(kb));
  const aspomdp::RoomPrior prior = aspomdp::room_prior(
      kb.classes, aspomdp::count_objects_by_room(kb, answer), kb.classes.find("printer"));
  std::printf("alpha");
  for (double a : prior.alpha) std::printf(" %.3f", a);
  std::printf("\nprior");
  for (double p : prior.prior) std::printf(" %.3f", p);
  std::printf("\n");
  return 0;
}
