// The CUDA engine. Step sequence (same scheme as the CPU engine, cpu_engine.hpp):
//   host:   dt from the last step's maxima; re-sort if the displacement bound since the last
//           sort could exceed skin/2 within this step; bodies: kick dt/2, drift dt/2
//   kernel: soil v += dt/2 a, x += dt/2 v; body particles from their poses
//   kernel: pass A (velocity gradient, DP update, R, new density)
//   host:   bodies drift dt/2;  kernel: soil x += dt/2 v, body particles from poses
//   kernel: pass B (a^{n+1}, body force/torque, maxima)     -> one device-to-host copy
//   host:   bodies kick dt/2;   kernel: soil v += dt/2 a, body particle velocities
// The neighbour search bins particles in cells of size (2h + skin) / s, sorted by cell with
// CUB's radix sort, and scans the (2s + 1)^3 cells around a particle's cell; between sorts no
// particle moves more than skin/2 (bounded from |v|max, |a|max).
//
// Watchdog (sph/run/watchdog.hpp): pass B, which loads every particle's new stress and density
// and computes every soil particle's coming velocity anyway, counts the particles that fail the
// pointwise tests of sph/physics/state_checks.hpp in StepScalars::unstable_count, read back with
// the step's scalars anyway; at the end of a step with a count, or with a bad body, the particles
// are copied to the host and report_instability() names the lowest-id bad one. No extra pass over
// memory, no extra register in pass A.
//
// Decomposed run (GpuEngineOptions::domain, gpu_domain.hpp, gpu_engine_domain.cu): every sort
// first redistributes the particles over the subdomains, the ghosts are refreshed before each
// pass, and the step's sums and maxima are reduced over the subdomains.
//
// Symmetry planes (scene domain.symmetry, gpu_engine_mirror.cu): every sort rebuilds the mirror
// ghosts on the device, and they are refreshed before each pass, all on the device.
#include "gpu_engine_t.cuh"

#include <filesystem>
#include <system_error>

namespace sph::solver {
namespace detail {

template <class Real>
ParticleView<Real> GpuEngineT<Real>::view() const {
  return {position_mass_.get(), velocity_density_.get(), stress_a_.get(), stress_b_.get(), stress_c_.get(),
          acceleration_strain_.get(), position_low_density_next_.get(), tag_.get(), id_.get(), static_cast<std::uint32_t>(n_)};
}

template <class Real>
CellView GpuEngineT<Real>::cell_view() const {
  return {keys_[sorted_key_buffer_].get(), cell_begin_.get(), {dims_[0], dims_[1], dims_[2]}, octant_bits(),
          options_.cells_per_search_radius};
}

template <class Real>
template <class F>
void GpuEngineT<Real>::with_device_formulation(F&& f) const {
  with_formulation(scene_.numerics.kernel, scene_.material.constitutive_model, scene_.numerics.boundary_treatment,
                   formulation_terms(scene_, options_.specialise_terms), static_cast<Real>(h_), std::forward<F>(f));
}

template <class Real>
GpuEngineT<Real>::GpuEngineT(const Scene& scene, const ParticleSet& ps, const GpuEngineOptions& options)
    : scene_(scene), options_(options), n_(ps.size()), core_(scene_), owned_(ps.size()) {
  SPH_CUDA_CHECK(cudaSetDevice(options_.device));
  if (options_.profile_phases)
    for (PhaseTimer* t : {&sort_timer_, &integration_timer_, &pass_a_timer_, &pass_b_timer_}) t->enable();
  if (scene_.bodies.size() > static_cast<std::size_t>(kMaxBodies))
    throw std::runtime_error("GPU engine: at most 16 bodies");
  const DruckerPragerMaterial<double> m = derived_material(scene_);
  material_ = cast_material<Real>(m);
  h_ = scene_.smoothing_length_m();
  dp_ = scene_.numerics.particle_spacing_m;
  if (options_.cells_per_search_radius < 1 || options_.cells_per_search_radius > 3)
    throw std::invalid_argument("GPU engine: cells_per_search_radius must be 1, 2 or 3");
  search_radius_ = 2.0 * h_ + options_.skin_ratio * dp_;
  cell_size_ = search_radius_ / options_.cells_per_search_radius;
  const double runaway_speed = core_.runaway_speed();
  planes_ = mirror_planes(scene_);
  if (decomposed() && mirrored())
    throw std::invalid_argument(std::string("GPU engine: domain.symmetry ") + to_string(scene_.domain.symmetry) +
                                " cannot run decomposed over MPI ranks; run it with sph run");
  if (decomposed() && options_.whole_run == nullptr)
    throw std::invalid_argument("GPU engine: a subdomain engine needs the whole run's particles (whole_run)");
  // Body-frame offsets, body reach and soil mass are properties of the whole run's particles.
  const ParticleSet& whole = decomposed() ? *options_.whole_run : ps;
  // The watchdog's test of the initial state, before the sort or a pass could trip over it.
  if (!decomposed()) {
    if (!particles_are_sane(ps, runaway_speed)) report_instability(ps, {}, scene_, 0, 0.0);
  } else {
    double bad = particles_are_sane(ps, runaway_speed) ? 0.0 : 1.0;
    global_sum(&bad, 1);
    if (bad > 0) throw SimulationUnstable(options_.domain->agree_on_instability(find_instability(ps, {}, scene_, 0, 0.0)));
  }
  try {
    auto upload4 = [this](DeviceBuffer<Real4<Real>>& d, const char* name, auto&& component) {
      std::vector<Real4<Real>> h(n_);
      for (std::size_t i = 0; i < n_; ++i)
        h[i] = {Real(component(i, 0)), Real(component(i, 1)), Real(component(i, 2)), Real(component(i, 3))};
      d.allocate(n_, name);
      d.upload(h);
    };
    upload4(position_mass_, "positions", [&](std::size_t i, int c) {
      return c == 0 ? ps.x[i] : c == 1 ? ps.y[i] : c == 2 ? ps.z[i] : ps.mass[i];
    });
    // Low words: what the Real high words could not hold (zero in double).
    upload4(position_low_density_next_, "positions (low words)", [&](std::size_t i, int c) {
      const double full = c == 0 ? ps.x[i] : c == 1 ? ps.y[i] : c == 2 ? ps.z[i] : ps.density[i];
      return c == 3 ? full : full - static_cast<double>(static_cast<Real>(full));
    });
    upload4(velocity_density_, "velocities", [&](std::size_t i, int c) {
      return c == 0 ? ps.vx[i] : c == 1 ? ps.vy[i] : c == 2 ? ps.vz[i] : ps.density[i];
    });
    upload4(stress_a_, "stresses", [&](std::size_t i, int c) {
      return c == 0 ? ps.sxx[i] : c == 1 ? ps.syy[i] : c == 2 ? ps.szz[i] : ps.sxy[i];
    });
    upload4(stress_b_, "stresses", [&](std::size_t i, int c) { return c == 0 ? ps.syz[i] : c == 1 ? ps.sxz[i] : 0.0; });
    upload4(stress_c_, "artificial stresses", [](std::size_t, int) { return 0.0; });
    upload4(acceleration_strain_, "accelerations", [&](std::size_t i, int c) { return c == 3 ? ps.plastic_strain[i] : 0.0; });
    std::vector<std::uint32_t> tags(n_);
    std::vector<std::int32_t> ids(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      tags[i] = pack_tag(ps.kind[i], ps.body_id[i]);
      ids[i] = static_cast<std::int32_t>(ps.id[i]);
    }
    const std::size_t all = whole.size();
    std::vector<Real> offsets;
    first_body_id_ = static_cast<std::uint32_t>(all);
    double soil_mass = 0;
    for (std::size_t i = 0; i < all; ++i) {
      if (whole.kind[i] == static_cast<std::uint8_t>(ParticleKind::soil)) soil_mass += whole.mass[i];
      if (whole.kind[i] == static_cast<std::uint8_t>(ParticleKind::body))
        first_body_id_ = std::min(first_body_id_, static_cast<std::uint32_t>(whole.id[i]));
    }
    core_.set_soil_mass(soil_mass);
    // Body-frame offsets indexed by id - first_body_id (bodies are generated last, contiguously).
    std::size_t body_particles = 0;
    for (std::size_t i = 0; i < all; ++i) body_particles += whole.kind[i] == static_cast<std::uint8_t>(ParticleKind::body);
    offsets.assign(3 * std::max<std::size_t>(body_particles, 1), Real(0));
    for (std::size_t i = 0; i < all; ++i)
      if (whole.kind[i] == static_cast<std::uint8_t>(ParticleKind::body)) {
        const std::size_t slot = static_cast<std::size_t>(whole.id[i]) - first_body_id_;
        if (slot >= body_particles) throw std::logic_error("GPU engine: body particles are not contiguous in id");
        offsets[3 * slot] = static_cast<Real>(whole.body_rx[i]);
        offsets[3 * slot + 1] = static_cast<Real>(whole.body_ry[i]);
        offsets[3 * slot + 2] = static_cast<Real>(whole.body_rz[i]);
      }
    tag_.allocate(n_, "tags"); tag_.upload(tags);
    id_.allocate(n_, "ids"); id_.upload(ids);
    body_offsets_.allocate(offsets.size(), "body offsets"); body_offsets_.upload(offsets);
    for (int k = 0; k < 2; ++k) {
      keys_[k].allocate(n_, "sort keys");
      order_[k].allocate(n_, "sort values");
    }
    scratch4_.allocate(n_, "sort scratch");
    scratch_u32_.allocate(n_, "sort scratch");
    box_.allocate(6, "bounding box");
    scalars_.allocate(1, "step scalars");
    energy_sums_.allocate(1, "energy sums");
    poses_.allocate(std::max<std::size_t>(scene_.bodies.size(), 1), "body poses");
    std::size_t temp_bytes = 0;
    cub::DoubleBuffer<std::uint32_t> k(keys_[0].get(), keys_[1].get()), v(order_[0].get(), order_[1].get());
    SPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, temp_bytes, k, v, static_cast<int>(n_)));
    sort_temp_.allocate(temp_bytes, "radix sort temporary storage");
  } catch (const std::runtime_error& e) {
    std::ostringstream s;
    s << e.what() << ". The scene has " << n_ << " particles at about " << gpu_bytes_per_particle(
             sizeof(Real) == 4 ? GpuPrecision::float32 : GpuPrecision::float64)
      << " bytes each on the device: increase numerics.particle_spacing_m or reduce domain.bed_size_m";
    throw std::runtime_error(s.str());
  }
  body_reach_.assign(core_.bodies().size(), 0.0);
  for (std::size_t i = 0; i < whole.size(); ++i)
    if (whole.kind[i] == static_cast<std::uint8_t>(ParticleKind::body)) {
      const double r = std::sqrt(whole.body_rx[i] * whole.body_rx[i] + whole.body_ry[i] * whole.body_ry[i] +
                                 whole.body_rz[i] * whole.body_rz[i]);
      double& reach = body_reach_[static_cast<std::size_t>(whole.body_id[i])];
      reach = std::max(reach, r);
    }
  global_count_ = decomposed() ? options_.domain->global_particle_count(owned_) : n_;
  release_bodies();  // sets velocities per motion and uploads poses
  // Initial R from the initial stress and a^0 from a first momentum pass.
  sort_particles();
  displacement_bound_ = 0;
  // dt = 0: the DP update leaves the stress as it is; it yields R and rho_next = rho.
  pass_strain_rate(Real(0));
  SPH_CUDA_CHECK_LAUNCH("velocity_gradient_kernel (initial)");
  refresh_ghosts(HaloStage::momentum);
  pass_boundary_stress();
  pass_momentum(Real(0));
  core_.close_kick(viscous_powers_, artificial_stress_powers_, 0.0, 1.0);  // v^0: no closing kick before
  options_.whole_run = nullptr;  // read only while constructing
  if (last_.unstable_count > 0) report_unstable();
}

template <class Real>
void GpuEngineT<Real>::release_bodies() {
  core_.release_bodies();
  set_body_particle_velocities();
}

template <class Real>
void GpuEngineT<Real>::hold_bodies() {
  core_.hold_bodies();
  set_body_particle_velocities();
}

/// Uploads the poses and gives the body particles their bodies' velocities (a kick-drift
/// launch of zero length: soil and walls unchanged).
template <class Real>
void GpuEngineT<Real>::set_body_particle_velocities() {
  upload_poses();
  kick_drift_kernel<Real, kBlock><<<blocks_for(n_), kBlock>>>(view(), Real(0), Real(0), Real(1), false, poses_.get(),
                                                              body_offsets_.get(), first_body_id_, scalars_.get());
  SPH_CUDA_CHECK_LAUNCH("kick_drift_kernel (body velocities)");
}

template <class Real>
void GpuEngineT<Real>::upload_poses() {
  if (core_.bodies().empty()) return;
  std::vector<BodyPose<Real>> poses;
  for (const HostRigidBody& b : core_.bodies()) {
    const auto& s = b.state;
    BodyPose<Real> p;
    p.position = {Real(s.position.x), Real(s.position.y), Real(s.position.z)};
    p.orientation = {Real(s.orientation.w), Real(s.orientation.x), Real(s.orientation.y), Real(s.orientation.z)};
    p.velocity = {Real(s.velocity.x), Real(s.velocity.y), Real(s.velocity.z)};
    p.angular_velocity = {Real(s.angular_velocity.x), Real(s.angular_velocity.y), Real(s.angular_velocity.z)};
    const Vec3<double> a = core_.body_acceleration(poses.size());
    p.acceleration = {Real(a.x), Real(a.y), Real(a.z)};
    poses.push_back(p);
  }
  poses_.upload(poses);
}

template <class Real>
void GpuEngineT<Real>::sort_particles(double step_displacement) {
  search_radius_ = 2.0 * h_ + std::max(options_.skin_ratio * dp_, 2.2 * step_displacement);
  cell_size_ = search_radius_ / options_.cells_per_search_radius;
  sort_timer_.start();
  ++phases_.sorts;
  if (decomposed()) redistribute();
  if (mirrored()) rebuild_mirror_ghosts();
  const int big = 0x7FFFFFFF;
  const int init[6] = {big, big, big, -big, -big, -big};
  SPH_CUDA_CHECK(cudaMemcpy(box_.get(), init, sizeof init, cudaMemcpyHostToDevice));
  bounding_box_kernel<Real><<<blocks_for(n_, 256), 256>>>(position_mass_.get(), static_cast<std::uint32_t>(n_),
                                                          box_.get());
  SPH_CUDA_CHECK_LAUNCH("bounding_box_kernel");
  int box[6];
  SPH_CUDA_CHECK(cudaMemcpy(box, box_.get(), sizeof box, cudaMemcpyDeviceToHost));
  double lo[3];
  std::size_t cells = 1;
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<double>(ordered_to_float(box[a])) - 1e-3 * cell_size_;
    const double hi = static_cast<double>(ordered_to_float(box[3 + a])) + 1e-3 * cell_size_;
    dims_[a] = std::max(1, static_cast<int>(std::floor((hi - lo[a]) / cell_size_)) + 1);
    cells *= static_cast<std::size_t>(dims_[a]);
  }
  // Cell indices are computed in int in the kernels: at most 2^31 - 1 cells (fewer with the
  // octant bits in the 32-bit key).
  if (cells > (0x7FFFFFF0u >> octant_bits()) || !std::isfinite(lo[0] + lo[1] + lo[2]))
    throw std::runtime_error("GPU engine: particles spread over too many cells (a runaway or non-finite particle)");
  if (cell_begin_.size() < cells + 1) cell_begin_.allocate(std::max(cells + 1, cell_begin_.size() * 5 / 4), "cell table");
  cell_key_kernel<Real><<<blocks_for(n_, 256), 256>>>(position_mass_.get(), static_cast<std::uint32_t>(n_),
                                                      Real(lo[0]), Real(lo[1]), Real(lo[2]), Real(1.0 / cell_size_),
                                                      dims_[0], dims_[1], dims_[2], octant_bits(), keys_[0].get(),
                                                      order_[0].get());
  SPH_CUDA_CHECK_LAUNCH("cell_key_kernel");
  int bits = 1;
  while (bits < 32 && (std::size_t{1} << bits) < (cells << octant_bits())) ++bits;
  cub::DoubleBuffer<std::uint32_t> k(keys_[0].get(), keys_[1].get()), v(order_[0].get(), order_[1].get());
  std::size_t temp_bytes = sort_temp_.size();
  SPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(sort_temp_.get(), temp_bytes, k, v, static_cast<int>(n_), 0, bits));
  sorted_key_buffer_ = k.Current() == keys_[0].get() ? 0 : 1;
  const std::uint32_t* order = v.Current();
  if (decomposed()) locate_halo(order, v.Alternate());
  if (mirrored()) locate_mirror_ghosts(order, v.Alternate());
  const unsigned g = blocks_for(n_, 256);
  // R (in stress_b/c) is recomputed by pass A before pass B reads it, but it shares the
  // 4-vectors with the stress, so all of them travel.
  for (DeviceBuffer<Real4<Real>>* f : {&position_mass_, &velocity_density_, &stress_a_, &stress_b_, &stress_c_,
                                        &acceleration_strain_, &position_low_density_next_}) {
    gather_kernel<<<g, 256>>>(f->get(), order, static_cast<std::uint32_t>(n_), scratch4_.get());
    f->swap(scratch4_);
  }
  gather_kernel<<<g, 256>>>(tag_.get(), order, static_cast<std::uint32_t>(n_), scratch_u32_.get());
  tag_.swap(scratch_u32_);
  gather_kernel<<<g, 256>>>(reinterpret_cast<const std::uint32_t*>(id_.get()), order, static_cast<std::uint32_t>(n_),
                            scratch_u32_.get());
  SPH_CUDA_CHECK(cudaMemcpy(id_.get(), scratch_u32_.get(), n_ * sizeof(std::int32_t), cudaMemcpyDeviceToDevice));
  SPH_CUDA_CHECK_LAUNCH("gather_kernel");
  cell_begin_kernel<<<blocks_for(n_ + 1, 256), 256>>>(keys_[sorted_key_buffer_].get(), static_cast<std::uint32_t>(n_),
                                                      static_cast<std::uint32_t>(cells), octant_bits(), cell_begin_.get());
  SPH_CUDA_CHECK_LAUNCH("cell_begin_kernel");
  sort_timer_.stop();
  displacement_bound_ = 0;
}

template <class Real>
void GpuEngineT<Real>::pass_strain_rate(Real dt) {
  with_device_formulation([&](auto form) {
    using Form = decltype(form);
    auto* pass_a = options_.strain_rate_loop == NeighbourLoop::warp_per_particle
                       ? velocity_gradient_kernel_warp<Real, Form, kBlock>
                       : velocity_gradient_kernel<Real, Form, kBlock>;
    const BoundaryParameters<double>& b = core_.boundary_parameters();
    const BoundaryParameters<Real> boundary{Real(b.reference_density), Real(b.eos_stiffness),
                                            {Real(b.gravity.x), Real(b.gravity.y), Real(b.gravity.z)}};
    pass_a<<<blocks_for(n_), kBlock>>>(view(), cell_view(), form, material_, dt,
                                       static_cast<Real>(scene_.numerics.artificial_stress_epsilon), boundary,
                                       scalars_.get());
  });
}

template <class Real>
void GpuEngineT<Real>::pass_boundary_stress() {
  with_device_formulation([&](auto form) {
    using Form = decltype(form);
    if constexpr (extrapolates_stress<typename Form::Boundary>()) {
      const Vec3<double> g = core_.boundary_parameters().gravity;
      boundary_stress_kernel<Real, Form, kBlock><<<blocks_for(n_), kBlock>>>(
          view(), cell_view(), form, static_cast<Real>(scene_.numerics.artificial_stress_epsilon),
          Vec3<Real>{Real(g.x), Real(g.y), Real(g.z)}, poses_.get());
      SPH_CUDA_CHECK_LAUNCH("boundary_stress_kernel");
      refresh_ghosts(HaloStage::momentum);  // the boundary ghosts take their sources' new stress
    }
  });
}

template <class Real>
void GpuEngineT<Real>::pass_momentum(Real half_dt_next_kick) {
  SPH_CUDA_CHECK(cudaMemset(scalars_.get(), 0, sizeof(StepScalars)));
  pass_b_timer_.start();
  const std::size_t body_count = core_.bodies().size();
  with_device_formulation([&](auto form) {
    using Form = decltype(form);
    MomentumParameters<Real> prm{};
    prm.smoothing_length = static_cast<Real>(h_);
    prm.viscosity_alpha = static_cast<Real>(scene_.numerics.viscosity_alpha);
    prm.viscosity_beta = static_cast<Real>(scene_.numerics.viscosity_beta);
    prm.artificial_stress_exponent = static_cast<Real>(scene_.numerics.artificial_stress_exponent);
    prm.inv_w_dp = Real(1) / form.kernel.value(static_cast<Real>(dp_));
    prm.repulsion_strength = static_cast<Real>(scene_.numerics.boundary_repulsion_strength_m2_s2);
    prm.repulsion_range = static_cast<Real>(scene_.numerics.boundary_repulsion_range_dp * dp_);
    auto* pass_b = options_.force_loop == NeighbourLoop::warp_per_particle ? momentum_kernel_warp<Real, Form, kBlock>
                                                                           : momentum_kernel<Real, Form, kBlock>;
    const double runaway = core_.runaway_speed();
    pass_b<<<blocks_for(n_), kBlock>>>(view(), cell_view(), form, prm, static_cast<Real>(core_.viscosity_sound_speed()),
                                       static_cast<Real>(scene_.numerics.gravity_m_s2), half_dt_next_kick,
                                       static_cast<Real>(runaway * runaway), options_.track_wall_reaction,
                                       poses_.get(), static_cast<int>(body_count), scalars_.get());
  });
  SPH_CUDA_CHECK_LAUNCH("momentum_kernel");
  pass_b_timer_.stop();
  SPH_CUDA_CHECK(cudaMemcpy(&last_, scalars_.get(), sizeof(StepScalars), cudaMemcpyDeviceToHost));
  reduce_momentum_scalars();
  core_.set_loads(&last_.body[0][0], {last_.wall_force[0], last_.wall_force[1], last_.wall_force[2]});
  core_.set_axial_force_parts(&last_.body_axial_parts[0][0]);
  soil_speed_max_ = std::sqrt(static_cast<double>(bits_to_float(last_.max_speed2_bits)));
  soil_accel_max_ = std::sqrt(static_cast<double>(bits_to_float(last_.max_accel2_bits)));
  viscous_powers_ = {last_.viscous_power, last_.viscous_along_acceleration};
  artificial_stress_powers_ = {last_.artificial_stress_power, last_.artificial_stress_along_acceleration};
}

template <class Real>
void GpuEngineT<Real>::step(double time_limit) {
  const double g = scene_.numerics.gravity_m_s2;
  const std::vector<HostRigidBody>& bodies = core_.bodies();
  double vmax = soil_speed_max_, amax_particles = soil_accel_max_;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const HostRigidBody& b = bodies[k];
    // Body particles: |V + Omega x r| <= |V| + |Omega| r_max; their acceleration is bounded by
    // |F/M + g| + (|tau| / I_min + |Omega|^2) r_max (the sort's displacement bound).
    const double reach = body_reach_[k];
    const Vec3<double>& inertia = b.state.inertia_body;
    const double i_min = std::min(inertia.x, std::min(inertia.y, inertia.z));
    const double w = norm(b.state.angular_velocity);
    vmax = std::max(vmax, norm(b.state.velocity) + w * reach);
    const double linear = norm((1.0 / b.state.mass) * b.force + Vec3<double>{0.0, 0.0, -g});
    amax_particles = std::max(amax_particles, linear + (b.state.motion == BodyMotion::free
                                                            ? (norm(b.torque) / i_min + w * w) * reach
                                                            : 0.0));
  }
  // The time-step limit uses the bodies' linear acceleration (EngineCore::begin_step adds it).
  const double dt = core_.begin_step(vmax * vmax, soil_accel_max_ * soil_accel_max_, time_limit);
  // Worst displacement of any particle this step: (|v|max + |a|max dt) dt. A sort makes its
  // cells wide enough for at least this whole step (2h + max(skin, 2.2 x this step)), so no
  // pair within 2h can be missed even when one step moves a particle more than skin/2.
  const double step_displacement = (vmax + amax_particles * dt) * dt;
  double resort = displacement_bound_ + step_displacement > 0.5 * (search_radius_ - 2.0 * h_) ? 1.0 : 0.0;
  global_max(&resort, 1);  // the same on every subdomain anyway (global maxima, replicated bodies)
  if (resort > 0) sort_particles(step_displacement);
  displacement_bound_ += step_displacement;

  const Real half = static_cast<Real>(0.5 * dt);
  const double damping = core_.kick_damping(0.5 * dt);
  const Real damping_real = static_cast<Real>(damping);
  core_.open_kick(0.5 * dt);
  core_.kick_bodies(0.5 * dt);
  core_.drift_bodies(0.5 * dt);
  upload_poses();
  SPH_CUDA_CHECK(cudaMemset(scalars_.get(), 0, sizeof(StepScalars)));
  integration_timer_.start();
  kick_drift_kernel<Real, kBlock><<<blocks_for(n_), kBlock>>>(view(), half, half, damping_real, false, poses_.get(),
                                                              body_offsets_.get(), first_body_id_, scalars_.get());
  SPH_CUDA_CHECK_LAUNCH("kick_drift_kernel");
  integration_timer_.stop();
  refresh_ghosts(HaloStage::velocity_gradient);
  pass_a_timer_.start();
  pass_strain_rate(static_cast<Real>(dt));
  SPH_CUDA_CHECK_LAUNCH("velocity_gradient_kernel");
  pass_a_timer_.stop();
  StepScalars first{};
  SPH_CUDA_CHECK(cudaMemcpy(&first, scalars_.get(), sizeof(StepScalars), cudaMemcpyDeviceToHost));
  double first_sums[2] = {first.plastic_work, first.damping_removed};
  global_sum(first_sums, 2);
  core_.add_plastic_work(first_sums[0]);
  core_.add_damping_removed(first_sums[1]);
  core_.drift_bodies(0.5 * dt);
  upload_poses();
  integration_timer_.start();
  kick_drift_kernel<Real, kBlock><<<blocks_for(n_), kBlock>>>(view(), Real(0), half, Real(1), true, poses_.get(),
                                                              body_offsets_.get(), first_body_id_, scalars_.get());
  SPH_CUDA_CHECK_LAUNCH("kick_drift_kernel (drift)");
  integration_timer_.stop();
  refresh_ghosts(HaloStage::momentum);
  pass_boundary_stress();
  pass_momentum(half);
  const unsigned int unstable = last_.unstable_count;
  core_.kick_bodies(0.5 * dt);
  upload_poses();
  SPH_CUDA_CHECK(cudaMemset(scalars_.get(), 0, sizeof(StepScalars)));
  integration_timer_.start();
  kick_drift_kernel<Real, kBlock><<<blocks_for(n_), kBlock>>>(view(), half, Real(0), damping_real, false, poses_.get(),
                                                              body_offsets_.get(), first_body_id_, scalars_.get());
  SPH_CUDA_CHECK_LAUNCH("kick_drift_kernel (kick)");
  integration_timer_.stop();
  StepScalars last_kick{};
  SPH_CUDA_CHECK(cudaMemcpy(&last_kick, scalars_.get(), sizeof(StepScalars), cudaMemcpyDeviceToHost));
  if (core_.settling()) global_sum(&last_kick.damping_removed, 1);  // zero everywhere without damping
  core_.add_damping_removed(last_kick.damping_removed);
  core_.close_kick(viscous_powers_, artificial_stress_powers_, 0.5 * dt, damping);
  core_.end_step();
  ++phases_.steps;
  phases_.sort_ms += sort_timer_.collect();
  phases_.integration_ms += integration_timer_.collect();
  phases_.strain_rate_and_stress_ms += pass_a_timer_.collect();
  phases_.force_and_body_ms += pass_b_timer_.collect();
  if (unstable > 0 || !core_.bodies_are_sane()) report_unstable();
}

template <class Real>
std::vector<BodyDiagnostics> GpuEngineT<Real>::body_diagnostics() {
  return core_.body_diagnostics();
}

template <class Real>
StepDiagnostics GpuEngineT<Real>::diagnostics() {
  SPH_CUDA_CHECK(cudaMemset(energy_sums_.get(), 0, sizeof(EnergySums)));
  with_device_formulation([&](auto form) {
    energy_kernel<Real, decltype(form), kBlock><<<blocks_for(n_), kBlock>>>(view(), material_,
                                                                   static_cast<Real>(scene_.numerics.gravity_m_s2),
                                                                   energy_sums_.get());
  });
  SPH_CUDA_CHECK_LAUNCH("energy_kernel");
  EnergySums s{};
  SPH_CUDA_CHECK(cudaMemcpy(&s, energy_sums_.get(), sizeof s, cudaMemcpyDeviceToHost));
  if (decomposed()) {
    double sums[7] = {s.kinetic_soil, s.gravitational_soil, s.elastic, s.momentum[0], s.momentum[1], s.momentum[2],
                      static_cast<double>(s.non_finite)};
    global_sum(sums, 7);
    double speed2 = static_cast<double>(bits_to_float(s.max_speed2_bits));
    global_max(&speed2, 1);
    s.kinetic_soil = sums[0]; s.gravitational_soil = sums[1]; s.elastic = sums[2];
    s.momentum[0] = sums[3]; s.momentum[1] = sums[4]; s.momentum[2] = sums[5];
    s.non_finite = static_cast<int>(sums[6]);
    const float f = static_cast<float>(speed2);
    std::memcpy(&s.max_speed2_bits, &f, sizeof f);
  }
  // Only a state no step has checked can hold one (the initial state): the steps' watchdog
  // stops a run at the first bad step.
  if (s.non_finite > 0) report_unstable();
  StepDiagnostics d;
  d.energy.kinetic_soil = s.kinetic_soil;
  d.energy.gravitational = s.gravitational_soil;
  d.energy.elastic = s.elastic;
  d.momentum = {s.momentum[0], s.momentum[1], s.momentum[2]};
  core_.add_diagnostics(d, static_cast<double>(bits_to_float(s.max_speed2_bits)));
  return d;
}

template <class Real>
typename GpuEngineT<Real>::OwnedParticles GpuEngineT<Real>::download_owned() const {
  OwnedParticles owned;
  owned.tag.resize(n_);
  owned.id.resize(n_);
  tag_.download(owned.tag.data(), n_);
  id_.download(owned.id.data(), n_);
  owned.at.reserve(n_);
  for (std::size_t i = 0; i < n_; ++i)
    if (!tag_is_ghost(owned.tag[i])) owned.at.push_back(i);
  return owned;
}

template <class Real>
void GpuEngineT<Real>::copy_particles(ParticleSet& out) {
  const OwnedParticles owned = download_owned();
  const std::vector<std::uint32_t>& tags = owned.tag;
  const std::vector<std::int32_t>& ids = owned.id;
  const std::vector<std::size_t>& at = owned.at;
  std::vector<Real4<Real>> x(n_), low(n_), v(n_), sa(n_), sb(n_), ae(n_);
  position_mass_.download(x.data(), n_);
  position_low_density_next_.download(low.data(), n_);
  velocity_density_.download(v.data(), n_);
  stress_a_.download(sa.data(), n_);
  stress_b_.download(sb.data(), n_);
  acceleration_strain_.download(ae.data(), n_);
  out.resize(at.size());
  for (std::size_t k = 0; k < at.size(); ++k) {
    const std::size_t i = at[k];
    out.x[k] = static_cast<double>(x[i].x) + static_cast<double>(low[i].x);
    out.y[k] = static_cast<double>(x[i].y) + static_cast<double>(low[i].y);
    out.z[k] = static_cast<double>(x[i].z) + static_cast<double>(low[i].z);
    out.mass[k] = x[i].w;
    out.vx[k] = v[i].x; out.vy[k] = v[i].y; out.vz[k] = v[i].z; out.density[k] = v[i].w;
    out.sxx[k] = sa[i].x; out.syy[k] = sa[i].y; out.szz[k] = sa[i].z; out.sxy[k] = sa[i].w;
    out.syz[k] = sb[i].x; out.sxz[k] = sb[i].y;
    out.plastic_strain[k] = ae[i].w;
    out.kind[k] = tag_kind(tags[i]);
    out.body_id[k] = tag_body(tags[i]);
    out.id[k] = ids[i];
    out.body_rx[k] = out.body_ry[k] = out.body_rz[k] = 0;
  }
}

template class GpuEngineT<float>;
template class GpuEngineT<double>;

}  // namespace detail

using detail::GpuEngineT;

bool gpu_engine_built() { return true; }

bool gpu_usable(std::string* why, int device) {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess) {
    (void)cudaGetLastError();
    // Without an NVIDIA driver the runtime answers "driver version is insufficient" (error 35),
    // which would send a user of a machine without a GPU looking for a driver update.
    std::error_code ec;
    const bool driver_loaded = std::filesystem::exists("/proc/driver/nvidia/version", ec);
    if (why) {
      if (!driver_loaded && (e == cudaErrorInsufficientDriver || e == cudaErrorNoDevice))
        *why = "no GPU here: no NVIDIA driver is loaded (/proc/driver/nvidia/version does not exist)";
      else if (e == cudaErrorInsufficientDriver)
        *why = "no usable GPU: the NVIDIA driver is older than this build's CUDA runtime (" +
               std::string(cudaGetErrorString(e)) + "); update the driver";
      else if (e == cudaErrorNoDevice)
        *why = "no GPU here: the NVIDIA driver finds no CUDA device";
      else
        *why = std::string("no usable CUDA device: ") + cudaGetErrorString(e);
    }
    return false;
  }
  if (count <= device) {
    if (why) *why = "no CUDA device " + std::to_string(device) + " (" + std::to_string(count) + " found)";
    return false;
  }
  cudaDeviceProp p{};
  if (cudaGetDeviceProperties(&p, device) != cudaSuccess || p.major < 7) {
    (void)cudaGetLastError();
    if (why) *why = "CUDA device " + std::to_string(device) + " is older than compute capability 7.5";
    return false;
  }
  return true;
}

std::string gpu_description(int device) {
  cudaDeviceProp p{};
  if (cudaGetDeviceProperties(&p, device) != cudaSuccess) {
    (void)cudaGetLastError();
    return "unknown CUDA device";
  }
  std::ostringstream s;
  s << p.name << ", compute capability " << p.major << "." << p.minor << ", " << p.multiProcessorCount << " SMs, "
    << static_cast<double>(p.totalGlobalMem) / 1073741824.0 << " GiB";
  return s.str();
}

double gpu_free_memory_bytes(int device) {
  if (cudaSetDevice(device) != cudaSuccess) {
    (void)cudaGetLastError();
    return 0;
  }
  std::size_t free_b = 0, total_b = 0;
  if (cudaMemGetInfo(&free_b, &total_b) != cudaSuccess) {
    (void)cudaGetLastError();
    return 0;
  }
  return static_cast<double>(free_b);
}


std::unique_ptr<GpuEngine> make_gpu_engine(const Scene& scene, const ParticleSet& particles,
                                           const GpuEngineOptions& options) {
  if (options.precision == GpuPrecision::float64)
    return std::make_unique<GpuEngineT<double>>(scene, particles, options);
  return std::make_unique<GpuEngineT<float>>(scene, particles, options);
}

}  // namespace sph::solver
