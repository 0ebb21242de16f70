#include "sph/reference/mirror_domain.hpp"

#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "sph/reference/cpu_engine.hpp"

namespace sph::reference {

namespace {

/// How a particle field transforms under a reflection (symmetry.hpp).
struct FieldRole {
  enum Kind { scalar, coordinate, vector, tensor } kind = scalar;
  int i = -1, j = -1;  ///< the component's axes (0 x, 1 y, 2 z)
};

/// The role of every field CpuEngine::for_each_particle_field names. A field without one is a
/// logic error: a new field must say how it mirrors.
FieldRole role_of(std::string_view name) {
  using K = FieldRole::Kind;
  static const std::map<std::string_view, FieldRole> roles = {
      {"x", {K::coordinate, 0}}, {"y", {K::coordinate, 1}}, {"z", {K::coordinate, 2}},
      {"vx", {K::vector, 0}}, {"vy", {K::vector, 1}}, {"vz", {K::vector, 2}},
      {"ax", {K::vector, 0}}, {"ay", {K::vector, 1}}, {"az", {K::vector, 2}},
      {"body_rx", {K::vector, 0}}, {"body_ry", {K::vector, 1}}, {"body_rz", {K::vector, 2}},
      {"sxx", {K::tensor, 0, 0}}, {"syy", {K::tensor, 1, 1}}, {"szz", {K::tensor, 2, 2}},
      {"sxy", {K::tensor, 0, 1}}, {"syz", {K::tensor, 1, 2}}, {"sxz", {K::tensor, 0, 2}},
      {"rxx", {K::tensor, 0, 0}}, {"ryy", {K::tensor, 1, 1}}, {"rzz", {K::tensor, 2, 2}},
      {"rxy", {K::tensor, 0, 1}}, {"ryz", {K::tensor, 1, 2}}, {"rxz", {K::tensor, 0, 2}},
      {"mass", {}}, {"density", {}}, {"plastic_strain", {}}, {"kind", {}}, {"body_id", {}}, {"id", {}}};
  const auto it = roles.find(name);
  if (it == roles.end())
    throw std::logic_error("MirrorDomain: no mirror rule for the particle field '" + std::string(name) + "'");
  return it->second;
}

/// v[to] = the mirror image across `mask` of v[from] (to == from: in place).
template <class T>
void mirror_entry(std::vector<T>& v, std::size_t to, std::size_t from, const FieldRole& role, MirrorMask mask,
                  const MirrorPlanes<double>& planes) {
  if constexpr (std::is_same_v<T, double>) {
    const double value = v[from];
    switch (role.kind) {
      case FieldRole::coordinate:
        v[to] = role.i == 0 && (mask & kMirrorX)   ? 2.0 * planes.x0 - value
                : role.i == 1 && (mask & kMirrorY) ? 2.0 * planes.y0 - value
                                                   : value;
        break;
      case FieldRole::vector: v[to] = mirror_axis_sign(role.i, mask) * value; break;
      case FieldRole::tensor: v[to] = mirror_sign(role.i, role.j, mask) * value; break;
      case FieldRole::scalar: v[to] = value; break;
    }
  } else {
    v[to] = v[from];
  }
}

}  // namespace

void MirrorDomain::migrate(CpuEngine& engine) {
  const ParticleSet& p = engine.particles();
  const std::size_t owned = engine.owned_count();
  std::vector<std::pair<std::size_t, MirrorMask>> crossed;
  for (std::size_t i = 0; i < owned; ++i) {
    if (p.kind[i] != static_cast<std::uint8_t>(ParticleKind::soil)) continue;
    const MirrorMask mask = static_cast<MirrorMask>((planes_.x && p.x[i] < planes_.x0 ? kMirrorX : 0) |
                                                    (planes_.y && p.y[i] < planes_.y0 ? kMirrorY : 0));
    if (mask != 0) crossed.emplace_back(i, mask);
  }
  if (crossed.empty()) return;
  engine.for_each_particle_field([&](const char* name, auto& v) {
    const FieldRole role = role_of(name);
    for (const auto& [i, mask] : crossed) mirror_entry(v, i, i, role, mask, planes_);
  });
  folded_ += static_cast<std::int64_t>(crossed.size());
}

void MirrorDomain::build_halo(CpuEngine& engine) {
  const ParticleSet& p = engine.particles();
  const std::size_t owned = engine.owned_count();
  const double radius = engine.search_radius();
  sources_.clear();
  masks_.clear();
  for (MirrorMask mask : {kMirrorX, kMirrorY, kMirrorXY}) {
    if (((mask & kMirrorX) && !planes_.x) || ((mask & kMirrorY) && !planes_.y)) continue;
    for (std::size_t i = 0; i < owned; ++i) {
      const bool near_x = p.x[i] - planes_.x0 < radius, near_y = p.y[i] - planes_.y0 < radius;
      if (((mask & kMirrorX) == 0 || near_x) && ((mask & kMirrorY) == 0 || near_y)) {
        sources_.push_back(static_cast<std::uint32_t>(i));
        masks_.push_back(mask);
      }
    }
  }
  engine.resize_particles(owned + sources_.size(), owned);
  engine.for_each_particle_field([&](const char* name, auto& v) {
    const FieldRole role = role_of(name);
    for (std::size_t g = 0; g < sources_.size(); ++g) mirror_entry(v, owned + g, sources_[g], role, masks_[g], planes_);
  });
}

void MirrorDomain::refresh(CpuEngine& engine, HaloStage stage) {
  const std::size_t owned = engine.owned_count();
  engine.for_each_halo_field(stage, [&](const char* name, auto& v) {
    const FieldRole role = role_of(name);
    for (std::size_t g = 0; g < sources_.size(); ++g) mirror_entry(v, owned + g, sources_[g], role, masks_[g], planes_);
  });
}

void MirrorDomain::gather_state(const StateRecord& local, StateRecord& gathered) {
  gathered = local;
  gathered.set_array("mirror_source", sources_);
  gathered.set_array("mirror_mask", masks_);
  gathered.set_integer("mirror_folded", folded_);
}

StateRecord MirrorDomain::scatter_state(const StateRecord& gathered) {
  const std::size_t owned = static_cast<std::size_t>(gathered.integer("owned_count"));
  const std::size_t rows = gathered.rows_of("x");
  if (owned > rows)
    throw std::runtime_error("cannot restore the engine state from " + gathered.source + ": owned_count > particles");
  std::vector<std::uint32_t> sources = gathered.array<std::uint32_t>("mirror_source", rows - owned);
  std::vector<MirrorMask> masks = gathered.array<MirrorMask>("mirror_mask", rows - owned);
  for (std::size_t g = 0; g < sources.size(); ++g)
    if (sources[g] >= owned || masks[g] == 0 || masks[g] > kMirrorXY)
      throw std::runtime_error("cannot restore the engine state from " + gathered.source + ": mirror ghost " +
                               std::to_string(g) + " has no valid source or plane");
  const std::int64_t folded = gathered.integer("mirror_folded");
  sources_ = std::move(sources);
  masks_ = std::move(masks);
  folded_ = folded;
  StateRecord local = gathered;
  local.arrays.erase("mirror_source");
  local.arrays.erase("mirror_mask");
  local.integers.erase("mirror_folded");
  return local;
}

}  // namespace sph::reference
