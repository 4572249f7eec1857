#include "core/search/greedy_policy.hpp"

#include <algorithm>
#include <bit>
#include <limits>

namespace aspomdp {

int GreedyPolicy::room_floor(const GridMap& map, int cell) {
  const int room = map.room_of(cell);
  int& floor = room_floor_[static_cast<size_t>(room)];
  if (floor < 0) floor = distances_.to_room(room);
  return floor;
}

void GreedyPolicy::scan(const SearchContext& context, int begin, int end, Choice& choice) {
  for (int c = begin; c < end; ++c) {
    const double p = context.belief.probability(c);
    // Equal within rounding counts as a tie, broken by distance (then by index).
    bool take = p > choice.p * (1 + 1e-12);
    int distance = -1;
    if (!take && p >= choice.p * (1 - 1e-12)) {
      if (choice.distance < 0) choice.distance = distances_.to(choice.cell);
      // The walk to c's room bounds the walk to c from below: a room no nearer than the best
      // cell holds no nearer cell. (On a flat belief nearly every cell ties.)
      if (room_floor(context.map, c) < choice.distance) {
        distance = distances_.to(c);
        take = distance < choice.distance;
      }
    }
    if (take) choice = {std::max(p, choice.p), c, distance};
  }
}

void GreedyPolicy::scan(const CellBelief& belief, std::span<const uint16_t> walk, int begin,
                        int end, Choice& choice) {
  for (int c = begin; c < end; ++c) {
    const double p = belief.probability(c);
    const int distance = walk[static_cast<size_t>(c)];
    if (p > choice.p * (1 + 1e-12) || (p >= choice.p * (1 - 1e-12) && distance < choice.distance))
      choice = {std::max(p, choice.p), c, distance};
  }
}

// The nearest cell of region r's top, the lowest among equals: when the top is the whole of a
// room, the table's; else by the top's bits.
inline WalkTable::Nearest GreedyPolicy::nearest_top(const SearchContext& context,
                                                    const WalkTable& walks, int r, int begin,
                                                    int end) {
  const GridMap& map = context.map;
  const int room = map.room_of(begin);
  if (context.belief.region_top_count(r) == end - begin &&
      map.cells_of_room(room).front() == begin && map.cells_of_room(room).back() == end - 1)
    return walks.nearest(context.robot_cell, room);
  const std::span<const uint64_t> bits = context.belief.top_bits();
  const std::span<const uint16_t> walk = walks.from(context.robot_cell);
  WalkTable::Nearest best{0, std::numeric_limits<uint16_t>::max()};
  for (int w = begin / 64; w <= (end - 1) / 64; ++w) {
    uint64_t word = bits[static_cast<size_t>(w)];
    if (w == begin / 64) word &= ~uint64_t{0} << (begin % 64);
    if (w == (end - 1) / 64) word &= ~uint64_t{0} >> (63 - (end - 1) % 64);
    for (; word != 0; word &= word - 1) {
      const int c = 64 * w + std::countr_zero(word);
      if (walk[static_cast<size_t>(c)] < best.walk)
        best = {static_cast<uint16_t>(c), walk[static_cast<size_t>(c)]};
    }
  }
  return best;
}

// Rooms are skipped as below, with the walk to a room's nearest cell as its floor. A region
// whose top stands apart (CellBelief::region_top_apart) needs only its top. Its other cells
// are below the top by more than the tolerance, so each is either passed over or beaten by the
// top's first cell, which the scan takes when it beats the choice so far; then it takes each
// nearer top cell and ends at the nearest (the lowest among equals). When the top only ties
// the choice, it takes that nearest if it is nearer than the choice. Either way the
// probability kept is the larger of the two.
int GreedyPolicy::choose_by_table(const SearchContext& context, const WalkTable& walks) {
  const CellBelief& belief = context.belief;
  const GridMap& map = context.map;
  const std::span<const uint16_t> walk = walks.from(context.robot_cell);
  Choice choice{-1, 0, walk[0]};
  if (!belief.tracks_regions()) {
    scan(belief, walk, 0, belief.size(), choice);
    return choice.cell;
  }
  const bool tops = belief.tracks_region_tops();
  const std::span<const int> begins = belief.region_begins();
  for (size_t r = 0; r < begins.size(); ++r) {
    const int end = r + 1 < begins.size() ? begins[r + 1] : belief.size();
    const double largest = belief.region_max_weight(static_cast<int>(r)) / belief.total_weight();
    if (end == begins[r] || largest < choice.p * (1 - 1e-12)) continue;
    const bool more = largest > choice.p * (1 + 1e-12);
    const int room = map.room_of(begins[r]);
    if (!more && room == map.room_of(end - 1) &&
        walks.nearest(context.robot_cell, room).walk >= choice.distance)
      continue;
    if (tops && belief.region_top_apart(static_cast<int>(r))) {
      const WalkTable::Nearest top =
          nearest_top(context, walks, static_cast<int>(r), begins[r], end);
      if (more || top.walk < choice.distance)
        choice = {std::max(largest, choice.p), top.cell, top.walk};
      continue;
    }
    scan(belief, walk, begins[r], end, choice);
  }
  return choice.cell;
}

int GreedyPolicy::next_scene(const SearchContext& context) {
  if (const WalkTable* walks = context.map.walk_table()) return choose_by_table(context, *walks);
  const CellBelief& belief = context.belief;
  distances_.reset(context.map, context.robot_cell);
  room_floor_.assign(static_cast<size_t>(context.map.rooms()), -1);
  Choice choice;
  if (!belief.tracks_regions()) {
    scan(context, 0, belief.size(), choice);
    return choice.cell;
  }
  // The scan would take no cell of a region (a room) whose largest cell is below the best so
  // far within rounding (p of any cell <= p of the largest, rounding included), nor of one
  // whose largest is no more than a tie and which is no nearer than the best: skipped whole.
  const std::span<const int> begins = belief.region_begins();
  for (size_t r = 0; r < begins.size(); ++r) {
    const int end = r + 1 < begins.size() ? begins[r + 1] : belief.size();
    const double largest = belief.region_max_weight(static_cast<int>(r)) / belief.total_weight();
    if (largest < choice.p * (1 - 1e-12)) continue;
    const bool one_room = context.map.room_of(begins[r]) == context.map.room_of(end - 1);
    if (one_room && choice.p >= 0 && largest <= choice.p * (1 + 1e-12)) {
      if (choice.distance < 0) choice.distance = distances_.to(choice.cell);
      if (room_floor(context.map, begins[r]) >= choice.distance) continue;
    }
    scan(context, begins[r], end, choice);
  }
  return choice.cell;
}

}  // namespace aspomdp
