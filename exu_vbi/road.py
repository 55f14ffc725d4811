"""Road unevenness u(x) under the wheels (Eq. 3), on the approach, the bridge and the run-off.

A road profile gives the elevation r(x) in m (up positive) and its slope dr/dx; the tyre sees
r(x) plus the bridge deflection, and its velocity includes the convective term e*dr/dx.
The default is the paper's smooth road (§6).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .params import check_number


class RoadProfile(Protocol):
    """Elevation and slope of the road surface at positions x (m), arrays of any shape."""

    def elevation(self, x: np.ndarray) -> np.ndarray:
        """Elevation in m, up positive."""
        ...

    def slope(self, x: np.ndarray) -> np.ndarray:
        """dr/dx, dimensionless."""
        ...

    def curvature(self, x: np.ndarray) -> np.ndarray:
        """d^2r/dx^2 in 1/m (what an unsprung moving mass feels)."""
        ...

    def to_dict(self) -> dict[str, object]:
        """Plain description for run.json."""
        ...


@dataclass(frozen=True, kw_only=True)
class SmoothRoad:
    """A perfectly smooth road (the paper's assumption, §6)."""

    def elevation(self, x: np.ndarray) -> np.ndarray:
        """Zero elevation."""
        return np.zeros_like(np.asarray(x, dtype=float))

    def slope(self, x: np.ndarray) -> np.ndarray:
        """Zero slope."""
        return np.zeros_like(np.asarray(x, dtype=float))

    def curvature(self, x: np.ndarray) -> np.ndarray:
        """Zero curvature."""
        return np.zeros_like(np.asarray(x, dtype=float))

    def to_dict(self) -> dict[str, object]:
        """Describe the profile."""
        return {"type": "smooth"}


@dataclass(frozen=True, kw_only=True)
class HarmonicRoad:
    """r(x) = amplitude * sin(2 pi (x - start)/wavelength) for start <= x <= end, else 0."""

    amplitude: float  # m
    wavelength: float  # m
    start: float = 0.0  # m
    end: float = float("inf")  # m

    def __post_init__(self) -> None:
        check_number("amplitude", self.amplitude, unit="m")
        check_number("wavelength", self.wavelength, minimum=0.0, unit="m")
        check_number("start", self.start, unit="m")
        if not self.end > self.start:
            raise ValueError(f"end must be > start ({self.start:g} m) (got {self.end!r})")

    def _on(self, x: np.ndarray) -> np.ndarray:
        return (x >= self.start) & (x <= self.end)

    def elevation(self, x: np.ndarray) -> np.ndarray:
        """Elevation in m."""
        x = np.asarray(x, dtype=float)
        k = 2 * np.pi / self.wavelength
        return np.where(self._on(x), self.amplitude * np.sin(k * (x - self.start)), 0.0)

    def slope(self, x: np.ndarray) -> np.ndarray:
        """Slope dr/dx."""
        x = np.asarray(x, dtype=float)
        k = 2 * np.pi / self.wavelength
        return np.where(self._on(x), self.amplitude * k * np.cos(k * (x - self.start)), 0.0)

    def curvature(self, x: np.ndarray) -> np.ndarray:
        """Curvature d^2r/dx^2."""
        return -(2 * np.pi / self.wavelength) ** 2 * self.elevation(x)

    def to_dict(self) -> dict[str, object]:
        """Describe the profile."""
        return {"type": "harmonic", "amplitude": self.amplitude, "wavelength": self.wavelength,
                "start": self.start, "end": self.end}


@dataclass(frozen=True, kw_only=True)
class TabulatedRoad:
    """A measured or generated profile: elevations at stations x, linear in between, 0 outside."""

    x: tuple[float, ...] = field(default=())  # m, increasing stations
    z: tuple[float, ...] = field(default=())  # m, elevations

    def __post_init__(self) -> None:
        x = np.asarray(self.x, dtype=float)
        z = np.asarray(self.z, dtype=float)
        if x.ndim != 1 or len(x) < 2 or x.shape != z.shape:
            raise ValueError("road profile needs at least two stations x with one elevation z "
                             f"each (got {len(x)} stations and {len(z)} elevations)")
        if not np.all(np.isfinite(x)) or not np.all(np.isfinite(z)):
            raise ValueError("road profile stations and elevations must be finite numbers")
        if np.any(np.diff(x) <= 0):
            raise ValueError("road profile stations x must be strictly increasing")
        object.__setattr__(self, "x", tuple(float(v) for v in x))
        object.__setattr__(self, "z", tuple(float(v) for v in z))

    def elevation(self, x: np.ndarray) -> np.ndarray:
        """Elevation in m."""
        return np.interp(np.asarray(x, dtype=float), self.x, self.z, left=0.0, right=0.0)

    def slope(self, x: np.ndarray) -> np.ndarray:
        """Slope of the linear segment under x (0 outside the table)."""
        xa = np.asarray(x, dtype=float)
        xs, zs = np.asarray(self.x), np.asarray(self.z)
        seg = np.clip(np.searchsorted(xs, xa, side="right") - 1, 0, len(xs) - 2)
        s = (zs[seg + 1] - zs[seg]) / (xs[seg + 1] - xs[seg])
        return np.where((xa >= xs[0]) & (xa <= xs[-1]), s, 0.0)

    def curvature(self, x: np.ndarray) -> np.ndarray:
        """Zero between stations (the kinks at the stations are not resolved)."""
        return np.zeros_like(np.asarray(x, dtype=float))

    def to_dict(self) -> dict[str, object]:
        """Describe the profile."""
        return {"type": "tabulated", "x": list(self.x), "z": list(self.z)}


def road_from_dict(d: dict[str, object] | None) -> RoadProfile:
    """Rebuild a road profile from its :meth:`to_dict` form."""
    if not d or d.get("type") == "smooth":
        return SmoothRoad()
    kind = d.get("type")
    args = {k: v for k, v in d.items() if k != "type"}
    if kind == "harmonic":
        return HarmonicRoad(**args)  # type: ignore[arg-type]
    if kind == "tabulated":
        return TabulatedRoad(x=tuple(args["x"]), z=tuple(args["z"]))  # type: ignore[arg-type]
    raise ValueError(f"road type must be one of 'smooth', 'harmonic', 'tabulated' (got {kind!r})")
