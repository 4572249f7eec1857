#include "sim/kb_facts.hpp"

#include <string>

namespace aspomdp {

namespace {

// For each class, per room, the default whose strong exception rules the room out for the
// class's members (-1: none).
std::vector<std::vector<int>> ruled_out_by_class(const KbSpec& kb) {
  std::vector<std::vector<int>> rules(kb.classes.size(), std::vector<int>(kb.rooms.size(), -1));
  for (size_t c = 0; c < kb.classes.size(); ++c) {
    for (size_t d = 0; d < kb.defaults.size(); ++d) {
      for (int e : kb.defaults[d].strong_exceptions) {
        // member(X,E) as core/kb/rules.lp has it: X's class is E or lies below E.
        if (kb.classes.is_ancestor_or_self(e, static_cast<int>(c)))
          rules[c][static_cast<size_t>(kb.defaults[d].room)] = static_cast<int>(d);
      }
    }
  }
  return rules;
}

std::string strong_exception_text(const KbSpec& kb, int rule, int cls) {
  const DefaultRule& d = kb.defaults[static_cast<size_t>(rule)];
  return "the default for " + kb.classes.name(d.cls) + " has a strong exception: no " +
         kb.classes.name(cls) + " is in the " + kb.rooms[static_cast<size_t>(d.room)];
}

// The room the KB gives one of the stack's objects (-1: none), refusing two different ones.
int given_room(const KbSpec& kb, const std::vector<int>& stack) {
  int room = -1, by = -1;
  for (int o : stack) {
    const std::optional<int>& r = kb.objects[static_cast<size_t>(o)].room;
    if (!r) continue;
    if (room >= 0 && *r != room) {
      const auto name = [&](int x) { return kb.objects[static_cast<size_t>(x)].name; };
      throw InputError(kb.source + ": " + name(by) + " and " + name(o) +
                       " stand in one stack (\"on\"), but the KB puts " + name(by) + " in the " +
                       kb.rooms[static_cast<size_t>(room)] + " and " + name(o) + " in the " +
                       kb.rooms[static_cast<size_t>(*r)]);
    }
    room = *r;
    by = o;
  }
  return room;
}

// The rooms the stack on `support` may stand in: its given room (`given`, -1: none), or those
// no member's strong exception rules out.
std::vector<int> stack_rooms(const KbSpec& kb, const std::vector<std::vector<int>>& ruled_out,
                             int support, const std::vector<int>& stack, int given) {
  std::vector<bool> open(kb.rooms.size(), true);
  for (int o : stack) {
    const int cls = kb.objects[static_cast<size_t>(o)].cls;
    const std::vector<int>& rule = ruled_out[static_cast<size_t>(cls)];
    for (size_t r = 0; r < rule.size(); ++r) {
      if (rule[r] < 0) continue;
      open[r] = false;
      if (static_cast<int>(r) == given) {
        throw InputError(kb.source + ": the KB puts " + kb.objects[static_cast<size_t>(o)].name +
                         " in the " + kb.rooms[r] + ", but " +
                         strong_exception_text(kb, rule[r], cls));
      }
    }
  }
  if (given >= 0) return {given};
  std::vector<int> rooms;
  for (size_t r = 0; r < open.size(); ++r) {
    if (open[r]) rooms.push_back(static_cast<int>(r));
  }
  if (rooms.empty()) {
    throw InputError(kb.source + ": no room is left for " +
                     kb.objects[static_cast<size_t>(support)].name +
                     (stack.size() > 1 ? " and what stands on it" : "") +
                     ": strong exceptions rule out every room");
  }
  return rooms;
}

}  // namespace

int support_of(const KbSpec& kb, int object) {
  int at = object;
  while (kb.objects[static_cast<size_t>(at)].on) at = *kb.objects[static_cast<size_t>(at)].on;
  return at;
}

bool leaves_with(const KbSpec& kb, int cls, int object) {
  for (int at = object;; at = *kb.objects[static_cast<size_t>(at)].on) {
    if (kb.objects[static_cast<size_t>(at)].cls == cls) return true;
    if (!kb.objects[static_cast<size_t>(at)].on) return false;
  }
}

KbFacts kb_facts(const KbSpec& kb) {
  const size_t objects = kb.objects.size();
  std::vector<std::vector<int>> stacks(objects);  // indexed by the support
  for (size_t o = 0; o < objects; ++o)
    stacks[static_cast<size_t>(support_of(kb, static_cast<int>(o)))].push_back(static_cast<int>(o));
  const std::vector<std::vector<int>> ruled_out = ruled_out_by_class(kb);
  KbFacts facts;
  facts.rooms.resize(objects);
  facts.given.assign(objects, false);
  for (size_t s = 0; s < objects; ++s) {
    if (stacks[s].empty()) continue;
    const int given = given_room(kb, stacks[s]);
    const std::vector<int> rooms =
        stack_rooms(kb, ruled_out, static_cast<int>(s), stacks[s], given);
    for (int o : stacks[s]) {
      facts.rooms[static_cast<size_t>(o)] = rooms;
      facts.given[static_cast<size_t>(o)] = given >= 0;
    }
  }
  facts.never_absent.assign(kb.classes.size(), false);
  for (size_t c = 0; c < kb.classes.size(); ++c) {
    std::vector<int> rooms;
    for (size_t r = 0; r < kb.rooms.size(); ++r) {
      if (ruled_out[c][r] < 0) rooms.push_back(static_cast<int>(r));
    }
    facts.class_rooms.push_back(std::move(rooms));
    for (size_t o = 0; o < objects; ++o) {
      if (facts.given[o] && leaves_with(kb, static_cast<int>(c), static_cast<int>(o)))
        facts.never_absent[c] = true;
    }
  }
  return facts;
}

}  // namespace aspomdp
