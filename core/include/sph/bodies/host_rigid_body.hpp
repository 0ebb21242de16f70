#pragma once
// A rigid body as both engines hold it on the host: its state (rigid_body.hpp), what the scene
// says it does once released, its geometry, and the soil's last force and torque on it. The
// engines integrate it with the shared kick/drift of rigid_body.hpp; this file only sets it up
// and reads it out, so that the two engines cannot disagree on either.
#include <vector>

#include "sph/bodies/body_geometry.hpp"
#include "sph/physics/rigid_body.hpp"
#include "sph/run/engine.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

struct HostRigidBody {
  RigidBodyState<double> state;
  BodyMotion scene_motion = BodyMotion::vertical;   ///< motion after release
  Vec3<double> initial_velocity, initial_angular_velocity;
  Vec3<double> com_body_frame;   ///< centre of mass in the geometry frame (origin: lowest axis point)
  Vec3<double> force, torque;    ///< of the soil (and walls) on the body, from the last force pass
  AxialForceParts axial_force_parts;  ///< force.z by term, from the same pass (diagnostic only)
  BodyGeometry geometry;
  double drive_work = 0;         ///< work done by the drive of a prescribed body (J)
};

/// The body at t = 0: lowest axis point initial_gap_m above the bed surface z_surface, at
/// rest in its scene motion (release() gives it its velocity). `share`: the part of the body
/// computed (1, or 1/2 and 1/4 for a body cut by symmetry planes, sph/physics/symmetry.hpp): its
/// mass and inertia are that share of the whole body's, its centre of mass the whole body's.
HostRigidBody make_host_rigid_body(const BodyParams& params, double z_surface, double share = 1.0);

/// Sets the scene motion and the initial velocities, with the motion's constraints applied
/// (vertical: no horizontal velocity, no rotation; fixed: none at all).
void release(HostRigidBody& body);

/// Holds the body in place at rest (settling); release() lets it go.
void hold(HostRigidBody& body);

/// Half kick of the body by its last force and torque (rigid_body.hpp kick). A prescribed body
/// keeps its velocity: its drive supplies -(F + M g), whose work -(F + M g).V dt/2 this half
/// step adds to drive_work (the scene forbids prescribed rotation, so there is no torque work).
void kick(HostRigidBody& body, const Vec3<double>& gravity, double half_dt);

/// State, forces, acceleration (F/M + g, constrained) and lowest point.
BodyDiagnostics diagnose(const HostRigidBody& body, double gravity);

/// 1/2 M V^2 + 1/2 Omega . I Omega.
double kinetic_energy(const HostRigidBody& body);

/// Adds the bodies to a step's diagnostics: their BodyDiagnostics, kinetic and gravitational
/// energy, their drives' work and momentum; `max_speed2` grows to cover their speed.
void add_bodies(StepDiagnostics& d, const std::vector<HostRigidBody>& bodies, double gravity, double& max_speed2);

/// The body's dynamic state for a checkpoint (engine_state.hpp) and back: pose, velocities,
/// motion, last force and torque, drive work. Mass, inertia and geometry stay the scene's.
BodyState body_state(const HostRigidBody& body);
void restore_body_state(HostRigidBody& body, const BodyState& state);

/// z of the bed surface: the top of the soil lattice.
double bed_surface_z(const Scene& scene);

}  // namespace sph
