"""The two stages of an impact (paper §2.2 and §3.1) measured on a time history.

Definitions (times from the run's time_s; z_v = body vertical velocity, negative downward;
H = penetration depth z_surface - z_lowest, SPEC section 3):

- release t_0: the first row (the body released above the bed at v_0 = |z_v(t_0)|); the
  body's initial kinetic energy KE_0 = m v_0^2 / 2 (translation; the study's bodies move
  vertically) is the reference of every energy fraction (the paper's "initial kinetic
  energy").
- force onset t_f: the first time the axial force reaches 1 % of its largest value. In the SPH
  the body feels the soil through the kernel support (2h) before its lowest point reaches the
  surface, so t_f < t_c and the depth there H(t_f) < 0; max H - H(t_f) is the largest descent
  since that first interaction.
- contact t_c: the first time H reaches 0 (linear interpolation between the rows around it;
  t_c = the first row's time when the body starts at or below the surface). v_c = |z_v(t_c)|,
  KE_c = m v_c^2 / 2.
- end of the loading stage t_stop (the theory model's stage 1, paper §2.2: "the loading stage
  starts from the initial interaction and ends when the footpad velocity first drops to zero"):
  the first time after t_c at which z_v reaches 0 (zero crossing interpolated linearly). The
  body's kinetic energy there is 0 by this definition, so "the fraction of kinetic energy lost
  in the first stage" is 1 for it; what is informative is where that energy went (the energy
  partition below).
- end of the rapid-penetration stage t_rp (the paper's §3.1 wording: the axial force "increases
  rapidly, reaching a peak value before quickly decreasing"; afterwards "the axial force ...
  experiences a renewed peak"): the end of the first force pulse, i.e. the first trough of the
  smoothed axial force F_s. F_s is F averaged over a centred window of `smooth_s` (default
  0.5 ms). A trough is a local minimum of F_s in (t_c, t_stop) (or to the end of the record
  when the body has not stopped) that lies at least `drop` (default 0.2) x F1 below F1, the
  largest F_s since contact (the first pulse's peak), and is followed, before t_stop, by a rise
  of at least `rise` (default 0.05) x F1 above it (the renewed increase, which may exceed the
  first peak); the first such trough is t_rp. No trough: t_rp is None (the force falls without
  a second rise; no distinct rapid-penetration stage). KE lost by t_rp: 1 - v(t_rp)^2 / v_0^2,
  the paper's "> 60 % of its initial kinetic energy".
- energy partition between two times: the change of every energy column of the time series
  (kinetic soil / bodies, gravitational, elastic, plastic, viscous, artificial stress, settling
  damping, drive work, balance error), the body's own potential-energy change m g dz_com and
  the soil's (gravitational minus the body's); also as fractions of KE_0. Reported from the
  release t_0 to t_rp, to t_stop and to the end of the record.
- oscillatory-decay stage: from t_stop to the end of the record. Its depth history is fitted
  with a damped sinusoid plus a linear drift,
      H(t) = c0 + c1 (t - t_stop) + exp(-sigma (t - t_stop)) (a cos w (t - t_stop) + b sin ...),
  by variable projection (c0, c1, a, b linear least squares for each (w, sigma), the sum of
  squares minimised over (w, sigma) by grid refinement from the FFT peak). Reported: f = w/2pi,
  the decay rate sigma, the logarithmic decrement 2 pi sigma / w, R^2, the number of periods
  in the window, and the FFT peak frequency of the detrended depth (Hann window, zero-padded
  8x). `resolved` is False (with a reason) when the window holds less than one fitted period,
  fewer than 8 samples per period, or R^2 < 0.5.
"""

import math

import numpy as np

from . import timeseries as tsmod


def _crossing(t, y, k, level=0.0):
    """Time where y crosses `level` between rows k-1 and k (linear)."""
    y0, y1 = y[k - 1] - level, y[k] - level
    if y1 == y0:
        return float(t[k])
    return float(t[k - 1] + (t[k] - t[k - 1]) * (-y0) / (y1 - y0))


def contact_time(t, depth):
    """t_c: the first time depth >= 0 (None when never)."""
    hit = np.flatnonzero(depth >= 0.0)
    if len(hit) == 0:
        return None
    k = int(hit[0])
    return float(t[0]) if k == 0 else _crossing(t, depth, k)


def stop_time(t, vz, t_from):
    """t_stop: the first time after t_from at which vz (negative downward) reaches 0; None
    when it stays negative to the end of the record."""
    idx = np.flatnonzero((t > t_from) & (vz >= 0.0))
    if len(idx) == 0:
        return None
    k = int(idx[0])
    if k == 0 or vz[k - 1] >= 0.0:
        return float(t[k])
    return _crossing(t, vz, k)


def smooth(t, y, window_s):
    """Centred moving average of y over window_s (uneven t allowed: the mean of the samples
    within +-window_s/2 of each sample)."""
    if window_s <= 0 or len(t) < 3:
        return np.asarray(y, dtype=float).copy()
    c = np.concatenate([[0.0], np.cumsum(y)])
    lo = np.searchsorted(t, t - 0.5 * window_s, side="left")
    hi = np.searchsorted(t, t + 0.5 * window_s, side="right")
    return (c[hi] - c[lo]) / (hi - lo)


def rapid_penetration_end(t, force, t_c, t_stop, smooth_s=5e-4, drop=0.2, rise=0.05):
    """(t_rp, t_peak, F_peak_smoothed, reason): see the module docstring. t_rp is the first
    local minimum m of the smoothed force in (t_c, t_stop) with
        F1 - F_s(m) >= drop F1  (F1 = max F_s over [t_c, m]: the first pulse's peak) and
        max F_s over (m, t_stop] - F_s(m) >= rise F1  (a renewed rise);
    t_peak and F_peak are those of the first pulse (F1), or of the whole loading stage when
    there is no such trough."""
    end = t_stop if t_stop is not None else float(t[-1])
    fs = smooth(t, force, smooth_s)
    sel = np.flatnonzero((t >= t_c) & (t <= end))
    if len(sel) < 3:
        return None, None, None, "fewer than 3 samples between contact and the stop"
    first, last = int(sel[0]), int(sel[-1])
    run_max = np.maximum.accumulate(fs[first:last + 1])
    for k in range(first + 1, last):
        if not (fs[k] <= fs[k - 1] and fs[k] < fs[k + 1]):
            continue
        f1 = float(run_max[k - first])
        if not f1 > 0 or f1 - fs[k] < drop * f1:
            continue
        if np.max(fs[k + 1:last + 1]) - fs[k] >= rise * f1:
            kp = first + int(np.argmax(fs[first:k + 1]))
            return float(t[k]), float(t[kp]), f1, "first trough of the smoothed force"
    kp = int(sel[np.argmax(fs[sel])])
    return None, float(t[kp]), float(fs[kp]), ("no trough followed by a renewed rise before the "
                                               "stop: no distinct rapid-penetration stage")


def energy_partition(ts, body_name, mass_kg, g, t0, t1, ke_ref):
    """Changes of the energy terms between t0 and t1 (J) and as fractions of ke_ref."""
    cols = ts.energy()
    t = ts.time
    out = {"from_s": t0, "to_s": t1, "change_j": {}, "fraction_of_initial_ke": {}}
    for k, v in cols.items():
        out["change_j"][k] = tsmod.interp(t, v, t1) - tsmod.interp(t, v, t0)
    comz = ts.columns.get(f"{body_name}_com_z_m")
    if comz is not None:
        body_pe = mass_kg * g * (tsmod.interp(t, comz, t1) - tsmod.interp(t, comz, t0))
        out["change_j"]["body_gravitational_j"] = body_pe
        if "gravitational_j" in cols:
            out["change_j"]["soil_gravitational_j"] = out["change_j"]["gravitational_j"] - body_pe
    vz = ts.columns.get(f"{body_name}_velocity_z_m_s")
    if vz is not None:
        ke0 = 0.5 * mass_kg * tsmod.interp(t, vz, t0) ** 2
        ke1 = 0.5 * mass_kg * tsmod.interp(t, vz, t1) ** 2
        out["change_j"]["body_kinetic_translation_j"] = ke1 - ke0
    if ke_ref and ke_ref > 0:
        out["fraction_of_initial_ke"] = {k: v / ke_ref for k, v in out["change_j"].items()}
    return out


def _fft_peak(t, y):
    """Frequency (Hz) of the largest FFT amplitude of y (resampled on a uniform grid, linear
    trend removed, Hann window, zero-padded 8x), excluding the zero frequency."""
    n = len(t)
    if n < 8:
        return None
    tu = np.linspace(t[0], t[-1], n)
    yu = np.interp(tu, t, y)
    yu = yu - np.polyval(np.polyfit(tu - tu[0], yu, 1), tu - tu[0])
    dt = (tu[-1] - tu[0]) / (n - 1)
    if dt <= 0:
        return None
    spec = np.abs(np.fft.rfft(yu * np.hanning(n), n=8 * n))
    freq = np.fft.rfftfreq(8 * n, dt)
    spec[0] = 0.0
    return float(freq[int(np.argmax(spec))])


def _vp_residual(tau, y, w, sigma):
    """Variable projection: least-squares residual sum and coefficients for fixed (w, sigma)."""
    e = np.exp(-sigma * tau)
    a = np.column_stack([np.ones_like(tau), tau, e * np.cos(w * tau), e * np.sin(w * tau)])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    r = y - a @ coef
    return float(r @ r), coef


def fit_damped_oscillation(t, y, t0=None):
    """Fits y(t) = c0 + c1 tau + exp(-sigma tau)(a cos w tau + b sin w tau), tau = t - t0.
    Returns a dict (see the module docstring)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    out = {"resolved": False, "reason": "", "frequency_hz": None, "angular_frequency_rad_s": None,
           "decay_rate_per_s": None, "logarithmic_decrement": None, "r_squared": None,
           "periods_in_window": None, "samples": int(len(t)), "fft_peak_hz": None,
           "window_s": [float(t[0]), float(t[-1])] if len(t) else None,
           "model": "H = c0 + c1 tau + exp(-sigma tau)(a cos w tau + b sin w tau)"}
    if len(t) < 12:
        out["reason"] = f"{len(t)} samples in the decay window (need at least 12)"
        return out
    t0 = float(t[0]) if t0 is None else float(t0)
    tau = t - t0
    span = float(tau[-1] - tau[0])
    if span <= 0:
        out["reason"] = "empty decay window"
        return out
    f_fft = _fft_peak(t, y)
    out["fft_peak_hz"] = f_fft
    dt_med = float(np.median(np.diff(t)))
    w_min = 2 * math.pi * 0.5 / span               # half a period in the window
    w_max = 2 * math.pi / (8 * dt_med)             # 8 samples a period
    if w_max <= w_min:
        out["reason"] = "window too short for the sampling"
        return out
    w0 = 2 * math.pi * f_fft if f_fft else math.sqrt(w_min * w_max)
    w0 = min(max(w0, w_min), w_max)
    # coarse grid: w over [w0/4, 4 w0] (clipped), sigma/w over [0, 2]
    best = None
    ws = np.geomspace(max(w_min, w0 / 4), min(w_max, w0 * 4), 61)
    for w in ws:
        for zr in np.linspace(0.0, 2.0, 41):
            s, _ = _vp_residual(tau, y, w, zr * w)
            if best is None or s < best[0]:
                best = (s, w, zr * w)
    _, w_b, s_b = best
    dlw, ds = math.log(ws[1] / ws[0]) * 2, 0.05 * w_b * 2
    for _ in range(12):  # zoom: 9 x 9 grids around the best, halving the spans
        cands = []
        for lw in np.linspace(math.log(w_b) - dlw, math.log(w_b) + dlw, 9):
            w = math.exp(lw)
            if w < w_min * 0.5 or w > w_max * 2:
                continue
            for sg in np.linspace(max(0.0, s_b - ds), s_b + ds, 9):
                s, _ = _vp_residual(tau, y, w, sg)
                cands.append((s, w, sg))
        s_best = min(cands)
        _, w_b, s_b = s_best
        dlw *= 0.5
        ds *= 0.5
    ssr, coef = _vp_residual(tau, y, w_b, s_b)
    sst = float(((y - y.mean()) ** 2).sum())
    r2 = 1.0 - ssr / sst if sst > 0 else None
    periods = span * w_b / (2 * math.pi)
    out.update({"frequency_hz": w_b / (2 * math.pi), "angular_frequency_rad_s": w_b,
                "decay_rate_per_s": s_b, "logarithmic_decrement": 2 * math.pi * s_b / w_b,
                "r_squared": r2, "periods_in_window": periods,
                "amplitude_m": float(math.hypot(coef[2], coef[3])),
                "offset_m": float(coef[0]), "drift_m_per_s": float(coef[1])})
    reasons = []
    if periods < 1.0:
        reasons.append(f"{periods:.2f} fitted periods in the window (need >= 1)")
    if 2 * math.pi / w_b < 8 * dt_med:
        reasons.append("fewer than 8 samples per fitted period")
    if r2 is None or r2 < 0.5:
        reasons.append(f"R^2 = {r2 if r2 is None else round(r2, 3)} < 0.5")
    out["resolved"] = not reasons
    out["reason"] = "; ".join(reasons) if reasons else "fitted"
    return out


def onset_time(t, force, fraction=0.01):
    """t_f: the first time the force reaches `fraction` of its largest value (None if never
    positive)."""
    fmax = float(np.max(force)) if len(force) else 0.0
    if not fmax > 0:
        return None
    k = int(np.flatnonzero(force >= fraction * fmax)[0])
    return float(t[0]) if k == 0 else _crossing(t, force, k, fraction * fmax)


def two_stage(ts, body_name, mass_kg, g=9.81, smooth_s=5e-4, drop=0.2, rise=0.05):
    """The whole two-stage analysis of one body's history (module docstring)."""
    b = ts.body(body_name)
    t, depth, vz, force = b["time"], b["depth"], b["velocity_z"], b["axial_force"]
    out = {"definitions": {
        "release": "the first row: initial kinetic energy KE_0 = m v_0^2 / 2, the reference of "
                   "every energy fraction",
        "force_onset": "first time the axial force reaches 1 % of its largest value",
        "contact": "first time the penetration depth z_surface - z_lowest reaches 0",
        "loading_stage_end": "first time after contact the body's vertical velocity reaches 0 "
                             "(theory model's stage 1, paper §2.2)",
        "rapid_penetration_end": (f"first trough of the axial force (moving average over "
                                  f"{smooth_s * 1e3:g} ms), at least {drop:g} F1 below the "
                                  "largest force since contact F1 and followed by a rise of "
                                  f"{rise:g} F1 before the stop (paper §3.1)"),
        "ke_lost_fraction": "1 - v(t)^2 / v_0^2 (body translation; v_0 at release)",
        "decay_stage": "from the loading-stage end to the end of the record"}}
    t0 = float(t[0])
    v0 = abs(float(vz[0]))
    ke0 = 0.5 * mass_kg * v0 ** 2
    out.update({"release_time_s": t0, "release_velocity_m_s": v0,
                "initial_kinetic_energy_j": ke0})
    t_f = onset_time(t, force)
    out["force_onset_time_s"] = t_f
    out["depth_at_force_onset_m"] = None if t_f is None else tsmod.interp(t, depth, t_f)
    out["velocity_at_force_onset_m_s"] = None if t_f is None else abs(tsmod.interp(t, vz, t_f))
    # the body's largest descent since the force onset (the SPH's "first interaction", which
    # the kernel support puts before geometric contact): max H - H(t_f)
    out["max_descent_since_force_onset_m"] = (None if t_f is None else
                                             float(np.max(depth[t >= t_f]) -
                                                   out["depth_at_force_onset_m"]))
    t_c = contact_time(t, depth)
    out["contact_time_s"] = t_c
    if t_c is None:
        out["status"] = "the body never reaches the bed surface"
        out["decay"] = {"resolved": False, "reason": "no contact"}
        return out
    v_c = abs(tsmod.interp(t, vz, t_c))
    out["contact_velocity_m_s"] = v_c
    out["contact_kinetic_energy_j"] = 0.5 * mass_kg * v_c ** 2
    out["ke_lost_fraction_at_contact"] = 1.0 - v_c ** 2 / v0 ** 2 if v0 > 0 else None
    t_s = stop_time(t, vz, t_c)
    out["loading_stage_end_s"] = t_s
    out["loading_stage_duration_s"] = None if t_s is None else t_s - t_c
    out["loading_stage_duration_from_onset_s"] = (None if t_s is None or t_f is None
                                                  else t_s - t_f)
    out["depth_at_loading_end_m"] = None if t_s is None else tsmod.interp(t, depth, t_s)
    out["ke_lost_fraction_at_loading_end"] = None if t_s is None else 1.0
    t_rp, t_pk, f_pk, why = rapid_penetration_end(t, force, t_c, t_s, smooth_s, drop, rise)
    out["smoothed_force_peak_time_s"] = t_pk
    out["smoothed_force_peak_n"] = f_pk
    out["rapid_penetration_end_s"] = t_rp
    out["rapid_penetration_reason"] = why
    if t_rp is not None:
        v_rp = tsmod.interp(t, vz, t_rp)
        out["rapid_penetration_duration_s"] = t_rp - t_c
        out["velocity_at_rapid_penetration_end_m_s"] = abs(v_rp)
        out["depth_at_rapid_penetration_end_m"] = tsmod.interp(t, depth, t_rp)
        out["ke_lost_fraction_at_rapid_penetration_end"] = (1.0 - v_rp ** 2 / v0 ** 2
                                                            if v0 > 0 else None)
        out["energy_to_rapid_penetration_end"] = energy_partition(ts, body_name, mass_kg, g,
                                                                  t0, t_rp, ke0)
    if t_s is not None:
        out["energy_to_loading_end"] = energy_partition(ts, body_name, mass_kg, g, t0, t_s, ke0)
        sel = t >= t_s
        out["decay"] = fit_damped_oscillation(t[sel], depth[sel], t0=t_s)
    else:
        out["decay"] = {"resolved": False, "reason": "the body has not stopped by the end of "
                        "the record: no decay stage"}
    out["energy_to_end"] = energy_partition(ts, body_name, mass_kg, g, t0, float(t[-1]), ke0)
    out["status"] = "ok"
    return out
