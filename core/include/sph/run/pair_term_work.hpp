#pragma once
// The work of a pair term of the momentum equation (artificial viscosity, artificial stress)
// through the leapfrog's kicks (issue 15, item 7), one rule for both engines.
//
// Pass B gives every particle i the term's acceleration t_i (part of its acceleration a_i) at
// the velocity v_i it has then. The two kicks that use this a_i, the closing one of the step
// (half length h) and the opening one of the next step (h'), change a soil particle's velocity
// by h a_i and h' a_i; over a kick of length k from velocity u the term does the work
// m_i t_i . (u + k a_i / 2) k, exactly. With
//   P = sum_i m_i v_i . t_i    over every particle pass B accelerates (W)
//   Q = sum_soil m_i a_i . t_i                                         (W/s)
// the closing kick takes h (P + h Q / 2); after it v <- d (v + h a) (d: the settling damping
// of that kick, 1 after release), so the opening kick takes h' (d (P + h Q) + h' Q / 2).
//
// A body particle's velocity changes with its body's rigid acceleration, not with its own a_i;
// for a body much heavier than a particle that change is small beside a soil particle's and it
// is left out of Q (its share of P is exact). Walls do not move: no work.
//
// What this replaces: the trapezoidal rule dt (P^n + P^{n+1}) / 2 leaves out the Q terms, i.e.
// weights each force with velocities that are on average half a step late.
namespace sph {

/// P and Q of one pair term from one pass B (sums over the whole run).
struct PairTermPowers {
  double power_w = 0;                   ///< P = sum m v . t
  double along_acceleration_w_s = 0;    ///< Q = sum_soil m a . t (W/s)
};

class PairTermWork {
 public:
  /// After pass B: the work of its term in the closing kick of half length h, after which the
  /// kick damps the velocities by d. Keeps what the next opening kick needs.
  double close(const PairTermPowers& p, double h, double d) {
    q_ = p.along_acceleration_w_s;
    opening_power_ = d * (p.power_w + h * q_);
    return h * (p.power_w + 0.5 * h * q_);
  }
  /// The work of the last pass B's term in the opening kick of half length h.
  double open(double h) const { return h * (opening_power_ + 0.5 * h * q_); }

  /// For a checkpoint: the power at the start of the next opening kick and Q.
  double opening_power_w() const { return opening_power_; }
  double along_acceleration_w_s() const { return q_; }
  void restore(double opening_power_w, double along_acceleration_w_s) {
    opening_power_ = opening_power_w;
    q_ = along_acceleration_w_s;
  }

 private:
  double opening_power_ = 0, q_ = 0;
};

}  // namespace sph
