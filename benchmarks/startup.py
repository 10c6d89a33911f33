"""Start-up time of the ``tamp`` command: medians of N runs, beside ``python -c pass``.

The machine is shared and noisy, so the commands are interleaved (one run of
each per round) and ``python -c pass`` is measured in the same rounds: the
ratio to it says more than the absolute figure.

    python benchmarks/startup.py [--repeat 10] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RIVER = ["domains/river.yaml", "problems/default.yaml"]
TAMP = [sys.executable, "-m", "tamp.cli"]

# (label, argv, target in seconds from issue 9, or None)
COMMANDS: list[tuple[str, list[str], float | None]] = [
    ("python -c pass", [sys.executable, "-c", "pass"], None),
    ("tamp --version", TAMP + ["--version"], 0.15),
    ("tamp --help", TAMP + ["--help"], 0.15),
    ("tamp validate river", TAMP + ["validate", *RIVER], 0.35),
    ("tamp run river", TAMP + ["run", *RIVER], 0.45),
    ("tamp run river --task-only", TAMP + ["run", *RIVER, "--task-only"], None),
]


def time_once(argv: list[str]) -> float:
    """Wall time of one run, from fork to exit; a failure stops the benchmark."""
    t = time.perf_counter()
    proc = subprocess.run(argv, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    dt = time.perf_counter() - t
    if proc.returncode != 0:
        sys.exit(f"{' '.join(argv)} failed ({proc.returncode}): {proc.stderr.decode()[-500:]}")
    return dt


def measure(repeat: int) -> dict[str, list[float]]:
    times: dict[str, list[float]] = {label: [] for label, _, _ in COMMANDS}
    for label, argv, _ in COMMANDS:  # warm the file cache once, untimed
        time_once(argv)
    for _ in range(repeat):
        for label, argv, _ in COMMANDS:
            times[label].append(time_once(argv))
    return times


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = ap.parse_args()
    times = measure(args.repeat)
    base = statistics.median(times["python -c pass"])
    rows = []
    print(f"{'command':<30} {'median s':>9} {'min s':>7} {'x pass':>7} {'target s':>9}")
    for label, _, target in COMMANDS:
        med = statistics.median(times[label])
        rows.append({"command": label, "median": med, "min": min(times[label]), "ratio": med / base,
                     "target": target, "runs": times[label]})
        t = f"{target:.2f}" if target else "-"
        print(f"{label:<30} {med:>9.3f} {min(times[label]):>7.3f} {med / base:>7.1f} {t:>9}")
    if args.json:
        Path(args.json).write_text(json.dumps({"repeat": args.repeat, "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
