#include "sph/particles/particle_set.hpp"

namespace sph {

namespace {
template <class F>
void for_each_array(ParticleSet& p, F&& f) {
  f(p.x); f(p.y); f(p.z); f(p.vx); f(p.vy); f(p.vz); f(p.mass); f(p.density);
  f(p.sxx); f(p.syy); f(p.szz); f(p.sxy); f(p.syz); f(p.sxz); f(p.plastic_strain);
  f(p.kind); f(p.body_id); f(p.id); f(p.body_rx); f(p.body_ry); f(p.body_rz);
}
}  // namespace

void ParticleSet::resize(std::size_t n) {
  for_each_array(*this, [n](auto& v) { v.resize(n); });
}

void ParticleSet::reserve(std::size_t n) {
  for_each_array(*this, [n](auto& v) { v.reserve(n); });
}

void ParticleSet::push(double px, double py, double pz, double m, double rho, ParticleKind k, std::int32_t body) {
  const auto index = static_cast<std::int64_t>(x.size());
  x.push_back(px); y.push_back(py); z.push_back(pz);
  vx.push_back(0); vy.push_back(0); vz.push_back(0);
  mass.push_back(m); density.push_back(rho);
  sxx.push_back(0); syy.push_back(0); szz.push_back(0); sxy.push_back(0); syz.push_back(0); sxz.push_back(0);
  plastic_strain.push_back(0);
  kind.push_back(static_cast<std::uint8_t>(k));
  body_id.push_back(body);
  id.push_back(index);
  body_rx.push_back(0); body_ry.push_back(0); body_rz.push_back(0);
}

SnapshotView ParticleSet::view(double time_s, std::int64_t step) const {
  SnapshotView v;
  v.time_s = time_s;
  v.step = step;
  v.count = size();
  v.position[0] = x.data(); v.position[1] = y.data(); v.position[2] = z.data();
  v.velocity[0] = vx.data(); v.velocity[1] = vy.data(); v.velocity[2] = vz.data();
  v.density = density.data();
  v.stress[0] = sxx.data(); v.stress[1] = syy.data(); v.stress[2] = szz.data();
  v.stress[3] = sxy.data(); v.stress[4] = syz.data(); v.stress[5] = sxz.data();
  v.plastic_strain = plastic_strain.data();
  v.kind = kind.data();
  v.body_id = body_id.data();
  v.particle_id = id.data();
  return v;
}

}  // namespace sph
