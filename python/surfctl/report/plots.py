"""The paper's figures from a run (matplotlib, Agg backend, PNG files).

    paths = plot_all(log, out_dir, sim=sim)     # returns {figure name: path}

Figures (the paper's numbering):
  fig3_scene_stabilization.png  3-D scene during the approach and point stabilization
  fig4_scene_tracking.png       3-D scene during the tracking
  fig5_cartesian_position.png   tool position x, y, z vs time (with the reference)
  fig6_tracking_error.png       |tool - reference| during tracking
  fig7_joint_angles.png         q_i with their limits
  fig8_joint_velocities.png     qdot_i with their limits +-u_max,i
  fig9_stabilization.png        force (top) and distance to the surface (bottom), approach + stabilization
  fig10_tracking.png            force (top) and penetration eps_perp (bottom), tracking

Time axes are in seconds, with the control step number on a twin axis at the top (the
paper plots against steps of 2.5 ms).
"""
from __future__ import annotations

from pathlib import Path
from typing import Dict, Optional, Sequence

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..native.enums import TaskPhase, phase_name  # noqa: E402

__all__ = ["plot_all", "FIGURES"]

FIGURES = ("fig3_scene_stabilization", "fig4_scene_tracking", "fig5_cartesian_position", "fig6_tracking_error",
           "fig7_joint_angles", "fig8_joint_velocities", "fig9_stabilization", "fig10_tracking")

#: The paper's joint colours (Figs. 7-8): blue, red, green, cyan, magenta, yellow, black.
JOINT_COLORS = ("tab:blue", "tab:red", "tab:green", "c", "m", "y", "k")


def _steps_axis(ax, period: float, offset_steps: int = 0) -> None:
    sec = ax.secondary_xaxis("top", functions=(lambda t: t / period + offset_steps,
                                               lambda n: (n - offset_steps) * period))
    sec.set_xlabel("control step n (2.5 ms each)" if abs(period - 0.0025) < 1e-12 else f"control step n ({period:g} s)")


def _phase_lines(ax, log) -> None:
    phase = np.asarray(log.phase)
    t = np.asarray(log.time)
    for k in np.flatnonzero(np.diff(phase) != 0) + 1:
        ax.axvline(t[k], color="0.6", lw=0.8, ls=":")
        ax.text(t[k], 1.0, f" {phase_name(phase[k])}", transform=ax.get_xaxis_transform(), fontsize=7, color="0.4",
                va="top")


def _save(fig, path: Path) -> str:
    fig.tight_layout()
    fig.savefig(str(path), dpi=110)
    plt.close(fig)
    return str(path)


def _empty(path: Path, title: str, message: str) -> str:
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.set_title(title)
    ax.text(0.5, 0.5, message, ha="center", va="center", transform=ax.transAxes)
    ax.set_axis_off()
    return _save(fig, path)


def _wire(ax, X, Y, Z, **kw) -> None:
    ax.plot_wireframe(X, Y, Z, rstride=1, cstride=1, linewidth=0.4, **kw)


def _ellipsoid_grid(center, axes, R=None, n1=28, n2=14):
    u = np.linspace(-np.pi, np.pi, n1)
    v = np.linspace(-np.pi / 2, np.pi / 2, n2)
    U, W = np.meshgrid(u, v)
    P = np.stack([axes[0] * np.cos(W) * np.cos(U), axes[1] * np.cos(W) * np.sin(U), axes[2] * np.sin(W)], axis=-1)
    if R is not None:
        P = P @ np.asarray(R).T
    P = P + np.asarray(center)
    return P[..., 0], P[..., 1], P[..., 2]


def _surface_grid(surface, n1=30, n2=15):
    b = surface.param_bounds()
    u = np.linspace(b.s1_min, b.s1_max, n1)
    v = np.linspace(b.s2_min, b.s2_max, n2)
    P = np.array([[surface.point(a, c) for a in u] for c in v])
    return P[..., 0], P[..., 1], P[..., 2]


def _arm_points(model, q, link_names: Sequence[str]) -> np.ndarray:
    pts = [np.asarray(model.link_pose(q, name))[:3, 3] for name in link_names]
    pts.append(np.asarray(model.forward_kinematics(q))[:3, 3])
    return np.array(pts)


def _scene(log, sim, mask: np.ndarray, path: Path, title: str) -> str:
    if sim is None:
        return _empty(path, title, "3-D scene needs the Simulation (plot_all(..., sim=sim))")
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3d projection)

    fig = plt.figure(figsize=(7.5, 6.5))
    ax = fig.add_subplot(111, projection="3d")
    _wire(ax, *_surface_grid(sim.surface), color="0.55", alpha=0.6)
    for i, o in enumerate(sim.scene.obstacles):
        e = o.shape
        _wire(ax, *_ellipsoid_grid(e.center, e.semi_axes, e.rotation, 16, 9), color="tab:red", alpha=0.8)
    for r in sim.scene.regions:
        _wire(ax, *_ellipsoid_grid(r.center, (r.radius,) * 3, None, 14, 8), color="tab:orange", alpha=0.6)
    idx = np.flatnonzero(mask)
    tool = np.asarray(log.tool)
    target = np.asarray(log.target)
    if idx.size:
        ax.plot(*tool[idx].T, color="tab:blue", lw=1.6, label="tool path")
        ax.plot(*target[idx].T, color="k", lw=0.8, ls="--", label="reference (tool at q_d)")
        ax.scatter(*tool[idx[0]], color="tab:green", s=25, label="start")
        ax.scatter(*tool[idx[-1]], color="tab:purple", s=25, label="end")
        links = list(sim.model.link_names)
        q = np.asarray(log.q)
        instants = np.unique(np.linspace(idx[0], idx[-1], 4).astype(int))
        for j, k in enumerate(instants):
            pts = _arm_points(sim.model, q[k], links)
            shade = 0.25 + 0.75 * j / max(1, len(instants) - 1)
            ax.plot(*pts.T, "-o", color=(0.1, 0.2, 0.6, shade), ms=3, lw=2.5,
                    label="arm (link frames)" if j == 0 else None)
            ax.text(*pts[-1], f" t={log.time[k]:.1f}s", fontsize=7)
    base = np.asarray(sim.model.base_placement)[:3, 3]
    ax.scatter(*base, marker="s", color="k", s=30, label="base")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title)
    lo = np.array([-0.9, -1.0, -0.8])
    hi = np.array([0.9, 0.5, 0.9])
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    try:
        ax.set_box_aspect(hi - lo)
    except AttributeError:  # matplotlib < 3.3
        pass
    ax.view_init(elev=20, azim=-70)
    ax.legend(loc="upper left", fontsize=7)
    return _save(fig, path)


def draw_scene(model, scene, q=None, belt=None, path=None, out="scene.png", title="surfctl scene") -> str:
    """Draw a scene in 3-D and save it as a PNG; returns the file name.

    The surface (grey), the outer boundary g2 of the belt zone (green, when ``belt`` is
    given), the obstacles (red), the surface regions (orange), the robot's body spheres at
    configuration ``q`` (blue, when given) and a tool path (``path``: an (n, 3) array of
    points, when given).
    """
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3d projection)

    fig = plt.figure(figsize=(7.5, 6.5))
    ax = fig.add_subplot(111, projection="3d")
    if scene.surface is not None:
        _wire(ax, *_surface_grid(scene.surface), color="0.55", alpha=0.5)
        if belt is not None:
            b = scene.surface.param_bounds()
            u = np.linspace(b.s1_min, b.s1_max, 30)
            v = np.linspace(b.s2_min, b.s2_max, 15)
            P = np.array([[belt.g2(a, c) for a in u] for c in v])
            _wire(ax, P[..., 0], P[..., 1], P[..., 2], color="tab:green", alpha=0.25)
    for o in scene.obstacles:
        e = o.shape
        _wire(ax, *_ellipsoid_grid(e.center, e.semi_axes, e.rotation, 16, 9), color="tab:red", alpha=0.8)
    for r in scene.regions:
        _wire(ax, *_ellipsoid_grid(r.center, (r.radius,) * 3, None, 14, 8), color="tab:orange", alpha=0.6)
    if q is not None:
        names = list(model.link_names)
        poses = {i: np.asarray(model.link_pose(q, name)) for i, name in enumerate(names)}
        for sphere in scene.body_spheres:
            T = poses[sphere.link]
            c = T[:3, :3] @ np.asarray(sphere.center) + T[:3, 3]
            _wire(ax, *_ellipsoid_grid(c, (sphere.radius,) * 3, None, 9, 6), color="tab:blue", alpha=0.35)
        tip = np.asarray(model.forward_kinematics(q))[:3, 3]
        ax.scatter(*tip, color="k", s=12, label="tool point")
    if path is not None:
        pts = np.asarray(path, dtype=float).reshape(-1, 3)
        ax.plot(*pts.T, color="tab:blue", lw=1.5, label="tool path")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title)
    ax.view_init(elev=20, azim=-70)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper left", fontsize=7)
    return _save(fig, Path(out))


def plot_all(log, out_dir, sim=None, desired_force: Optional[float] = None) -> Dict[str, str]:
    """Write every figure into out_dir; returns {name: path}. `sim` (a Simulation) is needed for 3-D scenes."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    meta = log.meta
    period = float(meta.get("period", 0.0025))
    F_d = float(desired_force if desired_force is not None else meta.get("desired_force", 0.0))
    t = np.asarray(log.time)
    phase = np.asarray(log.phase)
    files: Dict[str, str] = {}
    n = len(log)
    if n == 0:
        for name in FIGURES:
            files[name] = _empty(out / f"{name}.png", name, "empty log")
        return files
    dof = np.asarray(log.q).shape[1]
    colors = [JOINT_COLORS[i % len(JOINT_COLORS)] for i in range(dof)]
    approach_stab = (phase == TaskPhase.APPROACH) | (phase == TaskPhase.STABILIZE)
    track = phase == TaskPhase.TRACK

    # Fig. 3-4: scenes
    files["fig3_scene_stabilization"] = _scene(log, sim, approach_stab, out / "fig3_scene_stabilization.png",
                                               "Point stabilization (approach + stabilize)")
    if track.any():
        files["fig4_scene_tracking"] = _scene(log, sim, track, out / "fig4_scene_tracking.png", "Trajectory tracking")
    else:
        files["fig4_scene_tracking"] = _empty(out / "fig4_scene_tracking.png", "Trajectory tracking",
                                              "no tracking phase in this run")

    # Fig. 5: Cartesian position
    tool = np.asarray(log.tool)
    target = np.asarray(log.target)
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for i, (lab, c) in enumerate(zip("xyz", ("tab:blue", "tab:red", "tab:green"))):
        ax.plot(t, tool[:, i], color=c, lw=1.3, label=f"{lab}")
        ax.plot(t, target[:, i], color=c, lw=0.8, ls="--", label=f"{lab} reference")
    _phase_lines(ax, log)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("tool position [m]")
    ax.set_title("Fig. 5: Cartesian position of the tool (dashed: the task-space target)")
    ax.legend(ncol=3, fontsize=8)
    ax.grid(alpha=0.3)
    _steps_axis(ax, period)
    files["fig5_cartesian_position"] = _save(fig, out / "fig5_cartesian_position.png")

    # Fig. 6: tracking error
    if track.any():
        idx = np.flatnonzero(track)
        err = np.linalg.norm(tool[idx] - target[idx], axis=1)
        tt = t[idx] - t[idx[0]]
        fig, ax = plt.subplots(figsize=(8, 3.6))
        ax.plot(tt, err * 1000.0, color="tab:blue")
        ax.axhline(10.0, color="tab:red", ls="--", lw=0.8, label="1 cm (the paper's bound)")
        ax.set_xlabel("time since the tracking began [s]")
        ax.set_ylabel("|tool - reference| [mm]")
        ax.set_title("Fig. 6: error in trajectory tracking")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        _steps_axis(ax, period)
        files["fig6_tracking_error"] = _save(fig, out / "fig6_tracking_error.png")
    else:
        files["fig6_tracking_error"] = _empty(out / "fig6_tracking_error.png", "Fig. 6: tracking error",
                                              "no tracking phase in this run")

    # Fig. 7: joint angles
    q = np.asarray(log.q)
    lower = np.asarray(meta.get("position_lower") or [np.nan] * dof, dtype=float)
    upper = np.asarray(meta.get("position_upper") or [np.nan] * dof, dtype=float)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i in range(dof):
        ax.plot(t, q[:, i], color=colors[i], lw=1.2, label=f"q{i + 1}")
    _phase_lines(ax, log)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("joint angle [rad]")
    ax.set_title("Fig. 7: joint angles (limits +-q_lim outside the plotted range are omitted)")
    ylo, yhi = ax.get_ylim()
    for i in range(dof):
        for lim in (lower[i], upper[i]):
            if np.isfinite(lim) and ylo - 0.3 <= lim <= yhi + 0.3:
                ax.axhline(lim, color=colors[i], lw=0.6, ls=":")
    ax.legend(ncol=7, fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    _steps_axis(ax, period)
    files["fig7_joint_angles"] = _save(fig, out / "fig7_joint_angles.png")

    # Fig. 8: joint velocities with their limits
    qd = np.asarray(log.qd)
    u_max = np.asarray(meta.get("velocity_limits") or [np.nan] * dof, dtype=float)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ax = axes[0]
    for i in range(dof):
        ax.plot(t, qd[:, i], color=colors[i], lw=1.1, label=f"q{i + 1}")
        if np.isfinite(u_max[i]):
            ax.axhline(u_max[i], color=colors[i], lw=0.7, ls="--")
            ax.axhline(-u_max[i], color=colors[i], lw=0.7, ls="--")
    _phase_lines(ax, log)
    ax.set_ylabel("joint velocity [rad/s]")
    ax.set_title("Fig. 8: joint velocities (dashed: +-u_max,i)")
    ax.legend(ncol=7, fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    _steps_axis(ax, period)
    ratio = np.abs(qd) / u_max[None, :] if np.all(np.isfinite(u_max)) else np.asarray(log.max_velocity_ratio)[:, None]
    ax = axes[1]
    for i in range(ratio.shape[1]):
        ax.plot(t, ratio[:, i], color=colors[i % len(colors)], lw=1.0)
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set_ylabel("|qdot_i| / u_max,i")
    ax.set_xlabel("time t [s]")
    ax.grid(alpha=0.3)
    files["fig8_joint_velocities"] = _save(fig, out / "fig8_joint_velocities.png")

    # Fig. 9: approach + stabilization: force (top), distance to the surface (bottom)
    normal_force = np.asarray(log.normal_force)
    delta = float(meta.get("delta", 0.0))
    eps_d = float(meta.get("eps_d", 0.0))
    gap = np.asarray(log.h) - delta - eps_d  # d = sigma(tip centre) - r_tip
    idx = np.flatnonzero(approach_stab)
    if idx.size:
        fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        axes[0].plot(t[idx], normal_force[idx], color="tab:blue", label="normal force")
        if F_d:
            axes[0].axhline(F_d, color="tab:red", ls="--", lw=0.8, label=f"F_d = {F_d:g} N")
        cs = meta.get("contact_step")
        if cs is not None and 0 <= cs < n:
            for a in axes:
                a.axvline(t[cs], color="tab:green", lw=0.8, ls=":")
            axes[0].text(t[cs], 1.0, f" contact n={cs}", transform=axes[0].get_xaxis_transform(), fontsize=8,
                         color="tab:green", va="top")
        axes[0].set_ylabel("force on the surface [N]")
        axes[0].set_title("Fig. 9: point stabilization: force (top), distance to the surface (bottom)")
        axes[0].legend(fontsize=8)
        axes[0].grid(alpha=0.3)
        _steps_axis(axes[0], period)
        axes[1].plot(t[idx], gap[idx] * 1000.0, color="tab:blue", label="d = sigma - r_tip")
        if eps_d:
            axes[1].axhline(-eps_d * 1000.0, color="tab:red", ls="--", lw=0.8, label=f"-eps_d = {-eps_d * 1000:g} mm")
        axes[1].set_yscale("symlog", linthresh=max(1.0, 2000.0 * (delta + eps_d)))
        axes[1].set_ylabel("distance to the surface [mm] (symlog)")
        axes[1].set_xlabel("time t [s]")
        axes[1].legend(fontsize=8)
        axes[1].grid(alpha=0.3)
        files["fig9_stabilization"] = _save(fig, out / "fig9_stabilization.png")
    else:
        files["fig9_stabilization"] = _empty(out / "fig9_stabilization.png", "Fig. 9", "no stabilization phase")

    # Fig. 10: tracking: force (top), penetration (bottom)
    idx = np.flatnonzero(track)
    pen = np.asarray(log.penetration)
    if idx.size:
        fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        axes[0].plot(t[idx], normal_force[idx], color="tab:blue", label="normal force")
        if F_d:
            axes[0].axhline(F_d, color="tab:red", ls="--", lw=0.8, label=f"F_d = {F_d:g} N")
        axes[0].set_ylabel("force on the surface [N]")
        axes[0].set_title("Fig. 10: trajectory tracking: force (top), penetration eps_perp (bottom)")
        axes[0].legend(fontsize=8)
        axes[0].grid(alpha=0.3)
        _steps_axis(axes[0], period)
        axes[1].plot(t[idx], pen[idx] * 1000.0, color="tab:blue", label="eps_perp")
        if eps_d:
            axes[1].axhline(eps_d * 1000.0, color="tab:red", ls="--", lw=0.8, label=f"eps_d = {eps_d * 1000:g} mm")
        axes[1].set_ylabel("penetration [mm]")
        axes[1].set_xlabel("time t [s]")
        axes[1].legend(fontsize=8)
        axes[1].grid(alpha=0.3)
        files["fig10_tracking"] = _save(fig, out / "fig10_tracking.png")
    else:
        files["fig10_tracking"] = _empty(out / "fig10_tracking.png", "Fig. 10", "no tracking phase in this run")
    return files
