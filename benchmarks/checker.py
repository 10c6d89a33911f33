"""Checker cost per configuration on the benchmark scenes, optionally against another revision's checker.

    python benchmarks/checker.py [--scene NAME ... | all] [--repeats N] [--against REV] [--json FILE]

Per scene: microseconds per ``is_valid`` call on free and on uniform
configurations, and per configuration inside ``check_motion`` (the planners'
batched path) on motions of the default step (L1) from free configurations,
all of them and only the entirely free ones. The minimum over ``--repeats``
interleaved repeats: on a shared machine a repeat that was preempted is
slower, never faster, so the minimum is the checker's own cost. With ``--against REV`` the ``Collider`` of
``tamp/motion/collide.py`` at git revision REV is built for the same scene
state and timed in the same repeats, so the two can be compared as ratios
on a loaded machine.
"""

from __future__ import annotations

from benchcli import check_output, nonempty, positive, refuse_twice, run_main, write_json  # first: signal handlers (sibling)

import argparse
import importlib.util
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from tamp.motion import JointSpace, SpaceInfo
from tamp.motion.collide import Collider
from tamp.motion.scenes import SCENES, Scene


def _old_collider_class(ap: argparse.ArgumentParser, rev: str):
    """The ``Collider`` of ``tamp/motion/collide.py`` at git revision ``rev``; a revision that cannot give one is
    argparse's usage error (exit 2), checked before any timing."""
    root = Path(__file__).resolve().parent.parent
    hint = "give a commit, branch or tag of this checkout's repository, e.g. main or HEAD~1"
    try:
        proc = subprocess.run(["git", "show", f"{rev}:tamp/motion/collide.py"], cwd=root, capture_output=True,
                              text=True)
    except OSError as err:
        ap.error(f"--against {rev}: cannot run git ({err.strerror or err}); --against needs git and a git "
                 "checkout of tamp")
    if proc.returncode != 0:
        why = (proc.stderr.strip().splitlines() or [f"git exit {proc.returncode}"])[-1].removeprefix("fatal: ").rstrip(".")
        ap.error(f"--against {rev}: cannot read tamp/motion/collide.py at that revision ({why}; {hint})")
    path = Path(tempfile.mkdtemp()) / "collide_ref.py"
    path.write_text(proc.stdout)
    spec = importlib.util.spec_from_file_location("collide_ref", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["collide_ref"] = module  # dataclasses look their module up while it loads
    try:
        spec.loader.exec_module(module)
        return module.Collider
    except Exception as err:  # noqa: BLE001 - any failure of another revision's code is the revision's
        ap.error(f"--against {rev}: its tamp/motion/collide.py gives no Collider this checkout can load "
                 f"({type(err).__name__}: {err})")


def _collider(cls, scene: Scene):
    """The scene's checker built by ``cls`` exactly as World._compile builds it."""
    w = scene.world
    fixed = [(f"obstacle {n!r}", b) for n, b in w.obstacles.items()] + [(f"object {n!r}", b) for n, b in w.resting.items()]
    last = w.arm.dof - 1
    ignore = [(last, len(w.obstacles) + j) for j, n in enumerate(w.resting) if n in w.allowed]
    return cls(w.arm, fixed, w.held, w.self_collision, ignore)


def _measure(col, scene: Scene, free: list, uniform: list, motions: list, free_motions: list) -> dict:
    out = {}
    for key, rows in (("is_valid_free_us", free), ("is_valid_uniform_us", uniform)):
        t = time.perf_counter()
        for q in rows:
            col.is_valid(q)
        out[key] = (time.perf_counter() - t) / len(rows) * 1e6
    si = SpaceInfo(JointSpace.for_arm(scene.world.arm, "l1"), col, 0.02)
    for key, ms in (("check_motion_us", motions), ("check_motion_free_us", free_motions)):
        si.checks = 0
        t = time.perf_counter()
        for a, b in ms:
            si.check_motion(a, b)
        out[key] = (time.perf_counter() - t) / max(1, si.checks) * 1e6
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", nargs="+", default=["all"], metavar="NAME",
                    help=f"scenes: {', '.join(SCENES)}, or all (default)")
    ap.add_argument("--repeats", type=positive(int), default=9, help="interleaved repeats (default %(default)s)")
    ap.add_argument("--against", metavar="REV", type=nonempty("a git revision, e.g. main or HEAD~1"),
                    help="also time the Collider of this git revision")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = ap.parse_args(argv)
    check_output(ap, "--json", args.json)
    refuse_twice(ap, "--scene", args.scene)
    scenes = list(SCENES) if "all" in args.scene else args.scene
    unknown = [s for s in scenes if s not in SCENES]
    if unknown:
        ap.error(f"unknown scene {', '.join(unknown)} (choose from {', '.join(SCENES)}, or all)")
    if args.repeats < 1:
        ap.error("--repeats must be at least 1")
    ref = _old_collider_class(ap, args.against) if args.against else None
    if ref:
        try:  # built as this checkout builds its own, before any timing
            _collider(ref, SCENES[scenes[0]]())
        except Exception as err:  # noqa: BLE001 - another revision's constructor
            ap.error(f"--against {args.against}: its Collider cannot be built as this checkout builds one "
                     f"({type(err).__name__}: {err})")
    result = {}
    for name in scenes:
        scene = SCENES[name]()
        rng = np.random.default_rng(0)
        uniform = [q.tolist() for q in rng.uniform(-math.pi, math.pi, (3000, scene.links))]
        ours = _collider(Collider, scene)
        free = [q for q in uniform if ours.is_valid(q)]
        si = SpaceInfo(JointSpace.for_arm(scene.world.arm, "l1"), ours, 0.02)
        step = 0.2 * math.pi * scene.links
        motions = [(np.array(q), si.space.steer(np.array(q), rng.uniform(-math.pi, math.pi, scene.links), step)[0])
                   for q in free[:300]]
        free_motions = [(a, b) for a, b in motions if si.check_motion(a, b)]
        checkers = {"tamp": ours} | ({f"ref {args.against}": _collider(ref, scene)} if ref else {})
        samples: dict[str, list[dict]] = {k: [] for k in checkers}
        for _ in range(args.repeats):
            for key, col in checkers.items():
                samples[key].append(_measure(col, scene, free, uniform, motions, free_motions))
        result[name] = {key: {m: min(s[m] for s in rows) for m in rows[0]} for key, rows in samples.items()}
        result[name]["free_motions"] = f"{len(free_motions)}/{len(motions)}"
        line = f"{name} ({scene.links} links, {scene.boxes} boxes):"
        for key in checkers:
            r = result[name][key]
            line += (f"  [{key}] is_valid free {r['is_valid_free_us']:.2f} uniform {r['is_valid_uniform_us']:.2f}"
                     f" check_motion {r['check_motion_us']:.2f} free {r['check_motion_free_us']:.2f} us")
        if ref:
            a, b = result[name]["tamp"], result[name][f"ref {args.against}"]
            ratio = {m: a[m] / b[m] for m in a}
            result[name]["ratio_tamp_over_ref"] = ratio
            line += "  ratio " + " ".join(f"{m.replace('_us', '')} {v:.2f}" for m, v in ratio.items())
        print(line, flush=True)
    if args.json:
        write_json(args.json, result)
    return 0


if __name__ == "__main__":
    run_main(main, "; the scenes printed above are finished, no --json written")
