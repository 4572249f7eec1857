// What a KB states as fact, which every simulated world keeps (docs/kb-and-domain.md, "What the
// world keeps and what the robot believes"): a room given for an object, the `on` stacks (a
// stack stands in one cell), and strong exceptions ("cookbooks are not in the study": no member
// of the class ever stands there). Defaults and weak exceptions are the robot's belief only: the
// world follows a default with p_default and p_cluster, and breaks it otherwise.
#pragma once

#include <vector>

#include "core/kb/kb_spec.hpp"

namespace aspomdp {

struct KbFacts {
  // Per object: the rooms its stack may stand in, ascending -- the stack's given room, or every
  // room no strong exception rules out for any member. An object on another shares its
  // support's list.
  std::vector<std::vector<int>> rooms;
  // Per class: the rooms no strong exception rules out for its members (where the world may
  // draw a cluster of that class).
  std::vector<std::vector<int>> class_rooms;
  // Per object: whether the KB gives its room (its own, or that of a member of its stack).
  std::vector<bool> given;
  // Per class: leaving the class out of a world would take an object the KB places with it
  // (one of its instances, or what stands on one), so it is never absent.
  std::vector<bool> never_absent;
};

// The object at the bottom of the stack `object` stands on (the KB refuses cycles).
int support_of(const KbSpec& kb, int object);
// Whether leaving class `cls` out of a world takes `object` with it: the object is of the class,
// or stands (through its stack) on one of its instances.
bool leaves_with(const KbSpec& kb, int cls, int object);

// Throws InputError naming the objects when the KB's facts contradict each other: two given
// rooms in one stack, a given room that a strong exception rules out, or a stack no room is
// left for.
KbFacts kb_facts(const KbSpec& kb);

}  // namespace aspomdp
