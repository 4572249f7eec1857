// Random floors for the map and policy tests.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "core/search/grid_map.hpp"

namespace aspomdp::testing {

// A random floor: a grid of rooms with random column widths and row heights, joined by a
// random spanning tree of doors plus a few extra doors (so some walks have a choice of route).
inline GridMap random_floor(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> size(1, 6), count(1, 4);
  const int columns = count(rng), rows = count(rng);
  std::vector<int> width(columns), height(rows), x0(columns + 1, 0), y0(rows + 1, 0);
  for (int i = 0; i < columns; ++i) x0[i + 1] = x0[i] + (width[i] = size(rng));
  for (int j = 0; j < rows; ++j) y0[j + 1] = y0[j] + (height[j] = size(rng));
  std::vector<RoomRect> rooms;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i)
      rooms.push_back({"r" + std::to_string(rooms.size()), x0[i], y0[j], width[i], height[j]});
  auto door_between = [&](int i, int j, bool east) {
    if (east) {
      const int y = y0[j] + static_cast<int>(rng() % height[j]);
      return Door{x0[i + 1] - 1, y, x0[i + 1], y};
    }
    const int x = x0[i] + static_cast<int>(rng() % width[i]);
    return Door{x, y0[j + 1] - 1, x, y0[j + 1]};
  };
  std::vector<Door> doors;
  // Spanning tree: every room after the first joins the one to its west or south.
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      if (i == 0 && j == 0) continue;
      const bool west = i > 0 && (j == 0 || rng() % 2 == 0);
      doors.push_back(west ? door_between(i - 1, j, true) : door_between(i, j - 1, false));
    }
  }
  for (int extra = 0; extra < 3; ++extra) {
    const int i = static_cast<int>(rng() % columns), j = static_cast<int>(rng() % rows);
    if (i + 1 < columns) doors.push_back(door_between(i, j, true));
    if (j + 1 < rows) doors.push_back(door_between(i, j, false));
  }
  return GridMap(std::move(rooms), doors);
}

}  // namespace aspomdp::testing
