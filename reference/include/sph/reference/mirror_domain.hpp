#pragma once
// The CPU engine's symmetry planes (scene domain.symmetry; the rules: sph/physics/symmetry.hpp)
// as a CpuDomain of one subdomain: its ghosts are the mirror images of the particles near the
// planes, built at each neighbour-list build and refreshed before each pass; sums and maxima are
// its own. A CpuEngine whose scene has symmetry makes one for itself (it cannot also be a
// subdomain of an MPI run).
#include <cstdint>
#include <vector>

#include "sph/physics/symmetry.hpp"
#include "sph/reference/cpu_domain.hpp"

namespace sph::reference {

class MirrorDomain final : public CpuDomain {
 public:
  explicit MirrorDomain(const MirrorPlanes<double>& planes) : planes_(planes) {}

  void sum(double*, std::size_t) override {}
  void max(double*, std::size_t) override {}
  /// Folds every owned soil particle that crossed a plane back as its mirror image.
  void migrate(CpuEngine& engine) override;
  /// Appends a mirror ghost of every owned particle within the search radius of a plane
  /// (across x, across y, and across both near the corner), in that order, each group in owned
  /// order.
  void build_halo(CpuEngine& engine) override;
  void refresh(CpuEngine& engine, HaloStage stage) override;
  InstabilityReport agree_on_instability(const InstabilityReport& local) override { return local; }
  std::size_t global_particle_count(std::size_t owned) override { return owned; }
  /// The ghosts' sources and planes ride along as mirror_source and mirror_mask (no "ranks": a
  /// symmetric run is one process).
  void gather_state(const StateRecord& local, StateRecord& gathered) override;
  StateRecord scatter_state(const StateRecord& gathered) override;

  /// Owned index each ghost mirrors, and across which planes (kMirrorX, kMirrorY, kMirrorXY).
  const std::vector<std::uint32_t>& sources() const { return sources_; }
  const std::vector<MirrorMask>& masks() const { return masks_; }
  /// Soil particles folded back across a plane so far.
  std::int64_t folded() const { return folded_; }

 private:
  MirrorPlanes<double> planes_;
  std::vector<std::uint32_t> sources_;
  std::vector<MirrorMask> masks_;
  std::int64_t folded_ = 0;
};

}  // namespace sph::reference
