"""What 'tamp convert' carries beside the model: the YAML input's descriptions, and what PDDL leaves out."""

from __future__ import annotations

from tamp.lang.model import Domain, Problem


def yaml_notes(domain: tuple[str, str] | None, problem: tuple[str, str] | None) -> dict:
    """The ``description`` texts of a YAML domain and problem (file, text), which the model does not hold.

    ``{"domain": ..., "actions": {name: ...}, "problem": ...}``, each key only where the file has one."""
    from tamp.lang.yamlio import parse_yaml

    notes: dict = {}
    for which, source in (("domain", domain), ("problem", problem)):
        if source is None or "description" not in source[1]:  # most files have none: no second parse
            continue
        y, _ = parse_yaml(source[1], source[0])
        if not y.is_map:
            continue
        if y.get("description") is not None:
            notes[which] = y.get("description").plain()
        actions = y.get("actions") if which == "domain" else None
        if actions is not None and actions.is_map:
            found = {n: a.get("description").plain() for n, a in actions.value.items()
                     if a.is_map and a.get("description") is not None}
            if found:
                notes["actions"] = found
    return notes


def left_out(domain: Domain, problem: Problem, notes: dict | None = None) -> str | None:
    """What a PDDL export of this pair cannot hold, in words for a warning, or None when it holds everything.

    PDDL has no motion: the actions' ``skill:`` bindings and the problem's ``scene:`` are not written (the
    constraints are, regressed into the actions; numbers become number objects). ``notes`` are the YAML
    input's ``description`` texts (``yaml_notes``), which are not written either."""
    from tamp.lang.expr import unparse

    parts = []
    skills = [f"{a.name}: {a.skill.name}({', '.join(unparse(x) for x in a.skill.args)})"
              for a in domain.actions.values() if a.skill is not None]
    if skills:
        parts.append(f"the actions' skills ({'; '.join(skills)})")
    if problem.scene is not None:
        parts.append("the problem's scene")
    notes = notes or {}
    described = (["the domain"] if "domain" in notes else []) + \
        [f"action '{n}'" for n in notes.get("actions", {})] + (["the problem"] if "problem" in notes else [])
    if described:
        parts.append(f"the descriptions (of {', '.join(described)})")
    if not parts:
        return None
    listed = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    motion = " ('tamp run' on the PDDL files plans at the task level only: keep the YAML files for the " \
             "motions)" if skills or problem.scene is not None else ""
    return f"PDDL cannot hold {listed}: the PDDL files leave {'them' if len(parts) > 1 else 'it'} out{motion}"
