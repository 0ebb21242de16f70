#include "sph/bodies/host_rigid_body.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

HostRigidBody make_host_rigid_body(const BodyParams& b, double z_surface, double share) {
  HostRigidBody body;
  body.geometry = BodyGeometry::from(b);
  const MassProperties mp = mass_properties(body.geometry, b.mass_kg);
  body.state.mass = share * b.mass_kg;
  body.state.inertia_body = share * mp.principal_inertia;
  body.com_body_frame = mp.centre_of_mass;
  body.state.position = Vec3<double>{b.position_xy_m[0], b.position_xy_m[1], z_surface + b.initial_gap_m} +
                        mp.centre_of_mass;
  body.initial_velocity = {b.velocity_m_s[0], b.velocity_m_s[1], b.velocity_m_s[2]};
  body.initial_angular_velocity = {b.angular_velocity_rad_s[0], b.angular_velocity_rad_s[1],
                                   b.angular_velocity_rad_s[2]};
  body.scene_motion = b.motion;
  body.state.motion = b.motion;
  return body;
}

void release(HostRigidBody& b) {
  b.state.motion = b.scene_motion;
  b.state.velocity = b.initial_velocity;
  b.state.angular_velocity = b.initial_angular_velocity;
  if (b.scene_motion == BodyMotion::vertical) {
    b.state.velocity.x = b.state.velocity.y = 0;
    b.state.angular_velocity = {};
  }
  if (b.scene_motion == BodyMotion::fixed) {
    b.state.velocity = {};
    b.state.angular_velocity = {};
  }
}

void kick(HostRigidBody& b, const Vec3<double>& gravity, double half_dt) {
  if (b.state.motion == BodyMotion::prescribed)
    b.drive_work -= half_dt * dot(b.force + b.state.mass * gravity, b.state.velocity);
  sph::kick(b.state, b.force, b.torque, gravity, half_dt);
}

void hold(HostRigidBody& b) {
  b.state.motion = BodyMotion::fixed;
  b.state.velocity = {};
  b.state.angular_velocity = {};
}

BodyDiagnostics diagnose(const HostRigidBody& b, double gravity) {
  BodyDiagnostics d;
  d.position = b.state.position;
  d.velocity = b.state.velocity;
  d.angular_velocity = b.state.angular_velocity;
  d.orientation = b.state.orientation;
  d.force = b.force;
  d.torque = b.torque;
  d.axial_force_parts = b.axial_force_parts;
  Vec3<double> acc = (1.0 / b.state.mass) * b.force + Vec3<double>{0.0, 0.0, -gravity};
  if (b.state.motion == BodyMotion::fixed || b.state.motion == BodyMotion::prescribed) acc = {};
  if (b.state.motion == BodyMotion::vertical) acc.x = acc.y = 0;
  d.acceleration = acc;
  d.lowest_point_z = lowest_point_z(b.geometry, b.state.position, b.state.orientation, b.com_body_frame);
  return d;
}

double kinetic_energy(const HostRigidBody& b) {
  const Vec3<double> w = rotate_inverse(b.state.orientation, b.state.angular_velocity);
  const Vec3<double>& i = b.state.inertia_body;
  return 0.5 * b.state.mass * norm2(b.state.velocity) + 0.5 * (i.x * w.x * w.x + i.y * w.y * w.y + i.z * w.z * w.z);
}

void add_bodies(StepDiagnostics& d, const std::vector<HostRigidBody>& bodies, double gravity, double& max_speed2) {
  for (const HostRigidBody& b : bodies) {
    d.bodies.push_back(diagnose(b, gravity));
    d.energy.kinetic_bodies += kinetic_energy(b);
    d.energy.gravitational += b.state.mass * gravity * b.state.position.z;
    d.energy.drive_work += b.drive_work;
    d.momentum += b.state.mass * b.state.velocity;
    max_speed2 = std::max(max_speed2, norm2(b.state.velocity));
  }
}

BodyState body_state(const HostRigidBody& b) {
  BodyState s;
  s.position = b.state.position;
  s.velocity = b.state.velocity;
  s.angular_velocity = b.state.angular_velocity;
  s.orientation = b.state.orientation;
  s.motion = b.state.motion;
  s.force = b.force;
  s.torque = b.torque;
  s.drive_work = b.drive_work;
  return s;
}

void restore_body_state(HostRigidBody& b, const BodyState& s) {
  b.state.position = s.position;
  b.state.velocity = s.velocity;
  b.state.angular_velocity = s.angular_velocity;
  b.state.orientation = s.orientation;
  b.state.motion = s.motion;
  b.force = s.force;
  b.torque = s.torque;
  b.drive_work = s.drive_work;
}

double bed_surface_z(const Scene& scene) {
  const double dp = scene.numerics.particle_spacing_m;
  return std::floor(scene.domain.bed_size_m[2] / dp + 0.5) * dp;
}

}  // namespace sph
