"""Pictures without a viewer: a solution drawn with matplotlib (the optional ``[plot]`` extra).

One panel per task step: the obstacles, the resting objects, and the arm at
the key frames of the step (the first and last configuration of each of its
motions, with the waypoints between them faint); then the C-space of one
motion with the planner's trees, the path before and after shortcutting.
"""

from __future__ import annotations

import math

import numpy as np

from tamp.errors import TampError
from tamp.record.cspace import CSpaceGrid, fixed_joints
from tamp.record.frames import box_strip, held_corners, joint_points, motion_scenes, torus_strips, tree_segments
from tamp.refine.model import Scene

__all__ = ["plot_solution", "require_matplotlib", "COLUMNS", "PANEL_PX"]

COLUMNS = 4
PANEL_PX = 320  # each panel is PANEL_PX x PANEL_PX pixels
DPI = 100


def require_matplotlib():
    """matplotlib's pyplot with the headless Agg backend, or one clear error naming the extra."""
    try:
        import matplotlib
    except ImportError:
        raise TampError("drawing pictures needs matplotlib, which is not installed",
                        "pip install 'tamp[plot]', or pip install matplotlib") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def figure_size(steps: int) -> tuple[int, int]:
    """The picture's size in pixels for a plan of ``steps`` steps (one panel each, and the C-space)."""
    rows = math.ceil((steps + 1) / COLUMNS)
    return COLUMNS * PANEL_PX, rows * PANEL_PX


def plot_solution(scene: Scene, motions: list[dict], path: str, trees: dict | None = None,
                  title: str = "") -> tuple[int, int]:
    """Draw a solution's motions (as saved by ``--out``) to ``path``; returns the size in pixels."""
    plt = require_matplotlib()
    from matplotlib.collections import LineCollection

    scenes = motion_scenes(scene, motions)
    steps = max((ms.step for ms in scenes), default=0)
    width, height = figure_size(steps)
    rows = height // PANEL_PX
    fig, axes = plt.subplots(rows, COLUMNS, figsize=(width / DPI, height / DPI), dpi=DPI, squeeze=False)
    for ax in axes.ravel():
        ax.set_axis_off()
    lim = sum(scene.arm.lengths) + 0.4
    by_step: dict[int, list] = {}
    for ms in scenes:
        by_step.setdefault(ms.step, []).append(ms)
    resting = {n: p.box(scene.objects[n].size) for n, p in scene.initial.items()}
    for s in range(1, steps + 1):
        ax = axes.ravel()[s - 1]
        ax.set_axis_on()
        ax.set_aspect("equal")
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.tick_params(labelsize=6)
        group = by_step.get(s, [])
        if group:
            resting = group[0].resting
        label = group[0].label if group else f"step {s}"
        ax.set_title(f"{s}. {label}" + ("" if group else " (no motion)"), fontsize=8)
        _scene(ax, scene, resting)
        for ms in group:
            _arm_frames(ax, scene, ms)
    ax = axes.ravel()[steps]
    ax.set_axis_on()
    _cspace(ax, scene, scenes, trees or {}, LineCollection)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.subplots_adjust(left=0.04, right=0.98, bottom=0.05, top=0.9 if rows == 1 else 0.93, wspace=0.25,
                        hspace=0.35)
    try:
        fig.savefig(path, dpi=DPI)
    except OSError as e:
        raise TampError(f"{path}: cannot write the picture: {e.strerror}", "choose another FILE.png") from None
    finally:
        plt.close(fig)
    return width, height


def _scene(ax, scene: Scene, resting: dict) -> None:
    for name, box in scene.obstacles.items():
        c = box_strip(box)
        ax.fill(c[:, 0], c[:, 1], color="0.55", zorder=1)
    for place in scene.locations.values():
        xy = np.array([s[:2] for s in place.slots])
        ax.plot(xy[:, 0], xy[:, 1], "+", color="0.6", ms=4, zorder=1)
    for name, box in resting.items():
        c = box_strip(box)
        ax.fill(c[:, 0], c[:, 1], color="#c8a070", zorder=2)
        ax.text(box.center[0], box.center[1], name, fontsize=5, ha="center", va="center", zorder=3)


def _arm_frames(ax, scene: Scene, ms) -> None:
    arm = scene.arm
    pts = joint_points(arm, ms.path)
    for row in pts[1:-1]:  # the waypoints between the key frames, faint
        ax.plot(row[:, 0], row[:, 1], "-", color="#4060c0", alpha=0.12, lw=1.5, zorder=3)
    ax.plot(pts[:, -1, 0], pts[:, -1, 1], ":", color="#4060c0", lw=0.8, zorder=3)  # the hand's trace
    for k, alpha in ((0, 0.45), (len(pts) - 1, 1.0)):
        ax.plot(pts[k, :, 0], pts[k, :, 1], "-o", color="#2040a0", alpha=alpha, lw=2.5, ms=2.5, zorder=4)
        if ms.held is not None:
            c = held_corners(arm, ms.path[k:k + 1], ms.held[1], ms.held[2])[0]
            ax.fill(c[:, 0], c[:, 1], color="#e0a040", alpha=alpha, zorder=4)


def _cspace(ax, scene: Scene, scenes: list, trees: dict, LineCollection) -> None:
    """The motion whose planner grew the largest tree (without trees: the longest path)."""
    from tamp.record import motion_key

    if not scenes:
        ax.set_title("no motion", fontsize=8)
        return

    def size(ms) -> tuple:
        t = trees.get(motion_key(ms.role, ms.path), ((), None))[0]
        return sum(len(x) for x in t), len(ms.path)

    ms = max(scenes, key=size)
    got, raw = trees.get(motion_key(ms.role, ms.path), ((), None))
    grid = CSpaceGrid(scene.arm, 96)
    occ = grid.occupancy(ms.path[0], ms.fixed(), ms.held, ms.allowed)
    ax.imshow(np.where(occ, 0.35, 0.95), cmap="gray", vmin=0, vmax=1, origin="lower",
              extent=(-math.pi, math.pi, -math.pi, math.pi), interpolation="nearest")
    cont = tuple(lim is None for lim in scene.arm.limits[:2])
    for i, t in enumerate(got):
        segs = tree_segments(t, cont)
        ax.add_collection(LineCollection(segs, colors="#6090d0" if i == 0 else "#d08060", linewidths=0.5))
    if raw is not None:
        for k, piece in enumerate(torus_strips(raw[:, :2], cont)):
            ax.plot(piece[:, 0], piece[:, 1], "--", color="#f08c00", lw=1,
                    label="before shortcutting" if k == 0 else None)
    for k, piece in enumerate(torus_strips(ms.path[:, :2], cont)):
        ax.plot(piece[:, 0], piece[:, 1], "-", color="#14aa3c", lw=1.6, label="path" if k == 0 else None)
    ax.plot(*ms.path[0, :2], "o", color="#28aa46", ms=4)
    ax.plot(*ms.path[-1, :2], "*", color="#eba500", ms=7)
    ax.set_xlim(-math.pi, math.pi)
    ax.set_ylim(-math.pi, math.pi)
    ax.set_xlabel("joint 0 (rad)", fontsize=6)
    ax.set_ylabel("joint 1 (rad)", fontsize=6)
    ax.tick_params(labelsize=6)
    slice_note = "" if scene.arm.dof == 2 else f"\na slice through the start ({fixed_joints(scene.arm.dof)} fixed)"
    tree_note = f", {size(ms)[0]} tree edges" if got else ", no tree (saved solution)"
    ax.set_title(f"C-space: motion {ms.index} (step {ms.step}, {ms.role}){tree_note}{slice_note}", fontsize=7)
    ax.legend(fontsize=5, loc="upper right")
