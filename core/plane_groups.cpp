#include "core/plane_groups.h"

#include <cmath>
#include <unordered_map>
#include <vector>

namespace ct {

bool coplanar_same_material(const Scene& scene, uint32_t a, uint32_t b) {
  const Polygon* pa = scene.as_polygon(a);
  const Polygon* pb = scene.as_polygon(b);
  if (!pa || !pb || pa->material != pb->material) return false;
  if (std::fabs(dot(pa->normal, pb->normal)) < 1.0 - 1e-9) return false;
  const double offset = dot(pa->normal, scene.vertices[pb->first] - scene.vertices[pa->first]);
  const double scale = std::max(pa->bound_radius, pb->bound_radius);
  return std::fabs(offset) <= 1e-9 * scale;
}

namespace {

// Two unit normals with |cos| >= 1 - 1e-9, once turned the same way, differ by at most
// sqrt(2e-9) = 4.5e-5 in each component. Normals are binned on a grid of kCell per axis;
// a partner lies in the same cell, or across a cell boundary that the normal is within
// kNormalSlack of (slack above 4.5e-5 for the normals' own rounding).
constexpr double kCell = 1e-3;
constexpr double kNormalSlack = 1e-4;
// Normals are turned to face kSignDirection. Two nearly parallel normals nearly
// perpendicular to it could be turned opposite ways, so those enter with both signs.
constexpr double kAmbiguousSign = 1e-3;
const Vec3 kSignDirection = normalize(Vec3{1, 2, 3});

struct CellKey {
  uint32_t material;
  int32_t i[3];
  bool operator==(const CellKey& o) const {
    return material == o.material && i[0] == o.i[0] && i[1] == o.i[1] && i[2] == o.i[2];
  }
};

struct CellHash {
  size_t operator()(const CellKey& k) const {
    uint64_t h = k.material * 0x9E3779B97F4A7C15ull;
    for (int32_t v : k.i) h = (h ^ static_cast<uint32_t>(v)) * 0xBF58476D1CE4E5B9ull;
    return static_cast<size_t>(h ^ (h >> 31));
  }
};

class CellUnion {
 public:
  uint32_t cell(const CellKey& key) {
    const auto [it, inserted] = index_.try_emplace(key, static_cast<uint32_t>(parent_.size()));
    if (inserted) parent_.push_back(it->second);
    return it->second;
  }
  uint32_t find(uint32_t c) {
    while (parent_[c] != c) c = parent_[c] = parent_[parent_[c]];
    return c;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }
  size_t size() const { return parent_.size(); }

 private:
  std::unordered_map<CellKey, uint32_t, CellHash> index_;
  std::vector<uint32_t> parent_;
};

// Enters one orientation of a normal: its cell, united with every cell across a boundary
// the normal lies near. Returns its cell.
uint32_t enter(CellUnion& cells, uint32_t material, const Vec3& n) {
  const double c[3] = {n.x / kCell, n.y / kCell, n.z / kCell};
  CellKey key{material, {}};
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(c[a]);
    key.i[a] = static_cast<int32_t>(f);
    const double slack = kNormalSlack / kCell;
    lo[a] = c[a] - f < slack ? -1 : 0;
    hi[a] = f + 1 - c[a] < slack ? 1 : 0;
  }
  const uint32_t home = cells.cell(key);
  for (int dx = lo[0]; dx <= hi[0]; ++dx)
    for (int dy = lo[1]; dy <= hi[1]; ++dy)
      for (int dz = lo[2]; dz <= hi[2]; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const CellKey near{material, {key.i[0] + dx, key.i[1] + dy, key.i[2] + dz}};
        cells.unite(home, cells.cell(near));
      }
  return home;
}

}  // namespace

void assign_plane_groups(Scene& scene) {
  constexpr uint32_t kNone = UINT32_MAX;
  CellUnion cells;
  std::vector<uint32_t> home(scene.polygons.size(), kNone);
  for (size_t k = 0; k < scene.polygons.size(); ++k) {
    const Polygon& p = scene.polygons[k];
    const Vec3 n = p.normal;
    // A non-finite normal is parallel to nothing (coplanar_same_material's comparisons fail).
    if (!(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z))) continue;
    const double s = dot(n, kSignDirection);
    if (std::fabs(s) >= kAmbiguousSign) {
      home[k] = enter(cells, p.material, s < 0 ? -n : n);
    } else {
      home[k] = enter(cells, p.material, n);
      cells.unite(home[k], enter(cells, p.material, -n));
    }
  }
  // Groups are the connected cells that hold two polygons or more, numbered densely.
  std::vector<uint32_t> members(cells.size(), 0), group(cells.size(), kNone);
  for (uint32_t& h : home)
    if (h != kNone) ++members[h = cells.find(h)];
  uint32_t groups = 0;
  for (size_t k = 0; k < scene.polygons.size(); ++k) {
    const uint32_t h = home[k];
    uint32_t id = kNoPlaneGroup;
    if (h != kNone && members[h] >= 2) {
      if (group[h] == kNone) group[h] = groups++;
      id = group[h];
    }
    scene.polygons[k].plane_group = id;
  }
}

}  // namespace ct
