// The GPU engine as one subdomain of a decomposed bed (gpu_domain.hpp): what it does at a sort
// (redistribute, locate_halo), before each pass (refresh_ghosts) and after pass B
// (reduce_momentum_scalars). The exchanges go through the host: the domain (distributed/) sees
// host arrays only. Why the halo is wide enough: as for the CPU engine (distributed/README.md),
// with the engine's search radius 2h + margin for the skin (between two sorts no particle moves
// more than half the margin).
#include "gpu_engine_t.cuh"

namespace sph::solver::detail {

namespace {

static_assert(sizeof(std::array<float, 4>) == sizeof(Real4<float>) &&
                  sizeof(std::array<double, 4>) == sizeof(Real4<double>),
              "host and device 4-vectors have the same bytes");

template <class Real>
const Real4<Real>* as_device_layout(const std::vector<std::array<Real, 4>>& v) {
  return reinterpret_cast<const Real4<Real>*>(v.data());
}

}  // namespace

template <class Real>
void GpuEngineT<Real>::ensure_capacity(std::size_t n, bool keep_contents) {
  if (n <= position_mass_.size()) return;
  const std::size_t capacity = n + n / 4 + 64;  // room for the slab's (or ghosts') count to wander
  auto grow = [&](auto& buffer, const char* name) {
    using Buffer = std::remove_reference_t<decltype(buffer)>;
    if (!keep_contents) {
      buffer.allocate(capacity, name);  // the old one freed first: the lower peak
      return;
    }
    Buffer bigger(capacity, name);
    if (n_ > 0)
      SPH_CUDA_CHECK(cudaMemcpy(bigger.get(), buffer.get(), n_ * sizeof(*buffer.get()), cudaMemcpyDeviceToDevice));
    buffer.swap(bigger);
  };
  for (auto [name, buffer] : fields4()) grow(*buffer, name);
  scratch4_.allocate(capacity, "sort scratch");
  scratch_u32_.allocate(capacity, "sort scratch");
  grow(tag_, "tags");
  grow(id_, "ids");
  for (int k = 0; k < 2; ++k) {
    keys_[k].allocate(capacity, "sort keys");
    order_[k].allocate(capacity, "sort values");
  }
  std::size_t temp_bytes = 0;
  cub::DoubleBuffer<std::uint32_t> k(keys_[0].get(), keys_[1].get()), v(order_[0].get(), order_[1].get());
  SPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, temp_bytes, k, v, static_cast<int>(capacity)));
  sort_temp_.allocate(temp_bytes, "radix sort temporary storage");
}

template <class Real>
void GpuEngineT<Real>::redistribute() {
  // The owned particles (the ghosts of the last sort are dropped: redistribute rebuilds them).
  const OwnedParticles owned = download_owned();
  const std::vector<std::size_t>& at = owned.at;
  GpuHostParticles<Real> host;
  host.resize_particles(at.size(), at.size());
  host.search_radius_m = search_radius_;
  std::vector<Real4<Real>> device_order(n_);
  auto fields = [&host](auto&& f) {
    f(host.position_mass, "position_mass"); f(host.velocity_density, "velocity_density");
    f(host.stress_a, "stress_a"); f(host.stress_b, "stress_b"); f(host.stress_c, "stress_c");
    f(host.acceleration_strain, "acceleration_strain");
    f(host.position_low_density_next, "position_low_density_next");
  };
  auto buffers = fields4();
  std::size_t b = 0;
  fields([&](std::vector<std::array<Real, 4>>& to, const char*) {
    buffers[b++].second->download(device_order.data(), n_);
    for (std::size_t k = 0; k < at.size(); ++k) std::memcpy(to[k].data(), &device_order[at[k]], sizeof(Real4<Real>));
  });
  for (std::size_t k = 0; k < at.size(); ++k) {
    host.tag[k] = owned.tag[at[k]];
    host.id[k] = owned.id[at[k]];
  }

  options_.domain->redistribute(host);

  owned_ = host.owned;
  n_ = host.size();
  for (std::size_t k = 0; k < n_; ++k) host.tag[k] = with_ghost_flag(host.tag[k], k >= owned_);
  ensure_capacity(n_);
  b = 0;
  fields([&](std::vector<std::array<Real, 4>>& from, const char*) {
    buffers[b++].second->upload(as_device_layout(from), n_);
  });
  tag_.upload(host.tag);
  id_.upload(host.id);
  halo_send_indices_ = options_.domain->halo_send_indices();
}

template <class Real>
void GpuEngineT<Real>::locate_halo(const std::uint32_t* order, std::uint32_t* spare) {
  const std::size_t ghosts = n_ - owned_;
  invert_order_kernel<<<blocks_for(n_, 256), 256>>>(order, static_cast<std::uint32_t>(n_), spare);
  SPH_CUDA_CHECK_LAUNCH("invert_order_kernel");
  auto place = [&](DeviceBuffer<std::uint32_t>& out, const std::vector<std::uint32_t>& index, const char* what) {
    if (out.size() < index.size()) out.allocate(index.size() + index.size() / 4 + 64, what);
    if (index.empty()) return;
    out.upload(index);
    map_indices_kernel<<<blocks_for(index.size(), 256), 256>>>(spare, out.get(), static_cast<std::uint32_t>(index.size()),
                                                               out.get());
    SPH_CUDA_CHECK_LAUNCH("map_indices_kernel");
  };
  place(halo_send_at_, halo_send_indices_, "halo send positions");
  std::vector<std::uint32_t> ghost_index(ghosts);
  for (std::size_t g = 0; g < ghosts; ++g) ghost_index[g] = static_cast<std::uint32_t>(owned_ + g);
  place(ghost_at_, ghost_index, "ghost positions");
}

template <class Real>
void GpuEngineT<Real>::refresh_ghosts(HaloStage stage) {
  if (mirrored()) refresh_mirror_ghosts(stage);
  if (!decomposed()) return;
  // Pass A reads a neighbour's position, mass, velocity and density; pass B also its stress and
  // R (and c_s, which it computes from the density).
  HaloFields<Real> f{};
  f.field[0] = position_mass_.get();
  f.field[1] = velocity_density_.get();
  f.count = 2;
  if (stage == HaloStage::momentum) {
    f.field[2] = stress_a_.get();
    f.field[3] = stress_b_.get();
    f.field[4] = stress_c_.get();
    f.count = 5;
  }
  const std::size_t sent = halo_send_indices_.size(), ghosts = options_.domain->ghost_count();
  if (ghosts != n_ - owned_) throw std::logic_error("GPU engine: the domain's ghosts are not the engine's");
  const std::size_t per = static_cast<std::size_t>(f.count);
  const std::size_t records = std::max(sent, ghosts) * per;
  if (halo_records_.size() < records) halo_records_.allocate(records + records / 4 + 64, "halo records");
  halo_sent_host_.resize(sent * per);
  halo_received_host_.resize(ghosts * per);
  if (sent > 0) {
    pack_halo_kernel<Real><<<blocks_for(sent, 256), 256>>>(f, halo_send_at_.get(), static_cast<std::uint32_t>(sent),
                                                           halo_records_.get());
    SPH_CUDA_CHECK_LAUNCH("pack_halo_kernel");
    halo_records_.download(halo_sent_host_.data(), sent * per);
  }
  options_.domain->exchange_halo(reinterpret_cast<const unsigned char*>(halo_sent_host_.data()),
                                 per * sizeof(Real4<Real>), reinterpret_cast<unsigned char*>(halo_received_host_.data()));
  if (ghosts > 0) {
    halo_records_.upload(halo_received_host_.data(), ghosts * per);
    unpack_halo_kernel<Real><<<blocks_for(ghosts, 256), 256>>>(f, ghost_at_.get(), static_cast<std::uint32_t>(ghosts),
                                                               halo_records_.get());
    SPH_CUDA_CHECK_LAUNCH("unpack_halo_kernel");
  }
}

template <class Real>
void GpuEngineT<Real>::reduce_momentum_scalars() {
  if (!decomposed()) return;
  // Sums: each body's force and torque, the walls' force, the powers, the watchdog's count.
  std::vector<double> sums;
  const std::size_t body_count = core_.bodies().size();
  for (std::size_t b = 0; b < body_count; ++b)
    for (int c = 0; c < 6; ++c) sums.push_back(last_.body[b][c]);
  for (std::size_t b = 0; b < body_count; ++b)
    for (int c = 0; c < 3; ++c) sums.push_back(last_.body_axial_parts[b][c]);
  for (int c = 0; c < 3; ++c) sums.push_back(last_.wall_force[c]);
  sums.push_back(last_.viscous_power);
  sums.push_back(last_.viscous_along_acceleration);
  sums.push_back(last_.artificial_stress_power);
  sums.push_back(last_.artificial_stress_along_acceleration);
  sums.push_back(static_cast<double>(last_.unstable_count));
  global_sum(sums.data(), sums.size());
  std::size_t k = 0;
  for (std::size_t b = 0; b < body_count; ++b)
    for (int c = 0; c < 6; ++c) last_.body[b][c] = sums[k++];
  for (std::size_t b = 0; b < body_count; ++b)
    for (int c = 0; c < 3; ++c) last_.body_axial_parts[b][c] = sums[k++];
  for (int c = 0; c < 3; ++c) last_.wall_force[c] = sums[k++];
  last_.viscous_power = sums[k++];
  last_.viscous_along_acceleration = sums[k++];
  last_.artificial_stress_power = sums[k++];
  last_.artificial_stress_along_acceleration = sums[k++];
  last_.unstable_count = static_cast<unsigned int>(sums[k++]);
  // Maxima of |v|^2 and |a|^2 (as floats: every subdomain's value is a float, so the max is one).
  double maxima[2] = {static_cast<double>(bits_to_float(last_.max_speed2_bits)),
                      static_cast<double>(bits_to_float(last_.max_accel2_bits))};
  global_max(maxima, 2);
  const float speed2 = static_cast<float>(maxima[0]), accel2 = static_cast<float>(maxima[1]);
  std::memcpy(&last_.max_speed2_bits, &speed2, sizeof speed2);
  std::memcpy(&last_.max_accel2_bits, &accel2, sizeof accel2);
}

template class GpuEngineT<float>;
template class GpuEngineT<double>;

}  // namespace sph::solver::detail
