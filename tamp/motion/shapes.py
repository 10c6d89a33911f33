"""Plain shapes and poses of the scene: boxes, and which part touches what."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tamp.errors import InputError
from tamp.motion.arm import MAX_EXTENT, wrap_angles
from tamp.motion.finite import MAX_ANGLE, describe, require_finite, require_scalar

__all__ = ["Box", "Contact", "compose", "relative", "require_box"]


def require_box(where: str, name: str, box: object) -> None:
    """InputError unless box is a Box (``name``: how the message calls it, e.g. "obstacle 'wall'")."""
    if not isinstance(box, Box):
        raise InputError(f"{where}: {name} must be a Box, got {describe(box)}", "Box(center=(x, y), size=(w, h))")


@dataclass(frozen=True)
class Box:
    """A rectangle: center (x, y), size (width, height), rotation angle (rad)."""

    center: tuple[float, float]
    size: tuple[float, float]
    angle: float = 0.0

    def __post_init__(self) -> None:
        require_finite("Box", center=self.center, size=self.size, angle=self.angle)
        require_scalar("Box", angle=self.angle)
        for name, value in (("center", self.center), ("size", self.size)):
            if np.shape(value) != (2,):
                raise InputError(f"Box: {name} must be 2 numbers, got {describe(value)}",
                                 "Box(center=(x, y), size=(w, h))")
        center = tuple(float(v) for v in self.center)
        size = tuple(float(v) for v in self.size)
        if min(size) <= 0:
            raise InputError(f"box size must be positive, got {list(size)}")
        if not max(map(abs, center + size)) <= MAX_EXTENT:  # an overflow in the checkers' corners past it
            raise InputError(f"Box: center and size must be within +-{MAX_EXTENT:g}, got center {list(center)}, "
                             f"size {list(size)}", "use units in which the arm is a few units long")
        if not abs(float(self.angle)) <= MAX_ANGLE:
            raise InputError(f"Box: angle must be within +-{MAX_ANGLE:g} rad, got {float(self.angle):.4g}",
                             "the same box 2 pi round: wrap it into [-pi, pi)")
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "angle", float(self.angle))

    @classmethod
    def square(cls, side: float, center: tuple[float, float] = (0.0, 0.0), angle: float = 0.0) -> "Box":
        return cls(center, (side, side), angle)


@dataclass(frozen=True)
class Contact:
    """Which moving part (``"link 1"``, ``"held 'goat'"``) touches what."""

    part: str
    other: str

    def __str__(self) -> str:
        return f"{self.part} hits {self.other}"


def compose(frame: tuple[float, float, float], local: tuple[float, float, float]) -> tuple[float, float, float]:
    """The pose ``local`` (given in ``frame``) in the world."""
    x, y, th = frame
    lx, ly, lth = local
    c, s = math.cos(th), math.sin(th)
    return x + c * lx - s * ly, y + s * lx + c * ly, th + lth


def relative(frame: tuple[float, float, float], pose: tuple[float, float, float]) -> tuple[float, float, float]:
    """The world pose ``pose`` seen from ``frame``."""
    x, y, th = frame
    px, py, pth = pose
    c, s = math.cos(th), math.sin(th)
    dx, dy = px - x, py - y
    return c * dx + s * dy, -s * dx + c * dy, float(wrap_angles(pth - th))
