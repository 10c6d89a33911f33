"""benchmarks/same_results.py: a fingerprint repeats for a seed and tells seeds and planners apart."""

import importlib.util
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "same_results.py"


def _load(monkeypatch):
    monkeypatch.syspath_prepend(str(SCRIPT.parent))  # as 'python benchmarks/same_results.py': its sibling benchcli
    spec = importlib.util.spec_from_file_location("same_results", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_fingerprint_is_a_function_of_the_seed(monkeypatch):
    fp = _load(monkeypatch).fingerprint
    first = fp("report", "rrt-connect", "l1", 0, 300)
    assert fp("report", "rrt-connect", "l1", 0, 300) == first
    assert fp("report", "rrt-connect", "l1", 1, 300)[-1] != first[-1]
    assert fp("report", "rrt", "l1", 0, 300)[-1] != first[-1]
