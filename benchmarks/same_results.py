"""Fingerprints of planner results, to show two revisions plan the same for the same seed.

    PYTHONPATH=/path/to/checkout python benchmarks/same_results.py [--seeds N] [--iterations N] > fp.json

Per scene x planner x metric (L1 at the benchmark's step, euclidean at the
default step) x seed, under an iteration budget (deterministic): status,
nodes, iterations, checks, shortcut checks and a hash of the raw and the
shortcut path's bytes, every tree's bytes and the generator's state and next
draws. Run it once per checkout and compare the outputs byte for byte: a
speed-up that keeps the arithmetic gives the same file.
"""

from __future__ import annotations

from benchcli import positive, run_main  # first: signal handlers (sibling)

import argparse
import hashlib
import json
import math
import sys

import numpy as np

from tamp.motion import Budget, JointSpace, MotionQuery, SpaceInfo, make_planner
from tamp.motion.scenes import SCENES

PLANNERS = ("rrt-connect", "rrt", "goal-bias-rrt", "rrt-star")
# rrt-star is given the budget as its own max_iterations too, which it bounds
MAX_ITERATIONS = next(p.high for p in make_planner("rrt-star").declared_params() if p.name == "max_iterations")


def fingerprint(scene_name: str, planner: str, metric: str, seed: int, iterations: int) -> list:
    scene = SCENES[scene_name]()
    si = SpaceInfo(JointSpace.for_arm(scene.world.arm, metric), scene.world, 0.02)
    params: dict = {"range": 0.2 * math.pi * scene.links} if metric == "l1" else {}
    if planner == "rrt-star":
        params["max_iterations"] = iterations
    rng = np.random.default_rng(seed)
    res = make_planner(planner, **params).plan(MotionQuery(si, scene.start, scene.goal),
                                               Budget(max_iterations=iterations, max_seconds=1000), rng)
    h = hashlib.sha256(res.status.value.encode())
    for part in (res.path, res.raw_path, *res.trees):
        if part is not None:
            h.update(np.ascontiguousarray(part).tobytes())
    h.update(json.dumps(rng.bit_generator.state, sort_keys=True, default=str).encode())
    h.update(rng.random(3).tobytes())
    return [res.status.value, res.nodes, res.iterations, res.checks, res.smooth_checks, h.hexdigest()[:16]]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=positive(int), default=8,
                    help="seeds 0..SEEDS-1 per scene, planner and metric (default %(default)s)")
    ap.add_argument("--iterations", type=positive(int, at_most=MAX_ITERATIONS), default=3000,
                    help="iteration budget of every plan, the same in both checkouts (default %(default)s, "
                         f"at most {MAX_ITERATIONS})")
    args = ap.parse_args(argv)
    out = {f"{s}/{p}/{m}/{seed}": fingerprint(s, p, m, seed, args.iterations)
           for s in SCENES for p in PLANNERS for m in ("l1", "euclidean") for seed in range(args.seeds)}
    json.dump(out, sys.stdout, indent=0)
    print()
    return 0


if __name__ == "__main__":
    run_main(main, "; no fingerprints (a partial set would not compare)")
