#pragma once
// Rigid-body dynamics (paper Eqs. 27-29) with kick-drift-kick (velocity Verlet) steps,
// shared by both engines. The body's pose is its centre of mass R0 and an orientation
// quaternion q (body frame -> world frame); its inertia is diagonal in the body frame.
#include "sph/physics/tensor.hpp"

namespace sph {

/// Which degrees of freedom a body has.
enum class BodyMotion {
  vertical,  ///< translation along z only (the paper's footpad)
  free,      ///< full six degrees of freedom
  fixed,     ///< held in place (zero velocity), e.g. during settling
  prescribed,  ///< moves at its initial velocity whatever the force (a driven plate, e.g. the
               ///< quasi-static plate-sinkage test); the force on it is still measured
};

template <class T>
struct Quaternion {
  T w{1}, x{0}, y{0}, z{0};
};

template <class T> SPH_HD Quaternion<T> operator*(const Quaternion<T>& a, const Quaternion<T>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

/// Rotates a body-frame vector to the world frame: q v q*.
template <class T> SPH_HD Vec3<T> rotate(const Quaternion<T>& q, Vec3<T> v) {
  const Vec3<T> u{q.x, q.y, q.z};
  const Vec3<T> t = T(2) * cross(u, v);
  return v + q.w * t + cross(u, t);
}
/// World-frame vector to body frame: q* v q.
template <class T> SPH_HD Vec3<T> rotate_inverse(const Quaternion<T>& q, Vec3<T> v) {
  return rotate(Quaternion<T>{q.w, -q.x, -q.y, -q.z}, v);
}

template <class T>
struct RigidBodyState {
  T mass;
  Vec3<T> inertia_body;        ///< principal moments in the body frame (kg m^2)
  Vec3<T> position;            ///< centre of mass R0 (m)
  Quaternion<T> orientation;
  Vec3<T> velocity;            ///< V (m/s)
  Vec3<T> angular_velocity;    ///< Omega in the world frame (rad/s)
  BodyMotion motion;
};

/// Velocity of a point rigidly attached to the body (Eq. 29): v = V + Omega x (r - R0).
template <class T> SPH_HD Vec3<T> point_velocity(const RigidBodyState<T>& b, Vec3<T> r) {
  return b.velocity + cross(b.angular_velocity, r - b.position);
}

/// The body's linear acceleration dV/dt = F/M + g under its motion (Eq. 27): zero for a fixed
/// or prescribed body, along z only for a vertical one.
template <class T>
SPH_HD Vec3<T> linear_acceleration(const RigidBodyState<T>& b, Vec3<T> force, Vec3<T> gravity) {
  if (b.motion == BodyMotion::fixed || b.motion == BodyMotion::prescribed) return Vec3<T>{};
  Vec3<T> acc = (T(1) / b.mass) * force + gravity;
  if (b.motion == BodyMotion::vertical) {
    acc.x = T(0);
    acc.y = T(0);
  }
  return acc;
}

/// Half kick: V += dt/2 (F/M + g), Omega += dt/2 I^-1 (tau - Omega x I Omega), Eqs. (27)-(28).
/// `force` and `torque` are the soil's (and walls') action on the body, about R0, world frame.
template <class T>
SPH_HD void kick(RigidBodyState<T>& b, Vec3<T> force, Vec3<T> torque, Vec3<T> gravity, T half_dt) {
  if (b.motion == BodyMotion::fixed) {
    b.velocity = {};
    b.angular_velocity = {};
    return;
  }
  if (b.motion == BodyMotion::prescribed) return;
  b.velocity += half_dt * linear_acceleration(b, force, gravity);
  if (b.motion == BodyMotion::vertical) {
    b.velocity.x = T(0);
    b.velocity.y = T(0);
    b.angular_velocity = {};
    return;
  }
  // Euler's equations in the body frame, I dw/dt = tau - w x I w, by the implicit midpoint
  // rule (second order, conserves |L| and the energy of torque-free motion), solved by
  // fixed-point iteration: w' = w + h I^-1 (tau - w_m x I w_m), w_m = (w + w')/2.
  const Vec3<T> w_b = rotate_inverse(b.orientation, b.angular_velocity);
  const Vec3<T> tau_b = rotate_inverse(b.orientation, torque);
  const Vec3<T> inertia = b.inertia_body;
  Vec3<T> w_new = w_b;
  for (int iteration = 0; iteration < 16; ++iteration) {
    const Vec3<T> w_m = T(0.5) * (w_b + w_new);
    const Vec3<T> l_m{inertia.x * w_m.x, inertia.y * w_m.y, inertia.z * w_m.z};
    const Vec3<T> rhs = tau_b - cross(w_m, l_m);
    const Vec3<T> next = w_b + half_dt * Vec3<T>{rhs.x / inertia.x, rhs.y / inertia.y, rhs.z / inertia.z};
    const T change = norm2(next - w_new);
    w_new = next;
    const T eps = sizeof(T) == 4 ? T(1.1920929e-7) : T(2.220446049250313e-16);
    if (change <= T(16) * eps * eps * norm2(w_new)) break;
  }
  b.angular_velocity = rotate(b.orientation, w_new);
}

/// Drift: R0 += dt V; q <- exp(dt Omega / 2) q (rotation about the world-frame Omega).
template <class T>
SPH_HD void drift(RigidBodyState<T>& b, T dt) {
  if (b.motion == BodyMotion::fixed) return;
  b.position += dt * b.velocity;
  const T w = norm(b.angular_velocity);
  if (w > T(0)) {
    const T half_angle = T(0.5) * w * dt;
    const T s = math::sin(half_angle) / w;
    const Quaternion<T> dq{math::cos(half_angle), s * b.angular_velocity.x, s * b.angular_velocity.y,
                           s * b.angular_velocity.z};
    Quaternion<T> q = dq * b.orientation;
    const T n = math::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    b.orientation = {q.w / n, q.x / n, q.y / n, q.z / n};
  }
}

}  // namespace sph
