"""tamp: task-and-motion planning from declarative YAML puzzles."""

__version__ = "0.1.0"
