// The boundary treatments' pointwise rules (physics/boundary/, issue 17 item 1), without an
// engine: every treatment's pair forces are equal and opposite (so momentum is conserved by
// construction, whichever side of a soil-boundary pair is the target); the Adami
// extrapolation reproduces a hydrostatic state at a wall exactly and adds the wall-acceleration
// term with the right sign; the dynamic boundary's equation of state never pulls; pass A's
// stress source per treatment.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "sph/physics/formulation.hpp"
#include "sph/physics/material.hpp"
#include "sph/physics/pair_terms.hpp"

namespace {

using sph::MomentumPoint;
using sph::PairSide;
using sph::ParticleKind;
using sph::Sym3;
using sph::Vec3;

constexpr double kRoundOff = 1e-12;  // relative: a handful of double operations per component

PairSide side(ParticleKind k, int body = -1) { return PairSide{static_cast<std::uint8_t>(k), body}; }

MomentumPoint<double> random_point(std::mt19937& rng, Vec3<double> where) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MomentumPoint<double> p;
  p.position = where;
  p.velocity = {u(rng), u(rng), u(rng)};
  p.density = 1700.0 * (1.0 + 0.05 * u(rng));
  p.sound_speed = 60.0;
  p.stress = {-3e4 + 1e4 * u(rng), -2e4 + 1e4 * u(rng), -5e4 + 1e4 * u(rng), 3e3 * u(rng), 3e3 * u(rng), 3e3 * u(rng)};
  p.artificial_stress = {100 * u(rng), 0, 50 * u(rng), 10 * u(rng), 0, 0};
  return p;
}

/// m_i a_ij + m_j a_ji for the pair under Boundary, with i the target and then j; `scale`:
/// |m_i a_ij|.
template <class Boundary>
Vec3<double> net_pair_force(double& scale, PairSide si, const MomentumPoint<double>& pi, double mi, PairSide sj,
                            const MomentumPoint<double>& pj, double mj, double repulsion_strength) {
  const double h = 0.0034;
  const sph::HyperbolicKernel<double> kernel(h);
  sph::MomentumParameters<double> prm{h, 1.0, 1.0, 2.55, 1.0 / kernel.value(0.002)};
  prm.repulsion_strength = repulsion_strength;
  prm.repulsion_range = 0.002;  // dp: the pair below sits at r = 1.98 mm, inside it
  const Vec3<double> x_ij = pi.position - pj.position;
  const double r = std::sqrt(sph::norm2(x_ij));
  MomentumPoint<double> a_i = pi, a_j = pj;  // i the target
  Boundary::present(si, a_i, sj, a_j);
  MomentumPoint<double> b_j = pj, b_i = pi;  // j the target
  Boundary::present(sj, b_j, si, b_i);
  const auto on_i = sph::momentum_pair<double>(a_i, a_j, mj, kernel.value(r), kernel.gradient_factor(r) * x_ij, prm);
  const auto on_j = sph::momentum_pair<double>(b_j, b_i, mi, kernel.value(r), kernel.gradient_factor(r) * (-1.0 * x_ij), prm);
  scale = mi * sph::norm(on_i.acceleration);
  return mi * (on_i.acceleration + Boundary::extra_acceleration(si, sj, x_ij, r, mi, mj, prm)) +
         mj * (on_j.acceleration + Boundary::extra_acceleration(sj, si, -1.0 * x_ij, r, mj, mi, prm));
}

TEST(BoundaryTreatments, PairForcesAreEqualAndOppositeForEveryTreatmentAndPairKind) {
  std::mt19937 rng(7);
  for (sph::BoundaryTreatment t : {sph::BoundaryTreatment::constitutive_points, sph::BoundaryTreatment::adami,
                                   sph::BoundaryTreatment::mirror, sph::BoundaryTreatment::dynamic_pressure}) {
    sph::with_boundary_treatment(t, [&](auto b) {
      using Boundary = decltype(b);
      SCOPED_TRACE(Boundary::name);
      for (double repulsion : {0.0, 16.0})
      for (auto [ki, kj] : {std::pair{ParticleKind::soil, ParticleKind::body},
                            std::pair{ParticleKind::soil, ParticleKind::wall},
                            std::pair{ParticleKind::soil, ParticleKind::soil},
                            std::pair{ParticleKind::body, ParticleKind::wall}}) {
        const MomentumPoint<double> pi = random_point(rng, {0.0, 0.0, 0.0});
        const MomentumPoint<double> pj = random_point(rng, {0.0011, -0.0007, 0.0015});
        double scale = 0;
        const Vec3<double> net = net_pair_force<Boundary>(scale, side(ki, ki == ParticleKind::body ? 0 : -1), pi, 0.0136,
                                                          side(kj, kj == ParticleKind::body ? 0 : -1), pj, 0.0121,
                                                          repulsion);
        const bool mirror_without_soil = std::string(Boundary::name) == "mirror" && ki != ParticleKind::soil;
        if (!mirror_without_soil) {  // (mirror: no stress there)
          EXPECT_GT(scale, 0.0) << "the pair must exert a force";
        }
        EXPECT_LE(sph::norm(net), kRoundOff * scale) << "kinds " << int(ki) << " " << int(kj) << ", repulsion " << repulsion;
      }
    });
  }
}

// Bui et al. (2008) Eq. 37: pushes soil and boundary apart inside r0, nothing beyond it or
// between two soil particles; equal and opposite for unequal masses.
TEST(BoundaryTreatments, RepulsiveLayerPushesApartOnlyInsideItsRangeAndOnlySoilFromBoundary) {
  const PairSide soil = side(ParticleKind::soil), wall = side(ParticleKind::wall);
  const double r0 = 0.002, d = 16.0, mi = 0.01, mj = 0.03;
  const Vec3<double> x_ij{0.0, 0.0, 0.0015};  // i above j
  const Vec3<double> a = sph::repulsive_acceleration(soil, wall, x_ij, 0.0015, mi, mj, d, r0);
  const double q = r0 / 0.0015;
  EXPECT_NEAR(a.z, d * (std::pow(q, 12) - std::pow(q, 4)) / 0.0015 * 2.0 * mj / (mi + mj), 1e-9 * a.z);
  EXPECT_GT(a.z, 0.0) << "pushes i away from j";
  const Vec3<double> b = sph::repulsive_acceleration(wall, soil, -1.0 * x_ij, 0.0015, mj, mi, d, r0);
  EXPECT_NEAR(mi * a.z + mj * b.z, 0.0, 1e-12 * mi * a.z);
  EXPECT_EQ(sph::repulsive_acceleration(soil, wall, x_ij, r0, mi, mj, d, r0).z, 0.0) << "zero at r0 (the lattice)";
  EXPECT_EQ(sph::repulsive_acceleration(soil, wall, x_ij, 0.0025, mi, mj, d, r0).z, 0.0) << "beyond r0";
  EXPECT_EQ(sph::repulsive_acceleration(soil, soil, x_ij, 0.0015, mi, mj, d, r0).z, 0.0) << "soil-soil";
  EXPECT_EQ(sph::repulsive_acceleration(soil, wall, x_ij, 0.0015, mi, mj, 0.0, r0).z, 0.0) << "off";
}

TEST(BoundaryTreatments, MirrorPresentsTheSoilParticlesOwnStressOnBothSides) {
  std::mt19937 rng(3);
  MomentumPoint<double> soil = random_point(rng, {}), body = random_point(rng, {0.001, 0, 0});
  const MomentumPoint<double> soil0 = soil;
  sph::MirrorBoundary::present(side(ParticleKind::soil), soil, side(ParticleKind::body, 0), body);
  EXPECT_EQ(body.stress.zz, soil0.stress.zz);
  EXPECT_EQ(body.density, soil0.density);
  EXPECT_EQ(soil.stress.zz, soil0.stress.zz) << "the soil side is unchanged";
  MomentumPoint<double> wall = random_point(rng, {0.001, 0, 0}), soil2 = soil0;
  sph::MirrorBoundary::present(side(ParticleKind::wall), wall, side(ParticleKind::soil), soil2);
  EXPECT_EQ(wall.stress.xy, soil0.stress.xy) << "a boundary target takes its soil neighbour's stress";
}

// A hydrostatic column above a wall particle: sigma = -rho g (z_top - z) I. The Shepard
// average alone is biased (only soil above the wall is summed); the gravity term of Adami's
// Eq. 27 cancels the bias exactly for a linear hydrostatic field.
TEST(BoundaryTreatments, AdamiExtrapolationIsExactForAHydrostaticColumnAndAddsTheWallAcceleration) {
  const double rho = 1700.0, g = 1.62, dp = 0.002, z_top = 0.3;
  const sph::HyperbolicKernel<double> kernel(1.7 * dp);
  const Vec3<double> wall{0.0, 0.0, 0.0};
  auto sums_with = [&](double rho_soil) {
    sph::ExtrapolationSums<double> sums;
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j)
        for (int k = 1; k <= 4; ++k) {
          const Vec3<double> x{i * dp, j * dp, (k - 0.5) * dp};
          const double r = std::sqrt(sph::norm2(x - wall));
          if (r >= kernel.support_radius()) continue;
          const Sym3<double> s = Sym3<double>::identity(-rho_soil * g * (z_top - x.z));
          sph::accumulate_extrapolation(sums, s, rho_soil, x - wall, kernel.value(r));
        }
    return sums;
  };
  const sph::ExtrapolationSums<double> sums = sums_with(rho);
  const Sym3<double> at_rest = sph::extrapolated_stress(sums, Vec3<double>{0.0, 0.0, -g});
  const double exact = -rho * g * z_top;
  EXPECT_NEAR(at_rest.zz, exact, 1e-12 * std::fabs(exact));
  EXPECT_NEAR(at_rest.xx, exact, 1e-12 * std::fabs(exact));
  EXPECT_NEAR(at_rest.xy, 0.0, 1e-12 * std::fabs(exact));
  const double shepard = sph::extrapolated_stress(sums, Vec3<double>{}).zz;
  EXPECT_GT(shepard, exact) << "without the gravity term the wall sees the shallower soil's average";
  // A wall accelerating up into the soil (a_w = +a z) is pressed harder: g - a_w = -(g + a).
  const double a = 50.0;
  const Sym3<double> pushing = sph::extrapolated_stress(sums, Vec3<double>{0.0, 0.0, -g - a});
  EXPECT_LT(pushing.zz, at_rest.zz);
  EXPECT_NEAR(pushing.zz - at_rest.zz, a / g * (at_rest.zz - shepard), 1e-12 * std::fabs(exact));
  // No soil neighbour: no stress.
  EXPECT_EQ(sph::extrapolated_stress(sph::ExtrapolationSums<double>{}, Vec3<double>{0, 0, -g}).zz, 0.0);
}

TEST(BoundaryTreatments, DynamicBoundaryPushesButNeverPulls) {
  const sph::BoundaryParameters<double> prm{1700.0, 60.0 * 60.0, {0.0, 0.0, -1.62}};
  EXPECT_EQ(sph::boundary_pressure(1699.0, prm), 0.0);
  EXPECT_NEAR(sph::boundary_pressure(1701.0, prm), 3600.0, 1e-9);
  EXPECT_NEAR(sph::boundary_density_at_pressure(3600.0, prm), 1701.0, 1e-12);
  EXPECT_EQ(sph::boundary_density_at_pressure(-5.0, prm), 1700.0);
  // Pass A: a boundary particle of a stretching wall stays at rho0 and zero pressure.
  const sph::DruckerPragerMaterial<double> m = sph::make_drucker_prager(1e7, 0.3, 0.698, 700.0, 0.0, sph::DpMatching::triaxial_compression);
  double rho = 1690.0;
  const auto u = sph::particle_stress_update<sph::DynamicPressureBoundary, sph::DruckerPragerModel>(
      side(ParticleKind::wall), Sym3<double>::identity(-100.0), sph::Mat3<double>{}, 1e-5, m, prm, rho);
  EXPECT_EQ(rho, 1700.0);
  EXPECT_EQ(u.stress.zz, 0.0);
  EXPECT_EQ(u.plastic_work_density, 0.0);
}

TEST(BoundaryTreatments, PassAUpdatesOnlyTheStressesATreatmentIntegrates) {
  const sph::DruckerPragerMaterial<double> m = sph::make_drucker_prager(1e7, 0.3, 0.698, 700.0, 0.0, sph::DpMatching::triaxial_compression);
  const sph::BoundaryParameters<double> prm{1700.0, 3600.0, {0.0, 0.0, -1.62}};
  sph::Mat3<double> l{};
  l.m[2][2] = -10.0;  // compression along z
  const Sym3<double> s0 = Sym3<double>::identity(-1000.0);
  sph::with_boundary_treatment(sph::BoundaryTreatment::constitutive_points, [&](auto b) {
    double rho = 1700.0;
    const auto u = sph::particle_stress_update<decltype(b), sph::DruckerPragerModel>(side(ParticleKind::body, 0), s0, l,
                                                                                     1e-5, m, prm, rho);
    EXPECT_LT(u.stress.zz, s0.zz) << "a constitutive point integrates its own stress";
  });
  for (sph::BoundaryTreatment t : {sph::BoundaryTreatment::adami, sph::BoundaryTreatment::mirror}) {
    sph::with_boundary_treatment(t, [&](auto b) {
      SCOPED_TRACE(decltype(b)::name);
      double rho = 1700.0;
      const auto on_wall = sph::particle_stress_update<decltype(b), sph::DruckerPragerModel>(side(ParticleKind::wall), s0,
                                                                                             l, 1e-5, m, prm, rho);
      EXPECT_EQ(on_wall.stress.zz, s0.zz) << "no stress memory: pass A leaves it for the extrapolation or the pair";
      const auto on_soil = sph::particle_stress_update<decltype(b), sph::DruckerPragerModel>(side(ParticleKind::soil), s0,
                                                                                             l, 1e-5, m, prm, rho);
      EXPECT_LT(on_soil.stress.zz, s0.zz) << "soil is always constitutive";
    });
  }
  EXPECT_TRUE(sph::extrapolates_stress<sph::AdamiBoundary>());
  EXPECT_FALSE(sph::extrapolates_stress<sph::MirrorBoundary>());
  EXPECT_TRUE(sph::boundary_stores_elastic_energy<sph::ConstitutivePoints>());
  EXPECT_FALSE(sph::boundary_stores_elastic_energy<sph::AdamiBoundary>());
  EXPECT_TRUE(sph::boundary_stress_from_density<sph::DynamicPressureBoundary>());
}

}  // namespace
