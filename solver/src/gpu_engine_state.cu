// The GPU engine's checkpoints (save_state, restore_state) and the watchdog's report.
#include "gpu_engine_t.cuh"

namespace sph::solver::detail {

template <class Real>
void GpuEngineT<Real>::report_unstable() {
  ParticleSet host;
  copy_particles(host);  // the owned particles only, when decomposed
  if (!decomposed()) core_.report_unstable(host, scene_, nullptr);
  core_.report_unstable(host, scene_, [this](const InstabilityReport& local) {
    return options_.domain->agree_on_instability(local);
  });
}

// The engine part of the state (EngineState::data), in the device's storage order and number
// type: the seven packed 4-vectors (position high words and mass, velocity and density, stress
// and R, acceleration and accumulated plastic strain, position low words and pass A's density),
// tags, ids, the cell key of each particle from the last sort with the grid's dims, search radius
// and cell size (restored as they were, the cell table is rebuilt from the keys: the candidates of
// every particle and their order are those of the saving engine), the displacement bound since the
// last sort (the next sort comes at the same step), and the soil's maxima of the last pass B (the
// next dt); the common part (EngineCore::save) carries the pair terms' powers.
// R, pass A's density and the sort's order and scratch buffers are recomputed before being read.
//
// A subdomain of a decomposed run saves its owned particles only (no ghosts, no cell keys) and
// the same scalars; the domain gathers every subdomain's part into one record. Restored, the
// subdomain re-sorts at its first step, which redistributes the particles and rebuilds the
// ghosts: the continued run is the same physics but not bit-identical to the uninterrupted one
// (its sorts, hence its neighbour order and float32 sums, come at other steps).
template <class Real>
void GpuEngineT<Real>::save_state(EngineState& out) {
  static_assert(sizeof(Real4<Real>) == 4 * sizeof(Real), "packed 4-vectors");
  out = core_.save(*this);
  StateRecord local;
  StateRecord& r = decomposed() ? local : out.data;
  save_particles(r);
  r.set_real("search_radius_m", search_radius_);
  r.set_real("cell_size_m", cell_size_);
  r.set_real("displacement_bound_m", displacement_bound_);
  r.set_real("soil_speed_max_m_s", soil_speed_max_);
  r.set_real("soil_accel_max_m_s2", soil_accel_max_);
  r.set_integer("first_body_id", first_body_id_);
  r.set_integer("sorts", phases_.sorts);
  r.set_real("option_skin_ratio", options_.skin_ratio);
  r.set_integer("option_cells_per_search_radius", options_.cells_per_search_radius);
  r.set_integer("option_sort_by_octant", options_.sort_by_octant ? 1 : 0);
  r.set_integer("option_strain_rate_loop", static_cast<int>(options_.strain_rate_loop));
  r.set_integer("option_force_loop", static_cast<int>(options_.force_loop));
  r.set_integer("option_track_wall_reaction", options_.track_wall_reaction ? 1 : 0);
  if (decomposed()) options_.domain->gather_state(local, out.data);
}

namespace {
/// The entries of `all` at the device indices `at`, in that order.
template <class T>
std::vector<T> gather_at(const std::vector<T>& all, const std::vector<std::size_t>& at) {
  std::vector<T> out(at.size());
  for (std::size_t k = 0; k < at.size(); ++k) out[k] = all[at[k]];
  return out;
}
}  // namespace

template <class Real>
void GpuEngineT<Real>::save_particles(StateRecord& r) {
  const OwnedParticles owned = download_owned();
  if (!decomposed()) {
    std::vector<Real4<Real>> h(n_);
    for (auto [name, buffer] : fields4()) {
      buffer->download(h.data(), n_);
      r.set_array(name, reinterpret_cast<const Real*>(h.data()), n_, 4);
    }
    r.set_array("tag", owned.tag);
    std::vector<std::uint32_t> u(n_);
    keys_[sorted_key_buffer_].download(u.data(), n_);
    r.set_array("cell_key", u);
    r.set_array("id", owned.id);
    for (int a = 0; a < 3; ++a) r.set_integer(std::string("cell_dims_") + "xyz"[a], dims_[a]);
    if (mirrored()) {
      // The mirror ghosts (their tags say which they are) and where each one's source sits.
      r.set_integer("owned_count", static_cast<std::int64_t>(owned_));
      std::vector<std::uint32_t> source_at(mirror_ghosts_), ghost_at(mirror_ghosts_);
      std::vector<MirrorMask> masks(mirror_ghosts_);
      if (mirror_ghosts_ > 0) {
        mirror_source_at_.download(source_at.data(), mirror_ghosts_);
        mirror_ghost_at_.download(ghost_at.data(), mirror_ghosts_);
        mirror_mask_.download(masks.data(), mirror_ghosts_);
      }
      r.set_array("mirror_source_at", source_at);
      r.set_array("mirror_ghost_at", ghost_at);
      r.set_array("mirror_mask", masks);
    }
    return;
  }
  std::vector<Real4<Real>> h(n_);
  for (auto [name, buffer] : fields4()) {
    buffer->download(h.data(), n_);
    const std::vector<Real4<Real>> owned_values = gather_at(h, owned.at);
    r.set_array(name, reinterpret_cast<const Real*>(owned_values.data()), owned.at.size(), 4);
  }
  r.set_array("tag", gather_at(owned.tag, owned.at));
  r.set_array("id", gather_at(owned.id, owned.at));
  r.set_integer("owned_count", static_cast<std::int64_t>(owned.at.size()));
}

template <class Real>
void GpuEngineT<Real>::restore_state(const EngineState& s) {
  require_compatible(s, name(), precision(), particle_count(), core_.bodies().size());
  EngineCore::require_same_decomposition(s, decomposed());
  // A subdomain's part of the gathered record (the domain takes its own state from it).
  const StateRecord local = decomposed() ? options_.domain->scatter_state(s.data) : StateRecord{};
  const StateRecord& r = decomposed() ? local : s.data;
  // With symmetry planes the saved count of ghosts is the saving engine's.
  const std::size_t n = decomposed() ? static_cast<std::size_t>(r.integer("owned_count"))
                        : mirrored() ? r.rows_of("position_mass")
                                     : n_;
  const std::size_t owned = decomposed() || mirrored() ? static_cast<std::size_t>(r.integer("owned_count")) : n;
  if (owned > n) throw std::runtime_error("cannot restore the engine state from " + r.source + ": owned_count > particles");
  std::vector<std::uint32_t> mirror_source_at, mirror_ghost_at;
  std::vector<MirrorMask> mirror_masks;
  if (mirrored()) {
    mirror_source_at = r.array<std::uint32_t>("mirror_source_at", n - owned);
    mirror_ghost_at = r.array<std::uint32_t>("mirror_ghost_at", n - owned);
    mirror_masks = r.array<MirrorMask>("mirror_mask", n - owned);
    for (std::size_t g = 0; g < n - owned; ++g)
      if (mirror_source_at[g] >= n || mirror_ghost_at[g] >= n || mirror_masks[g] == 0 || mirror_masks[g] > kMirrorXY)
        throw std::runtime_error("cannot restore the engine state from " + r.source + ": mirror ghost " +
                                 std::to_string(g) + " has no valid source, place or plane");
  }
  if (r.real("option_skin_ratio") != options_.skin_ratio ||
      r.integer("option_cells_per_search_radius") != options_.cells_per_search_radius ||
      r.integer("option_sort_by_octant") != (options_.sort_by_octant ? 1 : 0) ||
      r.integer("option_strain_rate_loop") != static_cast<int>(options_.strain_rate_loop) ||
      r.integer("option_force_loop") != static_cast<int>(options_.force_loop) ||
      r.integer("option_track_wall_reaction") != (options_.track_wall_reaction ? 1 : 0))
    throw std::runtime_error("cannot restore the engine state from " + r.source +
                             ": it was saved with other GPU engine options (cells, sort, loops or wall reactions)");
  if (r.integer("first_body_id") != static_cast<std::int64_t>(first_body_id_))
    throw std::runtime_error("cannot restore the engine state from " + r.source +
                             ": its body particles were generated differently");
  // Everything is read and checked on the host before the device is touched.
  std::vector<std::vector<Real4<Real>>> h;
  for (auto [name, buffer] : fields4()) {
    (void)buffer;
    h.emplace_back(n);
    r.get_array(name, reinterpret_cast<Real*>(h.back().data()), n, 4);
  }
  std::vector<std::uint32_t> tags = r.array<std::uint32_t>("tag", n);
  const std::vector<std::int32_t> ids = r.array<std::int32_t>("id", n);
  std::vector<std::uint32_t> keys;
  int dims[3] = {1, 1, 1};
  std::size_t cells = 1;
  if (!decomposed()) {
    keys = r.array<std::uint32_t>("cell_key", n);
    for (int a = 0; a < 3; ++a) {
      const std::int64_t d = r.integer(std::string("cell_dims_") + "xyz"[a]);
      if (d < 1 || d > 0x7FFFFFF0) throw std::runtime_error(r.source + ": cell_dims out of range");
      dims[a] = static_cast<int>(d);
      cells *= static_cast<std::size_t>(d);
    }
    if (cells > (0x7FFFFFF0u >> octant_bits())) throw std::runtime_error(r.source + ": too many cells");
    for (std::uint32_t k : keys)
      if ((k >> octant_bits()) >= cells) throw std::runtime_error(r.source + ": a cell key lies outside the grid");
    if (mirrored()) {
      std::size_t ghosts = 0;
      for (std::uint32_t t : tags) ghosts += tag_is_ghost(t) ? 1 : 0;
      if (ghosts != n - owned)
        throw std::runtime_error("cannot restore the engine state from " + r.source + ": " + std::to_string(ghosts) +
                                 " particles tagged as mirror ghosts, owned_count says " + std::to_string(n - owned));
      // Each ghost in one place, tagged a ghost, its source not, its planes the scene's.
      std::vector<bool> placed(n, false);
      const MirrorMask planes_mask = static_cast<MirrorMask>((planes_.x ? kMirrorX : 0) | (planes_.y ? kMirrorY : 0));
      for (std::size_t g = 0; g < n - owned; ++g) {
        const std::uint32_t at = mirror_ghost_at[g], from = mirror_source_at[g];
        if (placed[at] || !tag_is_ghost(tags[at]) || tag_is_ghost(tags[from]) || (mirror_masks[g] & ~planes_mask) != 0)
          throw std::runtime_error("cannot restore the engine state from " + r.source + ": mirror ghost " +
                                   std::to_string(g) + " does not fit this run's particles or planes");
        placed[at] = true;
      }
      ensure_capacity(n);
      n_ = n;
      owned_ = owned;
      mirror_ghosts_ = n - owned;
      auto place = [](DeviceBuffer<std::uint32_t>& d, const std::vector<std::uint32_t>& h, const char* what) {
        if (d.size() < h.size()) d.allocate(h.size() + h.size() / 4 + 64, what);
        if (!h.empty()) d.upload(h);
      };
      place(mirror_source_at_, mirror_source_at, "mirror source positions");
      place(mirror_ghost_at_, mirror_ghost_at, "mirror ghost positions");
      if (mirror_mask_.size() < mirror_masks.size()) mirror_mask_.allocate(mirror_masks.size() + 64, "mirror planes");
      if (!mirror_masks.empty()) mirror_mask_.upload(mirror_masks);
    }
  } else {
    for (std::uint32_t& t : tags) t = with_ghost_flag(t, false);
    ensure_capacity(n);
    n_ = owned_ = n;
  }

  std::size_t k = 0;
  for (auto [name, buffer] : fields4()) {
    (void)name;
    buffer->upload(h[k++]);
  }
  tag_.upload(tags);
  id_.upload(ids);
  if (!decomposed()) {
    keys_[0].upload(keys);
    sorted_key_buffer_ = 0;
    for (int a = 0; a < 3; ++a) dims_[a] = dims[a];
    if (cell_begin_.size() < cells + 1) cell_begin_.allocate(cells + 1, "cell table");
    cell_begin_kernel<<<blocks_for(n_ + 1, 256), 256>>>(keys_[0].get(), static_cast<std::uint32_t>(n_),
                                                        static_cast<std::uint32_t>(cells), octant_bits(),
                                                        cell_begin_.get());
    SPH_CUDA_CHECK_LAUNCH("cell_begin_kernel (restore)");
  }
  search_radius_ = r.real("search_radius_m");
  cell_size_ = r.real("cell_size_m");
  displacement_bound_ = r.real("displacement_bound_m");
  soil_speed_max_ = r.real("soil_speed_max_m_s");
  soil_accel_max_ = r.real("soil_accel_max_m_s2");
  phases_ = {};
  phases_.sorts = r.integer("sorts");
  core_.restore(s);
  upload_poses();
  // A subdomain has no ghosts and no cell table yet: its first step sorts (and redistributes).
  if (decomposed()) displacement_bound_ = 1e300;
}


template class GpuEngineT<float>;
template class GpuEngineT<double>;

}  // namespace sph::solver::detail
