#include "core/search/grid_map.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "core/base/input_error.hpp"

namespace aspomdp {

void GridMap::refuse_room(int r) const {
  throw InputError("room index " + std::to_string(r) + " is not a room of the map (0.." +
                   std::to_string(rooms()) + " - 1)");
}

GridMap::GridMap(std::vector<RoomRect> rooms, const std::vector<Door>& doors)
    : rooms_(std::move(rooms)) {
  if (rooms_.empty()) throw std::invalid_argument("map: no rooms");
  lay_out_cells();
  connect_cells(doors);
  check_reachable();
  measure_diameter();
  build_fields_of_view();
  build_door_distances();
  if (cells() <= WalkTable::kMaxCells) walks_ = std::make_shared<LazyWalkTable>();
}

// Built on first use, not with the map: most maps (the tests' thousands of random floors, every
// run of the one-step policy) never ask for it.
struct GridMap::LazyWalkTable {
  std::once_flag built;
  std::unique_ptr<const WalkTable> table;
};

const WalkTable* GridMap::walk_table() const {
  if (!walks_) return nullptr;
  std::call_once(walks_->built, [&] { walks_->table = std::make_unique<const WalkTable>(*this); });
  return walks_->table.get();
}

WalkTable::WalkTable(const GridMap& map) : cells_(map.cells()), rooms_(map.rooms()) {
  const auto n = static_cast<size_t>(cells_);
  walk_.resize(n * n);
  nearest_.resize(n * static_cast<size_t>(rooms_));
  std::vector<int> walks;
  for (int from = 0; from < cells_; ++from) {
    map.distances_from(from, walks);
    std::copy(walks.begin(), walks.end(), walk_.begin() + static_cast<std::ptrdiff_t>(from * n));
    for (int room = 0; room < rooms_; ++room) {
      Nearest best{0, std::numeric_limits<uint16_t>::max()};
      for (int c : map.cells_of_room(room)) {
        if (walks[static_cast<size_t>(c)] < best.walk)
          best = {static_cast<uint16_t>(c), static_cast<uint16_t>(walks[static_cast<size_t>(c)])};
      }
      nearest_[static_cast<size_t>(from) * rooms_ + room] = best;
    }
  }
}

// Cells numbered room by room, each room row by row from its corner.
void GridMap::lay_out_cells() {
  int max_x = std::numeric_limits<int>::min(), max_y = max_x;
  min_x_ = min_y_ = std::numeric_limits<int>::max();
  for (const RoomRect& r : rooms_) {
    if (r.width < 1 || r.height < 1) {
      throw std::invalid_argument("map: room \"" + r.name + "\" must be at least 1x1 cells");
    }
    min_x_ = std::min(min_x_, r.x);
    min_y_ = std::min(min_y_, r.y);
    max_x = std::max(max_x, r.x + r.width);
    max_y = std::max(max_y, r.y + r.height);
  }
  grid_width_ = max_x - min_x_;
  grid_height_ = max_y - min_y_;
  // The lookup grid spans the rooms' bounding box: rooms far apart would make it huge.
  constexpr double max_grid_cells = 1e7;
  if (static_cast<double>(grid_width_) * grid_height_ > max_grid_cells) {
    throw std::invalid_argument(
        "map: the rooms span " + std::to_string(grid_width_) + " x " +
        std::to_string(grid_height_) +
        " cells, more than the 10^7 this map allows; place the rooms closer together");
  }
  cell_index_.assign(static_cast<size_t>(grid_width_) * grid_height_, -1);
  room_cells_.assign(rooms_.size(), {});
  for (size_t r = 0; r < rooms_.size(); ++r) {
    const RoomRect& room = rooms_[r];
    for (int y = room.y; y < room.y + room.height; ++y) {
      for (int x = room.x; x < room.x + room.width; ++x) {
        int& slot = cell_index_[static_cast<size_t>(y - min_y_) * grid_width_ + (x - min_x_)];
        if (slot >= 0) {
          throw std::invalid_argument("map: rooms \"" + rooms_[cell_room_[slot]].name +
                                      "\" and \"" + room.name + "\" overlap at cell (" +
                                      std::to_string(x) + ", " + std::to_string(y) + ")");
        }
        slot = static_cast<int>(cell_room_.size());
        room_cells_[r].push_back(slot);
        cell_room_.push_back(static_cast<int>(r));
        cell_x_.push_back(x);
        cell_y_.push_back(y);
      }
    }
  }
}

// Moves: to an edge neighbour in the same room, or through a door.
void GridMap::connect_cells(const std::vector<Door>& doors) {
  const int n = cells();
  neighbours_.assign(n, {});
  for (int c = 0; c < n; ++c) {
    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int other = cell_at(cell_x_[c] + dx[d], cell_y_[c] + dy[d]);
      if (other >= 0 && cell_room_[other] == cell_room_[c]) neighbours_[c].push_back(other);
    }
  }
  for (const Door& door : doors) {
    const int a = cell_at(door.ax, door.ay), b = cell_at(door.bx, door.by);
    const std::string where = "map: door (" + std::to_string(door.ax) + "," +
                              std::to_string(door.ay) + ")-(" + std::to_string(door.bx) + "," +
                              std::to_string(door.by) + ")";
    if (a < 0 || b < 0)
      throw std::invalid_argument(where + ": a door cell lies outside every room");
    if (std::abs(door.ax - door.bx) + std::abs(door.ay - door.by) != 1) {
      throw std::invalid_argument(where + ": door cells must share an edge");
    }
    if (cell_room_[a] == cell_room_[b])
      throw std::invalid_argument(where + ": both cells are in one room");
    neighbours_[a].push_back(b);
    neighbours_[b].push_back(a);
  }
}

void GridMap::check_reachable() const {
  std::vector<int> reach;
  distances_from(0, reach);
  for (int c = 0; c < cells(); ++c) {
    if (reach[c] < 0) {
      throw std::invalid_argument("map: room \"" + rooms_[cell_room_[c]].name +
                                  "\" cannot be reached from room \"" + rooms_[cell_room_[0]].name +
                                  "\" (add a door)");
    }
  }
}

// Extreme cells lie on the bounding box's corners, but rooms need not fill it: check all cells
// against the four corner-most ones (O(N)).
void GridMap::measure_diameter() {
  const int n = cells();
  for (int corner = 0; corner < 4; ++corner) {
    int best = 0;
    for (int c = 1; c < n; ++c) {
      const int sx = (corner & 1) ? 1 : -1, sy = (corner & 2) ? 1 : -1;
      if (sx * cell_x_[c] + sy * cell_y_[c] > sx * cell_x_[best] + sy * cell_y_[best]) best = c;
    }
    for (int c = 0; c < n; ++c) diameter_ = std::max(diameter_, euclidean(best, c));
  }
}

// A scene covers its cell and the 8 around it that lie in the same room.
void GridMap::build_fields_of_view() {
  const int n = cells();
  fov_.assign(n, {});
  for (int c = 0; c < n; ++c) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int other = cell_at(cell_x_[c] + dx, cell_y_[c] + dy);
        if (other < 0) continue;
        const int ring = ring_in_view(c, other);
        if (ring >= 0) fov_[c].push_back({other, ring});
      }
    }
  }
}

namespace {

// Every node's distance to every other over `edges` (per node: (node, length)), one Dijkstra a
// source, row-major; unreachable pairs keep INT_MAX.
std::vector<int> all_shortest_paths(const std::vector<std::vector<std::pair<int, int>>>& edges) {
  const size_t k = edges.size();
  std::vector<int> table(k * k, std::numeric_limits<int>::max());
  using Entry = std::pair<int, int>;  // (distance, node)
  std::vector<Entry> heap;
  for (size_t source = 0; source < k; ++source) {
    int* row = &table[source * k];
    row[source] = 0;
    heap.assign(1, {0, static_cast<int>(source)});
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<>());
      const auto [d, a] = heap.back();
      heap.pop_back();
      if (d > row[a]) continue;
      for (const auto& [b, length] : edges[static_cast<size_t>(a)]) {
        if (d + length >= row[b]) continue;
        row[b] = d + length;
        heap.emplace_back(row[b], b);
        std::push_heap(heap.begin(), heap.end(), std::greater<>());
      }
    }
  }
  return table;
}

}  // namespace

// The door graph: its nodes are the door cells, joined through each door (one step) and,
// within each room, to one another by their Manhattan distance; one Dijkstra per door cell
// gives the table, at a cost that does not grow with the rooms' areas. The table has
// (door cells)^2 entries: past 16 million (64 MB) the map goes without, and DistancesFrom
// searches the cells instead.
void GridMap::build_door_distances() {
  const int n = cells();
  std::vector<int> slot(static_cast<size_t>(n), -1);
  room_doors_.assign(rooms_.size(), {});
  std::vector<std::vector<std::pair<int, int>>> edges;  // per door cell: (door cell, length)
  for (int c = 0; c < n; ++c) {
    for (int next : neighbours_[c]) {
      if (cell_room_[next] == cell_room_[c] || slot[c] >= 0) continue;
      slot[c] = static_cast<int>(door_cells_.size());
      room_doors_[cell_room_[c]].push_back(slot[c]);
      door_cells_.push_back(c);
    }
  }
  const size_t k = door_cells_.size();
  if (static_cast<double>(k) * static_cast<double>(k) > 16e6) return;
  edges.resize(k);
  for (size_t a = 0; a < k; ++a) {
    const int c = door_cells_[a];
    for (int next : neighbours_[c]) {
      if (cell_room_[next] != cell_room_[c]) edges[a].emplace_back(slot[next], 1);
    }
    for (int b : room_doors_[cell_room_[c]]) {
      if (b != static_cast<int>(a)) edges[a].emplace_back(b, manhattan(c, door_cells_[b]));
    }
  }
  door_distance_ = all_shortest_paths(edges);
}

int GridMap::distance(int from, int to) const {
  const int a = cell_room_[from], b = cell_room_[to];
  if (a == b) return manhattan(from, to);
  if (!has_door_table()) {
    std::vector<int> d;
    distances_from(from, d);
    return d[to];
  }
  int best = std::numeric_limits<int>::max();
  for (int exit : room_doors_[a]) {
    const int out = manhattan(from, door_cells_[exit]);
    for (int entry : room_doors_[b]) {
      best = std::min(best, out + between_doors(exit, entry) + manhattan(door_cells_[entry], to));
    }
  }
  return best;
}

int GridMap::distance_to_room_at_least(int cell, int room) const {
  const RoomRect& r = rooms_[room];
  const int x = cell_x_[cell], y = cell_y_[cell];
  const int dx = std::max({0, r.x - x, x - (r.x + r.width - 1)});
  const int dy = std::max({0, r.y - y, y - (r.y + r.height - 1)});
  return dx + dy;
}

void DistancesFrom::reset(const GridMap& map, int from) {
  map_ = &map;
  from_ = from;
  if (!map.has_door_table()) {
    map.distances_from(from, all_);
    return;
  }
  // The walks to door cells are taken when first asked for: a pruned scan asks for few.
  if (to_door_.size() != map.door_cells_.size() || ++stamp_ == 0) {
    to_door_.assign(map.door_cells_.size(), 0);
    stamp_of_.assign(map.door_cells_.size(), 0);
    stamp_ = 1;
  }
}

int DistancesFrom::to_door(int door) const {
  const auto d = static_cast<size_t>(door);
  if (stamp_of_[d] == stamp_) return to_door_[d];
  const GridMap& map = *map_;
  int best = std::numeric_limits<int>::max();
  for (int exit : map.room_doors_[map.cell_room_[from_]]) {
    best =
        std::min(best, map.manhattan(from_, map.door_cells_[exit]) + map.between_doors(exit, door));
  }
  stamp_of_[d] = stamp_;
  return to_door_[d] = best;
}

int DistancesFrom::to_room(int room) const {
  const GridMap& map = *map_;
  if (!map.has_door_table() || room == map.cell_room_[from_])
    return map.distance_to_room_at_least(from_, room);
  int best = std::numeric_limits<int>::max();
  for (int entry : map.room_doors_[room]) best = std::min(best, to_door(entry));
  return best;
}

bool DistancesFrom::portals(int room, std::vector<Portal>& out) const {
  const GridMap& map = *map_;
  out.clear();
  if (!map.has_door_table()) return false;
  if (room == map.cell_room_[from_]) {
    out.push_back({map.cell_x_[from_], map.cell_y_[from_], 0});
    return true;
  }
  for (int entry : map.room_doors_[room]) {
    const int cell = map.door_cells_[entry];
    out.push_back({map.cell_x_[cell], map.cell_y_[cell], to_door(entry)});
  }
  return true;
}

int DistancesFrom::to(int cell) const {
  const GridMap& map = *map_;
  if (!map.has_door_table()) return all_[static_cast<size_t>(cell)];
  const int room = map.cell_room_[cell];
  if (room == map.cell_room_[from_]) return map.manhattan(from_, cell);
  int best = std::numeric_limits<int>::max();
  for (int entry : map.room_doors_[room])
    best = std::min(best, to_door(entry) + map.manhattan(map.door_cells_[entry], cell));
  return best;
}

std::vector<int> GridMap::room_first_cells() const {
  std::vector<int> first;
  for (const auto& cells : room_cells_) first.push_back(cells.front());
  return first;
}

int GridMap::cell_at(int x, int y) const {
  if (x < min_x_ || y < min_y_ || x >= min_x_ + grid_width_ || y >= min_y_ + grid_height_)
    return -1;
  return cell_index_[static_cast<size_t>(y - min_y_) * grid_width_ + (x - min_x_)];
}

void GridMap::distances_from(int from, std::vector<int>& out) const {
  out.assign(cell_room_.size(), -1);
  std::vector<int> queue;
  queue.reserve(cell_room_.size());
  queue.push_back(from);
  out[from] = 0;
  for (size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    for (int next : neighbours_[c]) {
      if (out[next] < 0) {
        out[next] = out[c] + 1;
        queue.push_back(next);
      }
    }
  }
}

double GridMap::euclidean(int a, int b) const {
  const double dx = cell_x_[a] - cell_x_[b], dy = cell_y_[a] - cell_y_[b];
  return std::sqrt(dx * dx + dy * dy);
}

GridMap row_of_rooms(const std::vector<std::string>& names, int width, int height) {
  std::vector<RoomRect> rooms;
  std::vector<Door> doors;
  for (size_t i = 0; i < names.size(); ++i) {
    rooms.push_back({names[i], static_cast<int>(i) * width, 0, width, height});
    if (i > 0) {
      const int x = static_cast<int>(i) * width;
      doors.push_back({x - 1, height / 2, x, height / 2});
    }
  }
  return GridMap(std::move(rooms), doors);
}

}  // namespace aspomdp
