// The GPU engine's symmetry planes (scene domain.symmetry; the rules: sph/physics/symmetry.hpp;
// the kernels: mirror_kernels.cuh). All on the device: at each sort the ghosts of the last one
// are dropped (a stable compaction of the owned particles), the soil that crossed a plane is
// folded back, and a ghost is appended for every owned particle within the search radius of a
// plane; the sort then orders ghosts and owned particles together by cell, and before each pass
// one kernel copies every ghost's source fields, reflected. Why the halo is wide enough: the
// ghosts cover the search radius 2h + margin of the sort, and between two sorts no particle (nor
// its image) moves more than half the margin.
#include <cub/device/device_scan.cuh>

#include "gpu_engine_t.cuh"

namespace sph::solver::detail {

namespace {

/// `buffer` holds at least n entries, its first `keep` kept.
template <class T>
void grow_keeping(DeviceBuffer<T>& buffer, std::size_t n, std::size_t keep, const char* name) {
  if (n <= buffer.size()) return;
  DeviceBuffer<T> bigger(n + n / 4 + 64, name);
  if (keep > 0) SPH_CUDA_CHECK(cudaMemcpy(bigger.get(), buffer.get(), keep * sizeof(T), cudaMemcpyDeviceToDevice));
  buffer.swap(bigger);
}

}  // namespace

template <class Real>
std::size_t GpuEngineT<Real>::mirror_select(MirrorMask mask, bool ghosts, DeviceBuffer<std::uint32_t>& out,
                                            std::size_t base) {
  if (n_ == 0) return 0;
  const auto n = static_cast<std::uint32_t>(n_);
  grow_keeping(mirror_flags_, n_, 0, "mirror flags");
  grow_keeping(mirror_offsets_, n_, 0, "mirror offsets");
  mirror_flags_kernel<Real><<<blocks_for(n_, 256), 256>>>(view(), planes_, search_radius_, mask, ghosts,
                                                          mirror_flags_.get());
  SPH_CUDA_CHECK_LAUNCH("mirror_flags_kernel");
  std::size_t temp_bytes = 0;
  SPH_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, temp_bytes, mirror_flags_.get(), mirror_offsets_.get(),
                                               static_cast<int>(n)));
  grow_keeping(mirror_scan_temp_, temp_bytes, 0, "mirror scan temporary storage");
  temp_bytes = mirror_scan_temp_.size();
  SPH_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(mirror_scan_temp_.get(), temp_bytes, mirror_flags_.get(),
                                               mirror_offsets_.get(), static_cast<int>(n)));
  std::uint32_t last_offset = 0, last_flag = 0;
  SPH_CUDA_CHECK(cudaMemcpy(&last_offset, mirror_offsets_.get() + (n - 1), sizeof last_offset, cudaMemcpyDeviceToHost));
  SPH_CUDA_CHECK(cudaMemcpy(&last_flag, mirror_flags_.get() + (n - 1), sizeof last_flag, cudaMemcpyDeviceToHost));
  const std::size_t count = static_cast<std::size_t>(last_offset) + last_flag;
  grow_keeping(out, base + count, base, "mirror indices");
  mirror_scatter_kernel<<<blocks_for(n_, 256), 256>>>(mirror_flags_.get(), mirror_offsets_.get(), n, out.get() + base);
  SPH_CUDA_CHECK_LAUNCH("mirror_scatter_kernel");
  return count;
}

template <class Real>
void GpuEngineT<Real>::rebuild_mirror_ghosts() {
  // 1. The ghosts of the last sort go: the owned particles, in their order, to the front.
  if (n_ > owned_) {
    const std::size_t kept = mirror_select(0, false, order_[1], 0);
    if (kept != owned_) throw std::logic_error("GPU engine: the mirror ghosts are not the engine's");
    const std::uint32_t* keep = order_[1].get();
    const unsigned g = blocks_for(owned_, 256);
    const auto owned = static_cast<std::uint32_t>(owned_);
    for (auto [name, f] : fields4()) {
      (void)name;
      gather_kernel<<<g, 256>>>(f->get(), keep, owned, scratch4_.get());
      f->swap(scratch4_);
    }
    gather_kernel<<<g, 256>>>(tag_.get(), keep, owned, scratch_u32_.get());
    tag_.swap(scratch_u32_);
    gather_kernel<<<g, 256>>>(reinterpret_cast<const std::uint32_t*>(id_.get()), keep, owned, scratch_u32_.get());
    SPH_CUDA_CHECK(cudaMemcpy(id_.get(), scratch_u32_.get(), owned_ * sizeof(std::int32_t), cudaMemcpyDeviceToDevice));
    SPH_CUDA_CHECK_LAUNCH("gather_kernel (mirror ghosts dropped)");
    n_ = owned_;
  }
  // 2. Soil beyond a plane comes back as its image.
  mirror_fold_kernel<Real><<<blocks_for(n_, 256), 256>>>(view(), planes_);
  SPH_CUDA_CHECK_LAUNCH("mirror_fold_kernel");
  // 3. The ghosts: across x, across y, across both, each group in the owned order.
  std::size_t ghosts = 0;
  for (MirrorMask mask : {kMirrorX, kMirrorY, kMirrorXY}) {
    if (((mask & kMirrorX) && !planes_.x) || ((mask & kMirrorY) && !planes_.y)) continue;
    const std::size_t count = mirror_select(mask, true, mirror_source_, ghosts);
    grow_keeping(mirror_mask_, ghosts + count, ghosts, "mirror planes");
    if (count > 0) SPH_CUDA_CHECK(cudaMemset(mirror_mask_.get() + ghosts, mask, count * sizeof(MirrorMask)));
    ghosts += count;
  }
  ensure_capacity(owned_ + ghosts, true);
  n_ = owned_ + ghosts;
  mirror_ghosts_ = ghosts;
  if (ghosts > 0) {
    mirror_append_kernel<Real><<<blocks_for(ghosts, 256), 256>>>(view(), mirror_source_.get(), mirror_mask_.get(),
                                                                 static_cast<std::uint32_t>(ghosts),
                                                                 static_cast<std::uint32_t>(owned_), planes_);
    SPH_CUDA_CHECK_LAUNCH("mirror_append_kernel");
  }
}

template <class Real>
void GpuEngineT<Real>::locate_mirror_ghosts(const std::uint32_t* order, std::uint32_t* spare) {
  if (mirror_ghosts_ == 0) return;
  invert_order_kernel<<<blocks_for(n_, 256), 256>>>(order, static_cast<std::uint32_t>(n_), spare);
  SPH_CUDA_CHECK_LAUNCH("invert_order_kernel (mirror)");
  grow_keeping(mirror_source_at_, mirror_ghosts_, 0, "mirror source positions");
  grow_keeping(mirror_ghost_at_, mirror_ghosts_, 0, "mirror ghost positions");
  mirror_locate_kernel<<<blocks_for(mirror_ghosts_, 256), 256>>>(spare, mirror_source_.get(),
                                                                 static_cast<std::uint32_t>(mirror_ghosts_),
                                                                 static_cast<std::uint32_t>(owned_),
                                                                 mirror_source_at_.get(), mirror_ghost_at_.get());
  SPH_CUDA_CHECK_LAUNCH("mirror_locate_kernel");
}

template <class Real>
void GpuEngineT<Real>::refresh_mirror_ghosts(HaloStage stage) {
  if (mirror_ghosts_ == 0) return;
  const MirrorFields what = stage == HaloStage::momentum ? MirrorFields::stresses : MirrorFields::kinematics;
  mirror_refresh_kernel<Real><<<blocks_for(mirror_ghosts_, 256), 256>>>(
      view(), mirror_source_at_.get(), mirror_ghost_at_.get(), mirror_mask_.get(),
      static_cast<std::uint32_t>(mirror_ghosts_), planes_, what);
  SPH_CUDA_CHECK_LAUNCH("mirror_refresh_kernel");
}

template class GpuEngineT<float>;
template class GpuEngineT<double>;

}  // namespace sph::solver::detail
