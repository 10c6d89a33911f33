"""Nearest-neighbour crossover: linear scan vs the periodic KD-tree vs the compiled one, as a tree grows.

    python benchmarks/nn.py [--dims 2 6 10] [--sizes 500 1000 ...] [--metric l1|euclidean] [--json FILE]

For each tree size n: grow a tree to n/2 nodes, then time n/2 rounds of one
nearest query plus one insertion (what an RRT iteration does), once with
the linear scan only, once with the KD-tree index from the start asked one
target at a time (``Tree.nearest``, as rrt-connect and rrt-star ask), and
once asked for blocks of 128 targets (``Tree.nearest_of``, as rrt and
goal-bias-rrt ask); all three with numpy's structures (``compiled=False``).
Then once with the compiled exact KD-tree (planners/_nearest.c, what a tree
uses where it is built), one target at a time. Reports microseconds per
round (median of --repeats) and the ratios to the scan.
"""

from __future__ import annotations

from benchcli import check_output, positive, refuse_twice, run_main, write_json  # first: signal handlers (sibling)

import argparse
import statistics
import sys
import time

import numpy as np

from tamp.motion import JointSpace
from tamp.motion.planners.neighbours import backend, compiled_kdtree, kd_tree_class
from tamp.motion.planners.sampling import BLOCK
from tamp.motion.planners.tree import Tree
from tamp.motion.space import METRICS

# the arrays are n x D floats, a few of them at once: at these limits some 256 MB each, a size that a
# machine can hold; beyond them numpy's MemoryError (a tree's joint space is an arm's: tens of links at most)
MAX_DIMS = 32
MAX_SIZE = 1_000_000


def per_round(space: JointSpace, n: int, kd_from: float, seed: int, block: int = 0, compiled: bool = False) -> float:
    """Microseconds per (nearest, insertion) round; ``block`` > 0: targets asked in blocks (``nearest_of``);
    ``compiled``: the compiled KD-tree answers (kd_from and block then make no difference)."""
    rng = np.random.default_rng(seed)
    pts = space.low + (space.high - space.low) * rng.random((n, space.dim))
    targets = space.low + (space.high - space.low) * rng.random((n - n // 2, space.dim))  # one per round
    tree = Tree(space, capacity=n, kd_from=int(min(kd_from, 2**62)), compiled=compiled)
    for q in pts[: n // 2]:
        tree.add(q)
    rows = pts[n // 2:].tolist()
    t = time.perf_counter()
    if block:
        for lo in range(0, len(targets), block):
            chunk = targets[lo:lo + block]
            for k, q in enumerate(rows[lo:lo + block]):
                tree.nearest_of(chunk, k)
                tree.add(q)
    else:
        for q, target in zip(rows, targets):
            tree.nearest(target)
            tree.add(q)
    return (time.perf_counter() - t) / (n - n // 2) * 1e6


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dims", type=positive(int, at_most=MAX_DIMS), nargs="+", default=[2, 6, 10], metavar="D",
                    help=f"dimensions of the torus, at most {MAX_DIMS} (default %(default)s)")
    ap.add_argument("--sizes", type=positive(int, at_most=MAX_SIZE), nargs="+",
                    default=[100, 250, 500, 1000, 2000, 4000, 8000, 16000, 32000],
                    metavar="N", help=f"tree sizes, each 2 to {MAX_SIZE:,}: n/2 nodes grown, then n/2 rounds timed "
                                      "(default %(default)s)")
    ap.add_argument("--metric", choices=METRICS, default="l1", help="the space's metric (default %(default)s)")
    ap.add_argument("--repeats", type=positive(int), default=3, help="repeats per size; medians (default %(default)s)")
    ap.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    args = ap.parse_args(argv)
    check_output(ap, "--json", args.json)
    refuse_twice(ap, "--dims", args.dims)
    refuse_twice(ap, "--sizes", args.sizes)
    if min(args.sizes) < 2:
        ap.error(f"argument --sizes: each must be at least 2 (n/2 nodes grown, then n/2 rounds), "
                 f"got {min(args.sizes)}")
    kd_tree_class()  # scipy.spatial's one-time import (~0.25 s), not inside the first KD timing
    built = compiled_kdtree() is not None
    rows = []
    print("dims | nodes | linear us | kd us | kd block us | compiled us | kd / linear | kd block / linear | "
          "compiled / linear" + ("" if built else f"   (compiled: - ; trees use the {backend()})"))
    for d in args.dims:
        space = JointSpace.torus(d, args.metric)
        for n in args.sizes:
            lin = statistics.median(per_round(space, n, float("inf"), s) for s in range(args.repeats))
            kd = statistics.median(per_round(space, n, 0, s) for s in range(args.repeats))
            kdb = statistics.median(per_round(space, n, 0, s, BLOCK) for s in range(args.repeats))
            com = statistics.median(per_round(space, n, 0, s, compiled=True) for s in range(args.repeats)) \
                if built else None
            rows.append({"dims": d, "nodes": n, "linear_us": lin, "kd_us": kd, "kd_block_us": kdb,
                         "compiled_us": com, "ratio": kd / lin, "block_ratio": kdb / lin,
                         "compiled_ratio": None if com is None else com / lin})
            shown = ("-", "-") if com is None else (f"{com:.1f}", f"{com / lin:.2f}")
            print(f"{d} | {n} | {lin:.1f} | {kd:.1f} | {kdb:.1f} | {shown[0]} | {kd / lin:.2f} | {kdb / lin:.2f} | "
                  f"{shown[1]}", flush=True)
    if args.json:
        write_json(args.json, {"metric": args.metric, "nearest_neighbours": backend(), "rows": rows})
    return 0


if __name__ == "__main__":
    run_main(main, "; the rows printed above are the finished sizes, no --json written")
