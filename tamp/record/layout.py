"""The recording's default blueprint as data: the views and how they are arranged.

One description for both writers: ``tamp.record.rerun_sink.blueprint``
builds rerun's ``rrb.Blueprint`` from it (for a viewer), and
``blueprint_calls`` gives the archetypes rerun logs for such a blueprint
(for the thin file writer, which does not import rerun). The test of the
thin writer compares the two in the files they write.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass

from tamp.record.calls import Call, R

__all__ = ["View", "Container", "LAYOUT", "blueprint_calls"]


@dataclass(frozen=True)
class View:
    """A view: its rerun class identifier ("2D", "Graph", ...), the entity it shows and its title."""

    cls: str
    origin: str
    name: str


@dataclass(frozen=True)
class Container:
    """A container ("horizontal", "vertical", "tabs") of views and containers."""

    kind: str
    parts: tuple
    column_shares: tuple[float, ...] | None = None
    row_shares: tuple[float, ...] | None = None


# the graph, the workspace and the C-space side by side; events, states and statistics below them
LAYOUT = Container("vertical", (
    Container("horizontal", (
        View("Graph", "/task/graph", "State graph (task level)"),
        View("2D", "/workspace", "Workspace"),
        View("2D", "/cspace", "C-space of the motion"),
    )),
    Container("horizontal", (
        View("TextLog", "/log", "Events"),
        Container("tabs", (View("TextDocument", "/task/state", "Symbolic state"),
                           View("TextDocument", "/task/plan", "Task plan tried"))),
        View("TimeSeries", "/stats", "Planner statistics per motion"),
    ), column_shares=(2, 1, 1)),
), row_shares=(3, 2))

DEFAULT_QUERY = "$origin/**"  # what rerun's views show by default: their origin and everything below it


def blueprint_calls(timeline: str, layout: Container = LAYOUT) -> list[tuple[str, Call]]:
    """What rerun 0.41's ``Blueprint(layout, TimePanel(timeline=...), collapse_panels=False)`` logs, in its order.

    Each view and container gets a fresh id, as in rerun; all at time 0 of
    the ``blueprint`` timeline (the caller sets it).
    """
    out: list[tuple[str, Call]] = []  # (entity, archetype)
    root = _log_part(layout, out)
    out.append(("viewport", R.ViewportBlueprint.from_fields(root_container=uuid.UUID(root.split("/")[1]).bytes)))
    out.append(("time_panel", R.TimePanelBlueprint.from_fields(timeline=timeline)))
    return out


def _log_part(part: View | Container, out: list) -> str:
    """Log a view or a container (its parts first, as rerun does); its blueprint path."""
    if isinstance(part, View):
        path = f"view/{uuid.uuid4()}"
        out.append((f"{path}/ViewContents", R.ViewContents.from_fields(query=[DEFAULT_QUERY])))
        out.append((path, R.ViewBlueprint.from_fields(class_identifier=part.cls, display_name=part.name,
                                                            space_origin=part.origin)))
        return path
    path = f"container/{uuid.uuid4()}"
    contents = [_log_part(p, out) for p in part.parts]
    out.append((path, R.ContainerBlueprint.from_fields(
        container_kind=part.kind, contents=contents,
        col_shares=None if part.column_shares is None else list(part.column_shares),
        row_shares=None if part.row_shares is None else list(part.row_shares))))
    return path
