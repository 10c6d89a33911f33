"""PDDL (STRIPS) encodings of the benchmark puzzles, for the classical planners tamp is compared with.

    python benchmarks/pddl_gen.py      # (re)writes benchmarks/pddl/

The encodings are the textbook ones a user of those planners would write:
Tower of Hanoi with ``clear``, ``on`` and ``smaller`` (as in the IPC), and
missionaries and cannibals as propositions over counts 0..n with static
``sum`` and ``safe`` facts (STRIPS has no numbers and no constraints, so the
safety rule becomes a precondition on the state the crossing leads to).
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent / "pddl"

HANOI_DOMAIN = """\
(define (domain hanoi)
  (:requirements :strips)
  (:predicates (clear ?x) (on ?x ?y) (smaller ?x ?y))
  (:action move
    :parameters (?disc ?from ?to)
    :precondition (and (smaller ?to ?disc) (on ?disc ?from) (clear ?disc) (clear ?to))
    :effect (and (clear ?from) (on ?disc ?to) (not (on ?disc ?from)) (not (clear ?to)))))
"""


def hanoi_problem(n: int) -> str:
    """d1 the smallest; all on peg1 (left), to peg3 (right), as in tamp's hanoi problems."""
    disks = [f"d{i}" for i in range(1, n + 1)]
    pegs = ["peg1", "peg2", "peg3"]
    init = [f"(smaller {p} {d})" for p in pegs for d in disks]
    init += [f"(smaller {disks[j]} {disks[i]})" for i in range(n) for j in range(i + 1, n)]
    init += ["(clear peg2)", "(clear peg3)", "(clear d1)", f"(on d{n} peg1)"]
    init += [f"(on d{i} d{i + 1})" for i in range(1, n)]
    goal = [f"(on d{n} peg3)"] + [f"(on d{i} d{i + 1})" for i in range(1, n)]
    return (f"(define (problem hanoi-{n}) (:domain hanoi)\n  (:objects {' '.join(pegs + disks)})\n"
            f"  (:init {' '.join(init)})\n  (:goal (and {' '.join(goal)})))\n")


MC_DOMAIN = """\
(define (domain missionaries)
  (:requirements :strips)
  (:predicates (ml ?n) (cl ?n) (boat-left) (boat-right) (load ?m ?c) (sum ?a ?b ?s) (safe ?m ?c))
  (:action cross-right
    :parameters (?m ?c ?dm ?dc ?m2 ?c2)
    :precondition (and (boat-left) (ml ?m) (cl ?c) (load ?dm ?dc) (sum ?m2 ?dm ?m) (sum ?c2 ?dc ?c)
                       (safe ?m2 ?c2))
    :effect (and (not (boat-left)) (boat-right) (not (ml ?m)) (ml ?m2) (not (cl ?c)) (cl ?c2)))
  (:action cross-left
    :parameters (?m ?c ?dm ?dc ?m2 ?c2)
    :precondition (and (boat-right) (ml ?m) (cl ?c) (load ?dm ?dc) (sum ?m ?dm ?m2) (sum ?c ?dc ?c2)
                       (safe ?m2 ?c2))
    :effect (and (not (boat-right)) (boat-left) (not (ml ?m)) (ml ?m2) (not (cl ?c)) (cl ?c2))))
"""


def mc_problem(n: int, boat: int) -> str:
    """n missionaries and n cannibals on the left bank (counts are of the left bank)."""
    nums = [f"n{i}" for i in range(n + 1)]
    init = ["(boat-left)", f"(ml n{n})", f"(cl n{n})"]
    init += [f"(load n{m} n{c})" for m in range(boat + 1) for c in range(boat + 1)
             if 1 <= m + c <= boat and (m == 0 or m >= c)]
    init += [f"(sum n{a} n{b} n{a + b})" for a in range(n + 1) for b in range(n + 1) if a + b <= n]
    init += [f"(safe n{m} n{c})" for m in range(n + 1) for c in range(n + 1)
             if (m == 0 or m >= c) and (n - m == 0 or n - m >= n - c)]
    return (f"(define (problem mc-{n}-{n}) (:domain missionaries)\n  (:objects {' '.join(nums)})\n"
            f"  (:init {' '.join(init)})\n  (:goal (and (ml n0) (cl n0) (boat-right))))\n")


def write_all(out: Path = HERE) -> None:
    out.mkdir(parents=True, exist_ok=True)
    files = {"hanoi-domain.pddl": HANOI_DOMAIN, "missionaries-domain.pddl": MC_DOMAIN,
             "missionaries-3-3.pddl": mc_problem(3, 2)}
    files.update({f"hanoi-{n}.pddl": hanoi_problem(n) for n in (3, 4, 6, 8, 10, 12, 13, 14)})
    for name, text in files.items():
        path = out / name
        if not path.exists() or path.read_text() != text:
            path.write_text(text)


if __name__ == "__main__":
    write_all()
    sys.exit(0)
