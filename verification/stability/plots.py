"""Figures of the stability studies (matplotlib, Agg)."""

import os

from . import bounds


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def draw(result, out_dir):
    """Draws the study's figures into out_dir; returns the file names."""
    plt = _plt()
    s = result["study"]
    files = []
    if s == "cfl":
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        for c in result["cases"]:
            runs = sorted(c["runs"], key=lambda r: r["cfl_number"])
            x = [r["cfl_number"] for r in runs]
            lab = f"{os.path.basename(c['scene'])}, {c['integrator']}"
            ax[0].plot(x, [r.get("energy_balance_error") or float("nan") for r in runs], "o-",
                       label=lab)
            ax[1].plot(x, [r.get("step_disorder_far_rms") or float("nan") for r in runs], "o-",
                       label=lab + " (time step)")
            ax[1].plot(x, [r.get("disorder_far_rms") or float("nan") for r in runs], "x:",
                       label=lab + " (vs lattice)")
            for r in runs:
                if r["outcome"] != "complete":
                    ax[0].axvline(r["cfl_number"], color="r", ls=":")
        ax[0].axhline(bounds.ENERGY_BALANCE, color="k", ls="--", label="bound")
        ax[1].axhline(bounds.DISORDER, color="k", ls="--", label="bound")
        ax[0].set(xlabel="CFL number C", ylabel="energy-balance error (relative)",
                  title="energy balance")
        ax[1].set(xlabel="CFL number C", ylabel="disorder D (RMS, soil away from the pad)",
                  title="particle disorder, final snapshot")
        ax[1].set_yscale("log")
        for a in ax:
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
        files.append("cfl_sweep.png")
    elif s == "bed" and "snapshots" in result:
        dp = result["run"]["dp_m"]
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        t = [h["time_s"] for h in result["snapshots"]]
        ax[0].plot(t, [h["drift_max_abs_m"] / dp for h in result["snapshots"]], "o-",
                   label="max |z - z0| (top layer)")
        ax[0].plot(t, [h["drift_mean_m"] / dp for h in result["snapshots"]], "s-",
                   label="mean z - z0")
        ax[0].axhline(bounds.SURFACE_DRIFT_DP, color="k", ls="--", label="bound dp/10")
        ax[0].set(xlabel="time after settling (s)", ylabel="drift / dp", title="surface drift")
        ax[0].set_yscale("symlog", linthresh=1e-6)
        ts = result["timeseries"]
        ax[1].semilogy(ts["time_s"], ts["max_speed_m_s"], "-", label="largest speed")
        ax[1].axhline(bounds.SETTLED_SPEED_DP_PER_RUN * dp / result["end_time_s"], color="k",
                      ls="--", label="bound (dp/10)/T")
        ax[1].set(xlabel="time after settling (s)", ylabel="m/s", title="largest soil speed")
        for a in ax:
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
        files.append("settled_bed.png")
    elif s == "impact":
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        for r in result["cases"]:
            ts = r.get("timeseries") or {}
            name = next((k[:-len("_axial_force_n")] for k in ts if k.endswith("_axial_force_n")),
                        None)
            if not name:
                continue
            t = [x * 1e3 for x in ts["time_s"]]
            ax[0].plot(t, ts[f"{name}_axial_force_n"], label=r["label"])
            ax[1].plot(t, [x * 1e3 for x in ts[f"{name}_penetration_depth_m"]], label=r["label"])
        ax[0].set(xlabel="t (ms)", ylabel="axial force (N)", title="axial force")
        ax[1].set(xlabel="t (ms)", ylabel="penetration depth (mm)", title="penetration depth")
        for a in ax:
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
        files.append("impacts.png")
    elif s == "tension":
        fig, ax = plt.subplots(1, 3, figsize=(15, 4))
        for r in result["cases"]:
            h = r.get("snapshots") or []
            t = [x["time_s"] * 1e3 for x in h]
            lab = f"epsilon {r['epsilon']:g}"
            ax[0].plot(t, [x["clumped_fraction"] for x in h], "o-", label=lab)
            ax[1].plot(t, [x["min_pair_distance_dp"] for x in h], "o-", label=lab)
            ax[2].plot(t, [x["tensile_principal_fraction"] for x in h], "o-", label=lab)
        ax[0].set(xlabel="t (ms)", ylabel="fraction of soil", title="clumped (nearest < dp/2)")
        ax[1].set(xlabel="t (ms)", ylabel="min pair distance / dp", title="smallest pair distance")
        ax[2].set(xlabel="t (ms)", ylabel="fraction of soil",
                  title="tensile largest principal stress")
        for a in ax:
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
        files.append("tension.png")
    if files:
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, files[0]), dpi=110)
        plt.close(fig)
    return files
