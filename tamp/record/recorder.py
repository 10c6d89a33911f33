"""The rerun recorder: what each stage's news looks like in rerun, as calls a sink makes (``tamp.record.calls``).

It does not import rerun: ``tamp.record.rerun_sink`` makes the calls, in a
child process for a file and in this one for a viewer.

Entities (see docs/recording.md):

    /task/graph        GraphNodes + GraphEdges: states, and one small node per
                       edge labelled with its grounded action (graph edges
                       carry no labels or colours in rerun); initial, goal,
                       plan and infeasible edges coloured
    /task/plan         TextDocument per task plan tried: each step and its state
    /task/state        TextDocument: the symbolic state at each step of the solution
    /log               TextLog events with levels
    /workspace/...     obstacles, slots, resting objects, the arm and the held object
    /cspace/...        occupancy image, the trees (tree_start, tree_goal), the path
                       before (path_raw) and after shortcutting (path), start, goals
    /stats/...         Scalars per motion: nodes, checks, ms, length

Timelines: ``attempt`` (task plan tried), ``motion`` (motion planned),
``frame`` (trajectory configuration) and ``step`` (task step of that frame).
While planning, ``frame`` and ``step`` stay at 0, so that what was tried is
also visible on the trajectory's timelines.
"""

from __future__ import annotations

import functools
import logging
from pathlib import Path

import numpy as np

from tamp.record import Recorder, motion_key
from tamp.record.calls import R, T
from tamp.record.writer import ChildSink
from tamp.record.cspace import ArmShape, BoxShape, CSpaceGrid, to_pixels
from tamp.record.frames import box_strip, held_corners, joint_points, motion_scenes, tree_segments
from tamp.words import plural

log = logging.getLogger(__name__)


def _committed(method):
    """After each call of the stages, its operations go to the sink (to the child, while planning goes on)."""
    @functools.wraps(method)
    def wrapper(self, *a, **k):
        try:
            return method(self, *a, **k)
        finally:
            self.out.commit()
    return wrapper

MAX_GRAPH_STATES = 300  # above this, only the neighbourhood of each task plan is recorded
LABEL_CHARS = 90
LIVE = ("spawn", "connect")  # sinks a viewer watches while planning: C-space views are logged at once

GREY, LIGHT = (150, 150, 150), (200, 200, 200)
START_C, GOAL_C, PLAN_C, BAD_C = (40, 170, 70), (235, 165, 0), (40, 110, 230), (220, 40, 40)
TREE_C = ((120, 160, 220), (220, 150, 110))  # start tree, goal tree
RAW_C, PATH_C = (240, 140, 0), (20, 170, 60)
OBJECT_C = (160, 100, 40)


def _status_text(status: str, text: str) -> str:
    """``status: text``, without saying the status twice ("interrupted: interrupted (Ctrl-C)")."""
    return text if text.startswith(status) else f"{status}: {text}"


class RerunRecorder(Recorder):
    reserved: Path | None = None  # the default name's empty placeholder (record.default_path), if one was made

    def __init__(self, kind: str, target, *, domain, problem, scene, what: str = "run", writer=None) -> None:
        self.domain, self.problem, self.scene = domain, problem, scene
        timeline = "frame" if scene is not None else "attempt"
        self.out = None
        if kind == "save":  # a file: written by a child process, on the other core (tamp.record.writer)
            self.path = Path(target)
            try:
                self.out = ChildSink(self.path, timeline, writer)
            except OSError as e:  # no process to be had: write it from here, with the same thin writer
                log.debug("recording %s: no child process (%s); writing it from this process", self.path, e)
        if self.out is None:  # a viewer (here, so that a missing one is an error at once), or a file without a child
            from tamp.record.rerun_sink import DirectSink, FileSink

            self.out = FileSink(self.path, timeline) if kind == "save" else DirectSink(kind, target, timeline)
            log.debug("recording from this process to %s%s", kind, f" {target}" if target else "")
        self.out.op("name", f"{what} {domain.name} / {problem.name}")
        self._attempt = self._motion = 0
        self._steps: list = []
        self._hidden: set = set()
        self._plans: list[set] = []  # each plan's states
        self._plan_edges: list[set] = []  # and its edges
        self._sg = None
        self._texts: dict[int, str] = {}
        self._graph_ids: list[str] | None = None  # the nodes last logged, and from how many states
        self._graph_states = 0
        self._shown: set[int] | None = None  # the states recorded, when the graph is too big for all
        self._cspace: dict[tuple, dict] = {}  # motion_key -> the C-space view logged when it was planned
        self._live = kind in LIVE  # a viewer is watching: log each motion's C-space as it is planned
        self._views: list[tuple] = []  # otherwise (a file): sent as columns at the end, like the rest below
        self._stats: list[tuple] = []  # per motion planned, sent as columns at the end
        self._quiet: list[tuple] = []  # DEBUG events (each solved motion), likewise
        self._keys = 0  # values kept by the sink (``_kept``)
        self._status: str | None = None  # the final status logged last (``finished``, ``outcome``)
        self.grid = CSpaceGrid(scene.arm) if scene is not None else None
        self._at(attempt=0, motion=0, frame=0, step=0)
        if scene is not None:
            self._scene_static()

    # --- helpers ----------------------------------------------------------------------------

    def _log(self, entity: str, *calls, static: bool = False) -> None:
        self.out.op("log", entity, calls, static)

    def _columns(self, entity: str, indexes: list, columns, lengths=None) -> None:
        """``send_columns``; with ``lengths``, the columns partitioned into rows of those lengths."""
        self.out.op("columns", entity, indexes, columns, None if lengths is None else np.asarray(lengths, dtype=int))

    def _at(self, **times: int) -> None:
        for name, v in times.items():
            self.out.op("time", name, v)

    def _describe(self, state: int) -> str:
        """A state in words, once per state (a long plan's states are described three times)."""
        text = self._texts.get(state)
        if text is None:
            text = self._texts[state] = self._sg.describe(state)
        return text

    def _event(self, text: str, level: str = "INFO") -> None:
        self._log("/log", R.TextLog(text, level=level))

    # --- the task level ---------------------------------------------------------------------

    @_committed
    def graph(self, sg) -> None:
        self._sg = sg
        n, e = sg.num_states, sg.num_edges
        pruned = ", ".join(f"{k} {v}" for k, v in sorted(sg.pruned.items())) or "none"
        self._event(f"state graph built: {n:,} safe states, {e:,} transitions, {plural(len(sg.goals), 'goal state')}; "
                    f"unsafe transitions pruned by constraint: {pruned}")
        if n > MAX_GRAPH_STATES:
            self._shown = set()
            self._event(f"the graph has {n:,} states, more than {MAX_GRAPH_STATES}: only the neighbourhood of each "
                        f"task plan is recorded", "WARN")
        else:
            self._log_graph()

    def _states(self) -> list[int]:
        sg = self._sg
        return list(range(sg.num_states)) if self._shown is None else sorted(self._shown)

    def _grow_neighbourhood(self, steps) -> None:
        """Add a plan's states, then their successors while the total stays under the threshold."""
        sg = self._sg
        path = [0] + [s.target for s in steps]
        self._shown.update(path)
        for u in path:
            for v in sg.graph.successors(u):
                if len(self._shown) >= MAX_GRAPH_STATES:
                    return
                if v >= 0:
                    self._shown.add(v)

    def _log_graph(self) -> None:
        """The graph with its colours now; when only colours changed, just the colours (labels are the cost)."""
        sg = self._sg
        states = self._states()
        if self._graph_ids is not None and len(states) == self._graph_states:
            self._log("/task/graph", R.GraphNodes.from_fields(node_ids=self._graph_ids,
                                                                  colors=self._graph_colors(states)))
            return
        keep = set(states)
        goals = set(sg.goals)
        ids, labels, radii = [], [], []
        for s in states:
            ids.append(f"s{s}")
            text = self._describe(s)
            mark = " (initial)" if s == 0 else " (goal)" if s in goals else ""
            labels.append(f"{s}{mark}: {text[:LABEL_CHARS] + ('...' if len(text) > LABEL_CHARS else '')}")
            radii.append(12.0 if s == 0 or s in goals else 9.0)
        edges = []
        for u in states:  # each edge as a small node of its own, so that it has a label and a colour
            for _, v, k in sg.graph.out_edges(u, keys=True):
                if v < 0 or v not in keep:
                    continue
                eid = f"a{u}.{k}.{v}"
                ids.append(eid)
                labels.append(sg.action(k).label)
                radii.append(4.0)
                edges += [(f"s{u}", eid), (eid, f"s{v}")]
        colors = self._graph_colors(states)
        self._log("/task/graph", R.GraphNodes(ids, labels=labels, colors=colors, radii=radii, show_labels=True),
                     R.GraphEdges(edges, graph_type="directed"))
        self._graph_ids, self._graph_states = ids, len(states)

    def _graph_colors(self, states: list[int]) -> list:
        """The colours of the nodes of ``_log_graph``, in the same order."""
        sg = self._sg
        keep = set(states)
        plan_states = set().union(*self._plans[-1:]) if self._plans else set()
        plan_edges = self._plan_edges[-1] if self._plans else set()
        goals = set(sg.goals)
        colors = [START_C if s == 0 else GOAL_C if s in goals else PLAN_C if s in plan_states else GREY for s in states]
        for u in states:
            for _, v, k in sg.graph.out_edges(u, keys=True):
                if v >= 0 and v in keep:
                    colors.append(BAD_C if (u, v, k) in self._hidden else PLAN_C if (u, v, k) in plan_edges else LIGHT)
        return colors

    @_committed
    def plan_found(self, attempt, steps) -> None:
        self._attempt = attempt.index
        self._at(attempt=attempt.index)
        self._steps = list(steps)
        self._plans.append({0, *(s.target for s in steps)})
        self._plan_edges.append({s.edge for s in steps})
        if self._shown is not None:
            self._grow_neighbourhood(steps)
        if self._sg is not None:
            self._log_graph()
        plan = ", ".join(attempt.plan) or "(no steps: the goal holds already)"
        self._event(f"task plan {attempt.index} found (cost {attempt.cost}, {len(steps)} steps): {plan}")
        self._log("/task/plan", R.TextDocument(self._plan_doc(attempt.index, attempt.cost, steps),
                                                    media_type="text/markdown"))

    def _plan_doc(self, index: int, cost: float, steps) -> str:
        lines = [f"# Task plan {index} (cost {cost})", "", f"0. initial state: {self._describe(0)}"]
        for i, s in enumerate(steps, 1):
            lines.append(f"{i}. **{s.label}** (cost {s.cost}) -> {self._describe(s.target)}")
        return "\n".join(lines)

    @_committed
    def step_failed(self, failure, edges) -> None:
        self._hidden |= set(edges)
        self._event(f"step {failure.step} {failure.action}: {failure.skill} failed from state {{{failure.state}}}: "
                    f"{failure.reason}", "ERROR")
        scope = (" from every state (the failure depends only on the binding)" if failure.static else "")
        self._event(f"backtracking: hiding {len(edges)} edge{'s' if len(edges) != 1 else ''} "
                    f"({', '.join(failure.hidden)}){scope}; searching again", "WARN")
        if self._sg is not None:
            self._log_graph()

    @_committed
    def task_solved(self, sol) -> None:
        from tamp.refine.records import Attempt

        self.graph(sol.graph)
        if sol:
            self.plan_found(Attempt(1, [s.label for s in sol.steps], sol.cost), sol.steps)
            self._event(f"solved: a plan of {len(sol.steps)} steps, cost {sol.cost} (task level only)")
            self._status = "solved"
            self._state_docs(sol.steps, [0] * (len(sol.steps) + 1))
        else:
            self._event(f"no plan: {sol.result.reason}", "ERROR")
            self._status = sol.status.value

    def _state_docs(self, steps, frames: list[int]) -> None:
        docs = [f"**Initial state**\n\n{self._describe(0)}"]
        docs += [f"**Step {i} of {len(steps)}: {s.label}** (cost {s.cost})\n\n{self._describe(s.target)}"
                 for i, s in enumerate(steps, 1)]
        self._columns("/task/state", indexes=[R.TimeColumn("step", sequence=range(len(docs))),
                                                R.TimeColumn("frame", sequence=frames[: len(docs)])],
                        columns=R.TextDocument.columns(text=[d.replace(", ", "  \n") for d in docs],
                                                        media_type=["text/markdown"] * len(docs)))

    # --- the motion level -------------------------------------------------------------------

    def _scene_static(self) -> None:
        sc = self.scene
        names = list(sc.obstacles)  # arrays, not lists of strips: they convert much faster
        outlines = np.array([box_strip(b) for b in sc.obstacles.values()]).reshape(-1, 5, 2)
        self._log("/workspace/obstacles", R.LineStrips2D(outlines, labels=names, colors=(90, 90, 90), radii=0.02),
                     static=True)
        slots = [(f"{p.name} {i}", s[:2]) for p in sc.locations.values() for i, s in enumerate(p.slots)]
        if slots:
            self._log("/workspace/slots", R.Points2D(np.array([xy for _, xy in slots]),
                                                         labels=[n for n, _ in slots], radii=0.03,
                                                         colors=(170, 170, 170)), static=True)
        start = joint_points(sc.arm, np.asarray(sc.start))[0]
        self._log("/workspace/start", R.LineStrips2D(start[None], radii=0.02, colors=(200, 200, 230),
                                                         labels=["arm at its start"]), static=True)
        self._objects({n: p.box(sc.objects[n].size) for n, p in sc.initial.items()})
        g = self.grid.size
        square = np.array([[(0, 0), (g, 0), (g, g), (0, g), (0, 0)]], dtype=float)
        self._log("/cspace/frame", R.LineStrips2D(square, radii=0.15, colors=(60, 60, 60),
                                                      labels=[self.grid.label()]), static=True)
        self._log("/cspace", R.AnnotationContext([(1, "start tree", TREE_C[0]), (2, "goal tree", TREE_C[1]),
                                                      (3, "start", START_C), (4, "goal", GOAL_C),
                                                      (5, "path before shortcutting", RAW_C),
                                                      (6, "path after shortcutting", PATH_C)]), static=True)
        # what never changes is logged once, statically: each motion then sends two components per entity
        self._log("/cspace/trees", R.LineStrips2D.from_fields(radii=0.12), static=True)
        self._log("/cspace/paths", R.LineStrips2D.from_fields(radii=0.3), static=True)
        self._log("/cspace/ends", R.Points2D.from_fields(radii=0.8), static=True)
        self._log("/cspace/occupancy", R.Image.from_fields(format=R.components.ImageFormat(
            width=g, height=g, color_model="L", channel_datatype="U8")), static=True)

    def _objects(self, resting: dict) -> None:
        names = sorted(resting)
        self._log("/workspace/objects", R.LineStrips2D(np.array([box_strip(resting[n]) for n in names]),
                                                           labels=names, radii=0.025, colors=OBJECT_C))

    @_committed
    def motion(self, rec, world=None, query=None, result=None) -> None:
        self._motion += 1
        self._at(motion=self._motion)
        where = f"step {rec.step} {rec.label}, {rec.role} ({rec.goal})"
        if result is None:
            self._event(f"motion {self._motion}: {where}: answered from the cache ({rec.status.value})", "DEBUG")
            return
        fixed = ([(f"obstacle {n!r}", b) for n, b in world.obstacles.items()]
                 + [(f"object {n!r}", b) for n, b in world.resting.items()])
        allowed = frozenset(f"object {n!r}" for n in world.allowed)
        occ = self._occupancy(query.start, fixed, world.held, allowed, world.self_collision)
        if not self._live:  # its columns go at the end: the sink makes the image now, while planning goes on
            occ = self._kept(occ)
        view = self._cspace_view(occ, result.trees, result.raw_path, rec.path if rec else None, query.start,
                                 query.goals)
        if self._live:
            self._log_view(view)
        else:
            self._views.append((self._motion, self._attempt, view))
        if rec:
            self._cspace[motion_key(rec.role, rec.path)] = view
        stats = f"{rec.nodes} nodes, {rec.checks} checks, {rec.seconds * 1e3:.1f} ms"
        self._stats.append((self._motion, self._attempt, float(rec.nodes), float(rec.checks), rec.seconds * 1e3,
                            float("nan") if rec.length is None else float(rec.length)))
        if rec:
            self._quiet.append((self._motion, self._attempt, f"motion {self._motion}: {where}: solved, {stats}, "
                                                             f"{rec.length:.2f} rad"))
        else:
            state = self._describe(self._steps[rec.step - 1].source) if self._sg and self._steps else "?"
            self._event(f"motion {self._motion} failed: {where} from state {{{state}}}: {rec.reason} ({stats})",
                        "WARN")

    def _kept(self, call):
        """``call`` made by the sink at once and kept there: a ``T.kept`` call that stands for its value."""
        self._keys += 1
        self.out.op("keep", self._keys, call)
        return T.kept(self._keys)

    def _occupancy(self, q_start, fixed, held=None, allowed=frozenset(), self_collision=True):
        """The C-space image of a motion, as a call: made by the sink, on the writer's core (see cspace.py)."""
        return T.occupancy(ArmShape.of(self.scene.arm), self.grid.size, np.asarray(q_start, dtype=float),
                           [(label, BoxShape.of(box)) for label, box in fixed], held, allowed, self_collision)

    def _cspace_view(self, occ, trees, raw, path, start, goals) -> dict:
        """One motion's C-space as arrays: the image, tree segments with their tree, path pieces, start and goals."""
        g = self.grid.size
        cont = tuple(lim is None for lim in self.scene.arm.limits[:2])
        segs = [to_pixels(tree_segments(t, cont), g) for t in trees]
        pieces, ids = [], []
        for p, cls in ((raw, 5), (path, 6)):  # class ids of the annotation context: colour and name
            if p is not None and len(p) > 1:  # as segments: one array converts 30 times faster than polylines
                s = to_pixels(tree_segments(np.stack((p[:-1], p[1:]), axis=1), cont), g)
                pieces.append(s)
                ids.append(np.full(len(s), cls, dtype=np.uint16))
        ends = to_pixels(np.concatenate((np.asarray(start)[None, :2], np.asarray(goals)[:, :2])), g)
        return {"image": occ,
                "trees": np.concatenate(segs) if segs else np.zeros((0, 2, 2)),
                "tree_ids": np.concatenate([np.full(len(x), i + 1, dtype=np.uint16) for i, x in enumerate(segs)])
                if segs else np.zeros(0, dtype=np.uint16),
                "paths": np.concatenate(pieces) if pieces else np.zeros((0, 2, 2)),
                "path_ids": np.concatenate(ids) if ids else np.zeros(0, dtype=np.uint16), "ends": ends,
                "end_ids": np.array([3] + [4] * (len(ends) - 1), dtype=np.uint16)}

    def _log_view(self, v: dict) -> None:
        """Four log calls of two components each per motion: every component converted costs ~0.1 ms."""
        self._log("/cspace/occupancy", R.Image.from_fields(buffer=v["image"]))  # its format is static
        self._log("/cspace/trees", R.LineStrips2D.from_fields(strips=v["trees"], class_ids=v["tree_ids"]))
        self._log("/cspace/paths", R.LineStrips2D.from_fields(strips=v["paths"], class_ids=v["path_ids"]))
        self._log("/cspace/ends", R.Points2D.from_fields(positions=v["ends"], class_ids=v["end_ids"]))

    def _flush_views(self, at: dict[int, tuple[int, int]]) -> None:
        """The buffered views of every motion planned, in one row each; ``at`` gives a view's (frame, step).

        A view of a motion in the trajectory is on the ``frame`` and ``step``
        timelines at that motion's first frame, in the same row as on
        ``motion``; the others at frame 0, sent first so that the
        trajectory's first motion wins there.
        """
        if not self._views:
            return
        rows = sorted(self._views, key=lambda r: (id(r[2]) in at, at.get(id(r[2]), (0, 0))))
        frame = [at.get(id(v), (0, 0))[0] for _, _, v in rows]
        step = [at.get(id(v), (0, 0))[1] for _, _, v in rows]
        self._send_views([R.TimeColumn("motion", sequence=[r[0] for r in rows]),
                          R.TimeColumn("attempt", sequence=[r[1] for r in rows]),
                          R.TimeColumn("frame", sequence=frame), R.TimeColumn("step", sequence=step)],
                         [v for _, _, v in rows])
        self._views = []

    def _flush_batches(self) -> None:
        """Per-motion C-space views, statistics and the quiet (DEBUG) events, in one column each."""
        self._flush_views({})
        if self._stats:
            rows = np.array(self._stats)
            for j, name in enumerate(("nodes", "checks", "ms", "length"), 2):
                r = rows[~np.isnan(rows[:, j])]
                if len(r):
                    zeros = np.zeros(len(r), dtype=int)
                    self._columns(f"/stats/{name}", indexes=[R.TimeColumn("motion", sequence=r[:, 0].astype(int)),
                                                               R.TimeColumn("attempt", sequence=r[:, 1].astype(int)),
                                                               R.TimeColumn("frame", sequence=zeros),
                                                               R.TimeColumn("step", sequence=zeros)],
                                    columns=R.Scalars.columns(scalars=r[:, j]))
            self._stats = []
        if self._quiet:
            motion, attempt, text = zip(*self._quiet)
            n = len(text)
            self._columns("/log", indexes=[R.TimeColumn("motion", sequence=motion),
                                             R.TimeColumn("attempt", sequence=attempt),
                                             R.TimeColumn("frame", sequence=[0] * n),
                                             R.TimeColumn("step", sequence=[0] * n)],
                            columns=R.TextLog.columns(text=list(text), level=["DEBUG"] * n))
            self._quiet = []

    # --- the end ----------------------------------------------------------------------------

    @_committed
    def finished(self, ref) -> None:
        s = self._status = ref.status.value
        if ref:
            self._event(f"solved: task plan {len(ref.attempts)} (cost {ref.solution.cost}) refined into "
                        f"{len(ref.motions)} motions; {ref.planned} planned, {ref.cached} answered from the cache, "
                        f"{ref.seconds:.3f} s")
            self._trajectory([m.to_json(with_time=False) for m in ref.motions], ref.solution.steps)
        else:
            level = "WARN" if s == "interrupted" else "ERROR"
            self._event(_status_text(s, ref.reason), level)
        self._flush_batches()

    @_committed
    def replay(self, sg, steps, cost, motions, source) -> None:
        from tamp.refine.records import Attempt

        self.graph(sg)
        self.plan_found(Attempt(1, [s.label for s in steps], cost), steps)
        self._event(f"replay of {source}: checked valid; {len(motions)} motions, not planned again")
        self._trajectory(motions, steps)

    def _trajectory(self, motions: list[dict], steps) -> None:
        """Every configuration of the trajectory as one workspace frame, with the task step beside it.

        Sent as columns: one row per frame for the arm, the held object and
        the configuration in the C-space; one row per motion (at its first
        frame) for the resting objects and the motion's C-space.
        """
        sc = self.scene
        arm = sc.arm
        scenes = motion_scenes(sc, motions)
        if not scenes:
            self._step_frames(steps, scenes)
            return
        g = self.grid.size
        widths = np.asarray(arm.widths) / 2.0
        counts = np.array([len(ms.path) for ms in scenes])
        first = np.concatenate(([0], np.cumsum(counts)[:-1]))
        qs = np.concatenate([ms.path for ms in scenes])
        pts = joint_points(arm, qs)  # (F, N + 1, 2)
        links = np.stack((pts[:, :-1], pts[:, 1:]), axis=2).reshape(-1, 2, 2)
        held = [held_corners(arm, ms.path, ms.held[1], ms.held[2]) for ms in scenes if ms.held is not None]
        held_n = np.concatenate([np.full(len(ms.path), int(ms.held is not None)) for ms in scenes])
        buffered = {id(v) for _, _, v in self._views}
        at: dict[int, tuple[int, int]] = {}  # buffered views of trajectory motions -> (frame, step)
        extra, extra_at = [], []  # views sent here: logged live already, answered twice from the cache, replays
        for ms, f in zip(scenes, first.tolist()):
            view = self._cspace.get(motion_key(ms.role, ms.path))
            if view is None:  # a replay: no trees, the world from the solution's own edits
                view = self._cspace_view(self._occupancy(ms.path[0], ms.fixed(), ms.held, ms.allowed), (), None,
                                         ms.path, ms.path[0], ms.path[-1:])
            if id(view) in buffered and id(view) not in at:
                at[id(view)] = (f, ms.step)
            else:
                extra.append(view)
                extra_at.append((f, ms.step))
        frames = R.TimeColumn("frame", sequence=np.arange(len(qs)))
        step_of = np.repeat([ms.step for ms in scenes], counts)
        per_frame = [frames, R.TimeColumn("step", sequence=step_of)]
        per_motion = [R.TimeColumn("frame", sequence=first),
                      R.TimeColumn("step", sequence=[ms.step for ms in scenes])]
        self._flush_views(at)
        if extra:
            self._send_views([R.TimeColumn("frame", sequence=[f for f, _ in extra_at]),
                              R.TimeColumn("step", sequence=[s for _, s in extra_at])], extra)
        send = self._send
        send("/workspace/arm", per_frame, R.LineStrips2D.columns(strips=links, radii=np.tile(widths, len(qs))),
             [arm.dof] * len(qs))
        send("/workspace/held", per_frame, R.LineStrips2D.columns(
            strips=np.concatenate(held) if held else np.zeros((0, 5, 2))), held_n)
        send("/cspace/current", per_frame, R.Points2D.columns(positions=to_pixels(qs[:, :2], g)), [1] * len(qs))
        names = [sorted(ms.resting) for ms in scenes]
        send("/workspace/objects", per_motion, R.LineStrips2D.columns(
            strips=np.array([box_strip(ms.resting[n]) for ms, ns in zip(scenes, names) for n in ns]).reshape(-1, 5, 2),
            labels=[n for ns in names for n in ns]), [len(ns) for ns in names])
        self._step_frames(steps, scenes)

    def _send_views(self, indexes: list, views) -> None:
        """C-space views as columns: one row per view on each of the four entities."""
        send = self._send
        self._columns("/cspace/occupancy", indexes=indexes,
                        columns=R.Image.columns(buffer=T.stack([v["image"] for v in views])))
        send("/cspace/trees", indexes, R.LineStrips2D.columns(
            strips=np.concatenate([v["trees"] for v in views]),
            class_ids=np.concatenate([v["tree_ids"] for v in views])), [len(v["trees"]) for v in views])
        send("/cspace/paths", indexes, R.LineStrips2D.columns(
            strips=np.concatenate([v["paths"] for v in views]),
            class_ids=np.concatenate([v["path_ids"] for v in views])), [len(v["paths"]) for v in views])
        send("/cspace/ends", indexes, R.Points2D.columns(
            positions=np.concatenate([v["ends"] for v in views]),
            class_ids=np.concatenate([v["end_ids"] for v in views])), [len(v["ends"]) for v in views])

    def _send(self, entity: str, indexes: list, columns, lengths) -> None:
        self._columns(entity, indexes, columns, lengths)

    def _step_frames(self, steps, scenes) -> None:
        """The symbolic state after each step, at the step's first frame (a step without motions: where it falls)."""
        first: dict[int, int] = {}
        f = 0
        for ms in scenes:
            first.setdefault(ms.step, f)
            f += len(ms.path)
        frames, nxt = [0] * (len(steps) + 1), f
        for i in range(len(steps), 0, -1):
            nxt = first.get(i, nxt)
            frames[i] = nxt
        if self._sg is not None:
            self._state_docs(steps, frames)

    @_committed
    def outcome(self, status: str, text: str) -> None:
        """The command's final status, as the log's last event, unless ``finished`` logged that status last."""
        if status == self._status:
            return
        self._flush_batches()
        self._status = status
        self._event(_status_text(status, text), "WARN" if status == "interrupted" else "ERROR")

    def close(self) -> None:
        try:
            self._flush_batches()
        finally:
            why = self.out.close()
        if why:  # the plan and its check stand: a lost recording is a warning, not a failed run
            file = self.path
            self.path = None  # not written: not to be advertised
            if self.reserved is not None:
                from tamp.record import release

                release(self.reserved)
            log.warning("the recording could not be %s: %s (%s)", "written" if file else "sent", why,
                        "start a viewer first with 'rerun', or use --rerun save=FILE.rrd" if file is None
                        else "free some space or choose another --rerun save=FILE.rrd, or use --rerun off")
        elif self.path is not None:  # the command's "Recording: PATH" line says where; -vv says it was finished
            log.debug("wrote the recording to %s", self.path)
