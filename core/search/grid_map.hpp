// The robot's map: rooms as rectangles of cells on one global grid, doors joining cells of
// neighbouring rooms. The robot learns this map (paper §IV-B); it is not ground truth about
// objects, so it lives in core.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace aspomdp {

struct RoomRect {
  std::string name;
  int x = 0, y = 0;           // lower-left cell on the global grid
  int width = 1, height = 1;  // in cells
};

// A door joins two edge-adjacent cells (given by global grid coordinates) of different rooms.
struct Door {
  int ax = 0, ay = 0, bx = 0, by = 0;
};

// One cell of the field of view of a scene. How well the target would be seen there is not the
// map's business: the world's perception (sim/perception.hpp) decides it, and the robot's
// sensor model (core/search/belief.hpp) holds what it learned about it, by ring.
struct FovCell {
  int cell = 0;
  int ring = 0;  // 0 centre, 1 edge neighbour, 2 corner neighbour
};

class WalkTable;

class GridMap {
 public:
  GridMap() = default;
  // Throws std::invalid_argument when rooms overlap, a door joins cells that are not
  // neighbours in different rooms, or some room cannot be reached from another.
  GridMap(std::vector<RoomRect> rooms, const std::vector<Door>& doors);

  int cells() const { return static_cast<int>(cell_room_.size()); }
  int rooms() const { return static_cast<int>(rooms_.size()); }
  // A room index that is not a room throws InputError. Cell indices (the planners' inner loops)
  // are not checked: take them from this map.
  const RoomRect& room(int r) const { return rooms_[checked_room(r)]; }
  int room_of(int cell) const { return cell_room_[cell]; }
  const std::vector<int>& cells_of_room(int r) const {
    return room_cells_[checked_room(r)];
  }                                           // row by row from (x, y)
  std::vector<int> room_first_cells() const;  // each room's first cell: rooms are contiguous ranges
  int cell_x(int cell) const { return cell_x_[cell]; }
  int cell_y(int cell) const { return cell_y_[cell]; }
  int cell_at(int x, int y) const;  // -1 outside every room

  // Walking distance in cells (4-connected moves inside rooms, plus doors), from `from` to
  // every cell: one breadth-first search, O(cells).
  void distances_from(int from, std::vector<int>& out) const;
  // The walking distance between two cells, O(doors of their two rooms) (see DistancesFrom).
  int distance(int from, int to) const;
  // Every walk at once (WalkTable), built on the first call and then shared, read-only, by every
  // thread and every copy of this map; null on maps too large for it (use DistancesFrom).
  const WalkTable* walk_table() const;
  // Manhattan distance from `cell` to the nearest cell of `room`: a lower bound on the walk.
  int distance_to_room_at_least(int cell, int room) const;
  // Straight-line distance between cell centres, in cells: the localisation error.
  double euclidean(int a, int b) const;
  // The largest straight-line distance between two cells: the error of a missed target.
  double diameter() const { return diameter_; }

  // The scene seen from viewpoint `centre`: the centre and its 8 neighbours in the same room.
  const std::vector<FovCell>& field_of_view(int centre) const { return fov_[centre]; }
  // The ring of `cell` in that scene (0 centre, 1 edge, 2 corner), or -1 when out of view:
  // the same test without walking the list.
  int ring_in_view(int centre, int cell) const {
    if (cell_room_[cell] != cell_room_[centre]) return -1;
    const int dx = std::abs(cell_x_[cell] - cell_x_[centre]),
              dy = std::abs(cell_y_[cell] - cell_y_[centre]);
    return dx > 1 || dy > 1 ? -1 : dx + dy;
  }

 private:
  size_t checked_room(int r) const {
    if (r < 0 || r >= rooms()) refuse_room(r);
    return static_cast<size_t>(r);
  }
  [[noreturn]] void refuse_room(int r) const;
  void lay_out_cells();
  void connect_cells(const std::vector<Door>& doors);
  void check_reachable() const;
  void measure_diameter();
  void build_fields_of_view();
  void build_door_distances();
  int manhattan(int a, int b) const {
    return std::abs(cell_x_[a] - cell_x_[b]) + std::abs(cell_y_[a] - cell_y_[b]);
  }
  bool has_door_table() const { return !door_distance_.empty() || door_cells_.empty(); }
  int between_doors(int a, int b) const {
    return door_distance_[static_cast<size_t>(a) * door_cells_.size() + b];
  }
  friend class DistancesFrom;

  std::vector<RoomRect> rooms_;
  std::vector<int> cell_room_, cell_x_, cell_y_;
  std::vector<std::vector<int>> room_cells_;
  std::vector<std::vector<int>> neighbours_;  // walking graph
  std::vector<std::vector<FovCell>> fov_;
  double diameter_ = 0;
  int min_x_ = 0, min_y_ = 0, grid_width_ = 0, grid_height_ = 0;
  std::vector<int> cell_index_;  // global grid -> cell, -1 outside rooms
  // Door cells (a cell with a door to another room, listed once), the door cells of each room
  // (as indices into door_cells_), and the walking distance between every two door cells
  // (row-major; left empty on maps where the table would be too large to build).
  std::vector<int> door_cells_;
  std::vector<std::vector<int>> room_doors_;
  std::vector<int> door_distance_;
  struct LazyWalkTable;
  std::shared_ptr<LazyWalkTable> walks_;  // null on maps past WalkTable::kMaxCells
};

// The walk between every two cells, and from every cell to the nearest cell of every room, as
// the breadth-first search finds them. POUCT's greedy rollouts ask for hundreds of millions of
// walks a run, and each from DistancesFrom is a loop over a room's doors; from here it is one
// load. Entries are 16 bits (a map this small has no longer walk) so that the paper's and the
// office's tables (20 and 115 KB) stay in the core's cache.
class WalkTable {
 public:
  // 2048^2 walks are 8 MiB (the rooms' nearest cells at most 16 MiB more, on a floor of 1 x 1
  // rooms) and a tenth of a second to build; past that the memory costs more than it saves.
  static constexpr int kMaxCells = 2048;
  explicit WalkTable(const GridMap& map);
  // The walk from `cell` to each cell, by cell index.
  std::span<const uint16_t> from(int cell) const {
    return {walk_.data() + static_cast<size_t>(cell) * cells_, static_cast<size_t>(cells_)};
  }
  int walk(int from, int to) const { return walk_[static_cast<size_t>(from) * cells_ + to]; }
  // The cell of `room` nearest to `from` (the lowest among equals) and the walk to it.
  struct Nearest {
    uint16_t cell, walk;
  };
  Nearest nearest(int from, int room) const {
    return nearest_[static_cast<size_t>(from) * rooms_ + room];
  }

 private:
  int cells_ = 0, rooms_ = 0;
  std::vector<uint16_t> walk_;    // row-major, from x to
  std::vector<Nearest> nearest_;  // row-major, from x room
};

// Walking distances from one cell, each O(doors of the target's room). Rooms are rectangles,
// so inside one the walk is the Manhattan distance (a lower bound on any walk, hence the
// shortest). A walk into another room enters it for the last time through one of its door
// cells and goes straight from there, and the walk to that door cell leaves the start room
// first through one of its own: the door-to-door table does the rest. reset() is O(1) (a walk
// to a door cell is taken when first needed); on maps without the table it falls back to one
// breadth-first search.
class DistancesFrom {
 public:
  void reset(const GridMap& map, int from);
  int to(int cell) const;
  // The walk to the nearest cell of `room` (a lower bound, its Manhattan distance, on maps
  // without the door table).
  int to_room(int room) const;
  // Where walks into `room` come from: to(c) = min over portals of base + |x - c.x| + |y - c.y|
  // for every cell c of the room. False (and none) on maps without the door table.
  struct Portal {
    int x, y, base;
  };
  bool portals(int room, std::vector<Portal>& out) const;

 private:
  int to_door(int door) const;  // the walk to door cell `door`, computed once per reset

  const GridMap* map_ = nullptr;
  int from_ = 0;
  mutable std::vector<int> to_door_;  // walk to each door cell, valid where stamped
  mutable std::vector<uint32_t> stamp_of_;
  uint32_t stamp_ = 0;
  std::vector<int> all_;  // without the table: the walk to every cell
};

// A row of equal rooms joined by a door in the middle of each shared wall (the paper's
// simulated domain, §IV-A); used by tests and benchmarks to build maps of any size.
GridMap row_of_rooms(const std::vector<std::string>& names, int width, int height);

}  // namespace aspomdp
