"""Headless (Agg) matplotlib figures of the crater analysis.

Each function returns the matplotlib Figure and, given `path`, also saves it as PNG:

  crater_profile_figure     z(r) with its per-bin min-max band, z_s, depth and rim marks
                            (paper Figs. 15 and 17, as a profile)
  plastic_strain_figure     eps_p in the mid-plane with the 10 % contour, opening / maximum
                            width and failure depth marked (paper Figs. 10, 13, 14)
  stress_figure             sigma_zz, mean stress and von Mises in the mid-plane (Fig. 7)
  blocks_figure             soil near the crater in side view (r, z) and top view (x, y), the
                            detached clusters coloured (Fig. 16)
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import stress_slice  # noqa: E402


def _finish(fig, path):
    if path is not None:
        fig.savefig(path, dpi=120, bbox_inches="tight")
    return fig


def _mm(v):
    return None if v is None else 1e3 * v


def crater_profile_figure(profile, metrics, z_surface, title=None, path=None):
    """z(r) - z_s in mm against r in mm, with the rim and the lowest point marked."""
    fig, ax = plt.subplots(figsize=(7, 4))
    r = 1e3 * profile.r
    ax.fill_between(r, 1e3 * (profile.z_min - z_surface), 1e3 * (profile.z_max - z_surface),
                    color="0.85", label="column min-max")
    ax.plot(r, 1e3 * (profile.z_mean - z_surface), "k.-", label="z(r), azimuthal mean")
    ax.axhline(0.0, color="tab:blue", lw=0.8, ls="--", label="undisturbed surface")
    ax.plot([1e3 * metrics.lowest_point_r_m], [-1e3 * metrics.depth_m], "v", color="tab:red",
            label=f"depth {1e3 * metrics.depth_m:.1f} mm")
    if metrics.rim_radius_m is not None:
        ax.axvline(1e3 * metrics.rim_radius_m, color="tab:green", lw=0.8,
                   label=f"rim, width {1e3 * metrics.rim_to_rim_width_m:.1f} mm")
    ax.set_xlabel("r from the impact axis (mm)")
    ax.set_ylabel("z - z_s (mm)")
    ax.set_title(title or "Final free-surface profile")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    return _finish(fig, path)


def _body_points(ax, body_pos, y_plane, dp):
    if body_pos is not None and len(body_pos):
        near = np.abs(body_pos[:, 1] - y_plane) < dp
        if near.any():
            ax.plot(1e3 * body_pos[near, 0], 1e3 * body_pos[near, 2], ".", ms=2, color="0.4",
                    label="body particles")


def _plane_image(ax, plane, name, cmap, vmin=None, vmax=None):
    f = plane.fields[name]
    x0, x1, z0, z1 = plane.extent()
    g = plane.spacing
    im = ax.imshow(np.ma.masked_invalid(f), origin="lower", cmap=cmap, vmin=vmin, vmax=vmax,
                   extent=(1e3 * (x0 - g / 2), 1e3 * (x1 + g / 2), 1e3 * (z0 - g / 2),
                           1e3 * (z1 + g / 2)), aspect="equal", interpolation="nearest")
    return im


def plastic_strain_figure(plane, failure, body_pos=None, dp=None, xlim=None, zlim=None,
                          title=None, path=None):
    """eps_p on the mid-plane grid, the level contour in black, widths and depth marked."""
    fig, ax = plt.subplots(figsize=(8, 5))
    vmax = max(0.3, 2 * failure.level)
    im = _plane_image(ax, plane, "plastic_strain", "viridis", 0.0, vmax)
    fig.colorbar(im, ax=ax, label=r"accumulated plastic strain $\bar\varepsilon_p$")
    for i, line in enumerate(failure.contours):
        ax.plot(1e3 * line[:, 0], 1e3 * line[:, 1], "k-", lw=1.2,
                label=f"{100 * failure.level:g} % contour" if i == 0 else None)
    zs = failure.z_surface_m
    ax.axhline(1e3 * zs, color="w", lw=0.6, ls="--")
    if failure.classification is not None:
        for d, w_key, col in ((failure.opening_depth_m, "opening", "tab:orange"),
                              (failure.max_width_depth_m, "max", "tab:red")):
            k = failure.width_depth_m.index(d)
            ax.plot(1e3 * np.array([failure.x_left_m[k], failure.x_right_m[k]]),
                    1e3 * np.array([zs - d, zs - d]), "-", color=col, lw=2,
                    label=f"{w_key} width {1e3 * failure.width_m[k]:.1f} mm")
        ax.axhline(1e3 * (zs - failure.failure_depth_m), color="tab:pink", lw=0.8,
                   label=f"failure depth {1e3 * failure.failure_depth_m:.1f} mm")
    _body_points(ax, body_pos, plane.y_plane, dp or plane.h)
    if xlim:
        ax.set_xlim(*[1e3 * v for v in xlim])
    if zlim:
        ax.set_ylim(*[1e3 * v for v in zlim])
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    cls = failure.classification or "no failure zone"
    ax.set_title(title or f"Mid-plane y = {1e3 * plane.y_plane:.1f} mm: {cls}")
    ax.legend(fontsize=7, loc="lower left")
    return _finish(fig, path)


def stress_figure(plane, measures=stress_slice.MEASURES, body_pos=None, dp=None, xlim=None,
                  zlim=None, title=None, path=None):
    """One panel per stress measure on the mid-plane grid."""
    fig, axes = plt.subplots(len(measures), 1, figsize=(8, 3.2 * len(measures)), squeeze=False)
    for ax, m in zip(axes[:, 0], measures):
        f = plane.fields[m]
        if m == "von_mises":
            im = _plane_image(ax, plane, m, "magma", 0.0, np.nanmax(f) if np.isfinite(f).any()
                              else 1.0)
        else:
            lim = np.nanmax(np.abs(f)) if np.isfinite(f).any() else 1.0
            im = _plane_image(ax, plane, m, "RdBu_r", -lim, lim)
        fig.colorbar(im, ax=ax, label=stress_slice.LABELS[m])
        _body_points(ax, body_pos, plane.y_plane, dp or plane.h)
        if xlim:
            ax.set_xlim(*[1e3 * v for v in xlim])
        if zlim:
            ax.set_ylim(*[1e3 * v for v in zlim])
        ax.set_ylabel("z (mm)")
    axes[-1, 0].set_xlabel("x (mm)")
    axes[0, 0].set_title(title or f"Stress in the mid-plane y = {1e3 * plane.y_plane:.1f} mm")
    fig.tight_layout()
    return _finish(fig, path)


def blocks_figure(soil_pos, blocks, axis_xy, z_surface, r_max=None, title=None, path=None):
    """Side view (r, z - z_s) and top view (x, y) of the soil near the crater; detached
    clusters coloured by cluster, the bulk in grey."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
    p = soil_pos[blocks.examined_index]
    r = np.hypot(p[:, 0] - axis_xy[0], p[:, 1] - axis_xy[1])
    near_top = p[:, 2] > z_surface - 0.25 * (z_surface - p[:, 2].min() + 1e-12)
    bulk = blocks.labels < 0
    sel = bulk & near_top
    a1.plot(1e3 * r[sel], 1e3 * (p[sel, 2] - z_surface), ",", color="0.7")
    a2.plot(1e3 * p[sel, 0], 1e3 * p[sel, 1], ",", color="0.8")
    det = ~bulk
    if det.any():
        colors = plt.cm.tab20(blocks.labels[det] % 20)
        a1.scatter(1e3 * r[det], 1e3 * (p[det, 2] - z_surface), s=6, c=colors)
        a2.scatter(1e3 * p[det, 0], 1e3 * p[det, 1], s=6, c=colors)
    a1.axhline(0.0, color="tab:blue", lw=0.8, ls="--")
    a1.set_xlabel("r (mm)")
    a1.set_ylabel("z - z_s (mm)")
    if r_max:
        a1.set_xlim(0, 1e3 * r_max)
    a2.set_xlabel("x (mm)")
    a2.set_ylabel("y (mm)")
    a2.set_aspect("equal")
    fig.suptitle(title or f"Detached clusters: {blocks.n_detached} ({blocks.n_blocks} blocks "
                 f">= {blocks.block_min_size} particles, {blocks.n_single} single particles)")
    fig.tight_layout()
    return _finish(fig, path)


def all_figures(analysis, out_dir, prefix=""):
    """Writes the four PNGs of a report.Analysis into out_dir; returns their paths."""
    import os
    a = analysis
    zs = a.z_surface
    r_view = a.profile.r_max
    xlim = (a.axis_xy[0] - r_view, a.axis_xy[0] + r_view)
    depth_view = max(a.failure.failure_depth_m or 0.0, a.crater.depth_m, 4 * a.dp)
    zlim = (zs - 1.6 * depth_view - 2 * a.dp, zs + 0.5 * depth_view + 4 * a.dp)
    paths = {}
    for name, fn in (
        ("crater_profile", lambda p: crater_profile_figure(a.profile, a.crater, zs, path=p)),
        ("plastic_strain_midplane", lambda p: plastic_strain_figure(
            a.plane, a.failure, a.body_pos, a.dp, xlim, zlim, path=p)),
        ("stress_midplane", lambda p: stress_figure(a.plane, body_pos=a.body_pos, dp=a.dp,
                                                    xlim=xlim, zlim=zlim, path=p)),
        ("blocks", lambda p: blocks_figure(a.soil_pos, a.blocks, a.axis_xy, zs, r_view,
                                           path=p)),
    ):
        path = os.path.join(out_dir, f"{prefix}{name}.png")
        fig = fn(path)
        plt.close(fig)
        paths[name] = path
    return paths
