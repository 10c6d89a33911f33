"""Reading a large PDDL problem: medians of N loads, beside the same problem in YAML.

A logistics-like problem with ``--facts`` init facts (packages at places,
places in cities) is written as PDDL and as the YAML 'tamp convert' makes of
it; both are loaded in the same rounds (interleaved, the machine is shared
and noisy), so the ratio PDDL/YAML says more than either figure.

    python benchmarks/pddl_import.py [--facts 10000] [--repeat 7] [--json FILE]
"""

from __future__ import annotations

from benchcli import check_output, positive, run_main, write_json  # first: signal handlers (sibling)

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path


ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tamp.lang.load import load  # noqa: E402
from tamp.pddl.yamlout import write_yaml  # noqa: E402

DOMAIN = ROOT / "tests" / "pddl" / "logistics-domain.pddl"
# the fewest facts that make a problem (two places, one package); fewer declared no package ('- package' types
# nothing: a load error). The most: a load holds about 2 KB per fact, so 1e6 facts are some 2 GB and minutes
MIN_FACTS = 3
MAX_FACTS = 1_000_000


def problem_text(facts: int) -> str:
    """About ``facts`` init facts: packages at places (90%) and places in cities (10%)."""
    places = max(2, facts // 10)
    packages = facts - places
    cities = max(1, places // 10)
    objs = (" ".join(f"pos{i}" for i in range(places)) + " - location\n    "
            + " ".join(f"c{i}" for i in range(cities)) + " - city\n    "
            + " ".join(f"p{i}" for i in range(packages)) + " - package tru0 - truck")
    init = [f"(in-city pos{i} c{i % cities})" for i in range(places)]
    init += [f"(at p{i} pos{i % places})" for i in range(packages)]
    return (f"(define (problem big) (:domain logistics)\n  (:objects {objs})\n  (:init (at tru0 pos0)\n    "
            + "\n    ".join(init) + f")\n  (:goal (at p0 pos{1 % places})))\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--facts", type=positive(int, "init facts", at_least=MIN_FACTS, at_most=MAX_FACTS), default=10_000,
                    help=f"init facts of the problem, {MIN_FACTS} to {MAX_FACTS:,} (default %(default)s; 100,000 "
                         "take about 25 s and 200 MB per load)")
    ap.add_argument("--repeat", type=positive(int), default=7, help="rounds, both loads in each (default %(default)s)")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = ap.parse_args()
    check_output(ap, "--json", args.json)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        pp = tmp / "big.pddl"
        pp.write_text(problem_text(args.facts))
        d, p = load(DOMAIN, pp)
        dy, py = write_yaml(d, p, tmp, [str(DOMAIN), str(pp)], [], ("domain", "problem"))
        times: dict[str, list[float]] = {"pddl": [], "yaml": []}
        for _ in range(args.repeat):
            for key, paths in (("pddl", (DOMAIN, pp)), ("yaml", (dy, py))):
                t = time.perf_counter()
                load(*paths)
                times[key].append(time.perf_counter() - t)
    med = {k: statistics.median(v) for k, v in times.items()}
    out = {"facts": len(p.init_facts), "repeat": args.repeat, "median_s": med,
           "ratio_pddl_over_yaml": med["pddl"] / med["yaml"], "runs_s": times}
    print(json.dumps(out, indent=1))
    if args.json:
        write_json(args.json, out)


if __name__ == "__main__":
    run_main(main, "; no figures")
