// Symmetry planes on the CPU engine (issue 16 item 1; sph/physics/symmetry.hpp,
// reference/src/mirror_domain.cpp): the half and quarter domains reproduce the full domain's
// run (every particle's fields, the whole body's force and depth, the whole domain's energy)
// to round-off; the ghosts are the mirror images of their sources and cover the search radius;
// soil that crosses a plane comes back as its image; a restarted symmetric run is bit-identical.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "compare.hpp"
#include "sph/io/checkpoint_writer.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/reference/mirror_domain.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/scene/scene_enums.hpp"
#include "sph/scene/scene_loader.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

using sph::test::same_bits;

using sph::DomainSymmetry;

/// The small footpad impact, fast enough for the lists to be rebuilt many times; with
/// `hemisphere`, a hemisphere-nosed body instead of the cylinder.
sph::Scene impact(DomainSymmetry symmetry, bool hemisphere = false,
                  sph::BoundaryTreatment treatment = sph::BoundaryTreatment::constitutive_points) {
  sph::Scene s = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0.0, 0.0, -3.0});
  s.domain.symmetry = symmetry;
  s.numerics.boundary_treatment = treatment;
  if (hemisphere) {
    s.bodies[0].shape = sph::BodyShape::hemisphere_nosed;
    s.bodies[0].height_m = 0.05;
  }
  return s;
}

/// A particle's initial position, to 1 nm: the same particle in a symmetric and in the full run.
using Place = std::tuple<long, long, long>;
Place place_of(double x, double y, double z) {
  return {std::lround(x * 1e9), std::lround(y * 1e9), std::lround(z * 1e9)};
}

struct SymmetryRun {
  sph::ParticleSet initial, final_state;
  double peak_force = -1e300, max_depth = -1e300;
  sph::StepDiagnostics diagnostics;
};

SymmetryRun run(DomainSymmetry symmetry, double duration, bool hemisphere = false,
                sph::BoundaryTreatment treatment = sph::BoundaryTreatment::constitutive_points) {
  const sph::Scene scene = impact(symmetry, hemisphere, treatment);
  SymmetryRun r;
  r.initial = sph::generate_particles(scene);
  sph::reference::CpuEngine engine(scene, r.initial);
  engine.release_bodies();
  while (engine.time() < duration) {
    engine.step();
    const sph::BodyDiagnostics b = engine.body_diagnostics()[0];
    r.peak_force = std::max(r.peak_force, b.force.z);
    r.max_depth = std::max(r.max_depth, scene.domain.bed_size_m[2] - b.lowest_point_z);
  }
  engine.copy_particles(r.final_state);
  r.diagnostics = engine.diagnostics();
  return r;
}

void expect_symmetric_runs_give_the_full_one(bool hemisphere,
                                             sph::BoundaryTreatment treatment = sph::BoundaryTreatment::constitutive_points,
                                             std::vector<DomainSymmetry> symmetries = {DomainSymmetry::half,
                                                                                       DomainSymmetry::quarter}) {
  const double duration = 0.006;
  const SymmetryRun full = run(DomainSymmetry::none, duration, hemisphere, treatment);
  std::map<Place, std::size_t> full_index;  // initial place -> index in full.final_state
  for (std::size_t k = 0; k < full.final_state.size(); ++k) {
    const auto i = static_cast<std::size_t>(full.final_state.id[k]);
    full_index[place_of(full.initial.x[i], full.initial.y[i], full.initial.z[i])] = k;
  }
  ASSERT_GT(full.peak_force, 10.0);
  for (DomainSymmetry symmetry : symmetries) {
    SCOPED_TRACE(std::string("domain.symmetry ") + sph::to_string(symmetry));
    const SymmetryRun part = run(symmetry, duration, hemisphere, treatment);
    const double factor = symmetry == DomainSymmetry::half ? 2.0 : 4.0;
    EXPECT_NEAR(static_cast<double>(part.initial.size()) * factor, static_cast<double>(full.initial.size()),
                0.02 * static_cast<double>(full.initial.size()))
        << "the computed part is 1/" << factor << " of the particles (the walls on the planes go)";
    // Every computed particle against the same particle of the full run.
    std::vector<double> a, b;
    for (std::size_t k = 0; k < part.final_state.size(); ++k) {
      const auto i = static_cast<std::size_t>(part.final_state.id[k]);
      const auto it = full_index.find(place_of(part.initial.x[i], part.initial.y[i], part.initial.z[i]));
      ASSERT_NE(it, full_index.end()) << "particle " << i << " has no counterpart in the full domain";
      const sph::ParticleSet& p = part.final_state;
      const sph::ParticleSet& q = full.final_state;
      const std::size_t j = it->second;
      for (double v : {p.x[k], p.y[k], p.z[k], p.vx[k], p.vy[k], p.vz[k], p.sxx[k], p.syy[k], p.szz[k], p.sxy[k],
                       p.syz[k], p.sxz[k], p.density[k]})
        a.push_back(v);
      for (double v : {q.x[j], q.y[j], q.z[j], q.vx[j], q.vy[j], q.vz[j], q.sxx[j], q.syy[j], q.szz[j], q.sxy[j],
                       q.syz[j], q.sxz[j], q.density[j]})
        b.push_back(v);
    }
    const double fields = sph::verification::relative_l2(a, b);
    std::printf("%s: fields %.3g relative L2; peak force %.12g N (full %.12g); max depth %.12g m (full %.12g); total "
                "energy %.12g J (full %.12g)\n",
                sph::to_string(symmetry), fields, part.peak_force, full.peak_force, part.max_depth, full.max_depth,
                part.diagnostics.energy.total(), full.diagnostics.energy.total());
    EXPECT_LT(fields, sph::test::kMirrorRoundOff) << "particle fields";
    EXPECT_TRUE(sph::test::relative_close(part.peak_force, full.peak_force, sph::test::kMirrorRoundOff));
    EXPECT_TRUE(sph::test::relative_close(part.max_depth, full.max_depth, sph::test::kMirrorRoundOff));
    const sph::EnergyBudget& e = part.diagnostics.energy;
    const sph::EnergyBudget& f = full.diagnostics.energy;
    for (auto [name, x, y] : {std::tuple{"kinetic soil", e.kinetic_soil, f.kinetic_soil},
                              std::tuple{"kinetic bodies", e.kinetic_bodies, f.kinetic_bodies},
                              std::tuple{"elastic", e.elastic, f.elastic},
                              std::tuple{"plastic", e.plastic_dissipated, f.plastic_dissipated},
                              std::tuple{"viscous", e.viscous_dissipated, f.viscous_dissipated}})
      EXPECT_TRUE(sph::test::relative_close(x, y, sph::test::kMirrorRoundOff)) << name << ": " << x << " vs " << y;
    EXPECT_NEAR(part.diagnostics.momentum.z, full.diagnostics.momentum.z,
                sph::test::kMirrorRoundOff * std::fabs(full.diagnostics.momentum.z) + 1e-12);
    EXPECT_EQ(part.diagnostics.momentum.x, 0.0) << "normal to the x plane: cancels";
  }
}

TEST(Symmetry, HalfAndQuarterDomainsGiveTheFullDomainsRun) { expect_symmetric_runs_give_the_full_one(false); }

TEST(Symmetry, HalfAndQuarterDomainsGiveTheFullDomainsRunForAHemisphereNose) {
  expect_symmetric_runs_give_the_full_one(true);
}

// Every other boundary treatment (issue 17 item 1): the quarter domain still gives the full
// domain's run, the extrapolated boundary stress (adami) included, which needs the ghosts
// refreshed once more between passes A and B.
TEST(Symmetry, QuarterDomainGivesTheFullDomainsRunUnderEveryBoundaryTreatment) {
  for (sph::BoundaryTreatment t : sph::enum_values<sph::BoundaryTreatment>()) {
    if (t == sph::BoundaryTreatment::constitutive_points) continue;  // the tests above
    SCOPED_TRACE(std::string("boundary_treatment ") + sph::to_string(t));
    expect_symmetric_runs_give_the_full_one(false, t, {DomainSymmetry::quarter});
  }
}

TEST(Symmetry, GhostsAreTheMirrorImagesOfTheirSourcesAndCoverTheSearchRadius) {
  const sph::Scene scene = impact(DomainSymmetry::quarter);
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  engine.release_bodies();
  for (int s = 0; s < 60; ++s) engine.step();
  const sph::reference::MirrorDomain* mirror = engine.mirror_domain();
  ASSERT_NE(mirror, nullptr);
  const sph::ParticleSet& p = engine.particles();
  const std::size_t owned = engine.owned_count();
  const std::size_t ghosts = p.size() - owned;
  ASSERT_EQ(mirror->sources().size(), ghosts);
  ASSERT_GT(ghosts, 0u);
  const sph::MirrorPlanes<double> planes = sph::mirror_planes(scene);
  // At the end of a step: positions, density and stress as the momentum pass read them (the
  // closing kick changed the sources' velocities since).
  std::size_t wrong = 0;
  for (std::size_t g = 0; g < ghosts; ++g) {
    const std::size_t i = mirror->sources()[g], k = owned + g;
    const sph::MirrorMask m = mirror->masks()[g];
    const sph::Vec3<double> image = sph::mirror_point(sph::Vec3<double>{p.x[i], p.y[i], p.z[i]}, m, planes);
    const sph::Sym3<double> s = sph::mirror_tensor(sph::Sym3<double>{p.sxx[i], p.syy[i], p.szz[i], p.sxy[i], p.syz[i], p.sxz[i]}, m);
    wrong += !(p.x[k] == image.x && p.y[k] == image.y && p.z[k] == image.z && p.density[k] == p.density[i] &&
               p.mass[k] == p.mass[i] && p.kind[k] == p.kind[i] && p.id[k] == p.id[i] && p.sxx[k] == s.xx &&
               p.syy[k] == s.yy && p.szz[k] == s.zz && p.sxy[k] == s.xy && p.syz[k] == s.yz && p.sxz[k] == s.xz);
  }
  EXPECT_EQ(wrong, 0u) << "ghosts that are not the image of their source";
  // The ghosts were chosen at the last list build, within the search radius 2h + skin; since
  // then no particle moved more than skin/2. So every owned particle within the kernel support
  // 2h of a plane has its ghost (no pair is missed), none farther than 2h + 1.5 skin has one, and
  // no owned particle lies beyond a plane.
  std::map<std::pair<std::size_t, int>, int> count;
  for (std::size_t g = 0; g < ghosts; ++g) ++count[{mirror->sources()[g], mirror->masks()[g]}];
  const double support = 2.0 * scene.smoothing_length_m();
  const double farthest = engine.search_radius() + 0.5 * (engine.search_radius() - support);
  std::size_t missing = 0, extra = 0, beyond = 0;
  for (std::size_t i = 0; i < owned; ++i) {
    beyond += p.x[i] < planes.x0 || p.y[i] < planes.y0;
    const double dx = p.x[i] - planes.x0, dy = p.y[i] - planes.y0;
    const bool must[3] = {dx < support, dy < support, dx < support && dy < support};
    const bool may[3] = {dx < farthest, dy < farthest, dx < farthest && dy < farthest};
    for (int m = 1; m <= 3; ++m) {
      const int c = count[{i, m}];
      missing += must[m - 1] && c != 1;
      extra += (!may[m - 1] && c != 0) || c > 1;
    }
  }
  EXPECT_EQ(extra, 0u);
  EXPECT_EQ(beyond, 0u);
  EXPECT_EQ(missing, 0u);
}

TEST(Symmetry, SoilThatCrossesAPlaneComesBackAsItsImage) {
  const sph::Scene scene = impact(DomainSymmetry::half);
  sph::ParticleSet p = sph::generate_particles(scene);
  const sph::MirrorPlanes<double> planes = sph::mirror_planes(scene);
  // The soil particle nearest the plane, moved 0.3 dp beyond it, moving away from it, sheared.
  std::size_t i = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.kind[k] == static_cast<std::uint8_t>(sph::ParticleKind::soil) && p.x[k] < p.x[i]) i = k;
  const double dp = scene.numerics.particle_spacing_m;
  p.x[i] = planes.x0 - 0.3 * dp;
  p.vx[i] = -0.5;
  p.vy[i] = 0.25;
  p.sxy[i] = 7.0;
  p.sxz[i] = 3.0;
  p.syz[i] = 2.0;
  const std::int64_t id = p.id[i];
  sph::reference::CpuEngine engine(scene, p);  // the first list build folds it back
  ASSERT_EQ(engine.mirror_domain()->folded(), 1);
  const sph::ParticleSet& q = engine.particles();
  std::size_t k = 0;
  while (k < engine.owned_count() && q.id[k] != id) ++k;
  ASSERT_LT(k, engine.owned_count());
  EXPECT_DOUBLE_EQ(q.x[k], planes.x0 + 0.3 * dp);
  EXPECT_EQ(q.vx[k], 0.5);
  EXPECT_EQ(q.vy[k], 0.25);
  EXPECT_EQ(q.sxy[k], -7.0);
  EXPECT_EQ(q.sxz[k], -3.0);
  EXPECT_EQ(q.syz[k], 2.0);
}

TEST(Symmetry, ARestartedQuarterRunIsBitIdentical) {
  const sph::Scene scene = impact(DomainSymmetry::quarter);
  const sph::ParticleSet initial = sph::generate_particles(scene);
  const int half = 60;
  sph::reference::CpuEngine straight(scene, initial);
  straight.release_bodies();
  for (int s = 0; s < 2 * half; ++s) straight.step();
  sph::reference::CpuEngine first(scene, initial);
  first.release_bodies();
  for (int s = 0; s < half; ++s) first.step();
  sph::io::Checkpoint c;
  c.scene_yaml = sph::resolved_scene_yaml(scene);
  first.save_state(c.engine);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sph-mirror-restart-" + std::to_string(::getpid()));
  const sph::io::Checkpoint back = sph::io::read_checkpoint(sph::io::write_checkpoint(dir.string(), c, 1));
  std::filesystem::remove_all(dir);
  sph::reference::CpuEngine second(scene, initial);
  second.restore_state(back.engine);
  for (int s = 0; s < half; ++s) second.step();
  EXPECT_GT(straight.neighbour_list_builds(), first.neighbour_list_builds()) << "lists rebuilt after the restart";
  const sph::ParticleSet& a = straight.particles();
  const sph::ParticleSet& b = second.particles();
  EXPECT_TRUE(same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z)) << "positions, ghosts included";
  EXPECT_TRUE(same_bits(a.vx, b.vx) && same_bits(a.vz, b.vz)) << "velocities";
  EXPECT_TRUE(same_bits(a.sxx, b.sxx) && same_bits(a.sxz, b.sxz)) << "stresses";
  EXPECT_EQ(straight.body_diagnostics()[0].force.z, second.body_diagnostics()[0].force.z);
  EXPECT_EQ(straight.diagnostics().energy.total(), second.diagnostics().energy.total());
}

}  // namespace
