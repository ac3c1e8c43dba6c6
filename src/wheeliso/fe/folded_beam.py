"""Parametric folded-beam platform (Zhou & Li 2012, section 3.2, Figs. 3-4, Table 1).

The platform has ``n_beams`` identical folded strips, equally spaced about the vertical
axis through A (default 4, orthogonal, beam 0 along +x), each made of three horizontal and
two vertical segments, from a rigid upper plate (centre A, the origin, z up) to clamps on
the base. The paper does not fully fix the fold layout (see ``docs/fe.md``); the candidate
readings are named layouts in :data:`LAYOUTS`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError, check_positive
from wheeliso.fe.material import STEEL, Material
from wheeliso.fe.mesh import FrameMesh
from wheeliso.fe.section import RectangularSection

if TYPE_CHECKING:
    from wheeliso.fe.fold import GeneralPlatform
    from wheeliso.fe.isolator import Isolator

FloatArray = NDArray[np.float64]

__all__ = ["FoldedBeamPlatform", "Layout", "LAYOUTS"]


@dataclass(frozen=True)
class Layout:
    """One reading of the fold geometry.

    Attributes
    ----------
    plate_radius : str
        Name of the length that is the rigid plate's radius (``"lh4"`` or ``"lh1"``).
    path : tuple of (str, str)
        The five segments from the plate edge to the clamp: (length name, direction), the
        direction one of ``"out"`` (radial), ``"down"``, ``"up"``, ``"tangential"``
        (counter-clockwise seen from +z).
    width : str
        ``"flat"``: the strip's width is perpendicular to the fold plane (tangential) for
        radial and vertical segments and horizontal for a tangential one, so the
        thickness lies in the fold plane; ``"fold_plane"``: the strip turned 90 degrees,
        width in the fold plane.
    description : str
        One line for reports.
    """

    plate_radius: str
    path: tuple[tuple[str, str], ...]
    width: str
    description: str


_RADIAL_PATH = (("lh1", "out"), ("lv1", "down"), ("lh2", "out"), ("lv2", "up"), ("lh3", "out"))

#: Named layouts. ``"paper"`` is the reading of the digest (section 4) that reproduces
#: the printed Ks and hAS; the others are alternative readings, kept for comparison.
LAYOUTS: dict[str, Layout] = {
    "paper": Layout(
        "lh4", _RADIAL_PATH, "flat",
        "plate radius lh4; out lh1, down lv1, out lh2, up lv2, out lh3; width tangential",
    ),
    "plate_lh1": Layout(
        "lh1",
        (("lh4", "out"), ("lv1", "down"), ("lh2", "out"), ("lv2", "up"), ("lh3", "out")),
        "flat",
        "plate radius lh1; out lh4, down lv1, out lh2, up lv2, out lh3; width tangential",
    ),
    "last_tangential": Layout(
        "lh4",
        (("lh1", "out"), ("lv1", "down"), ("lh2", "out"), ("lv2", "up"), ("lh3", "tangential")),
        "flat",
        "as 'paper' but the last segment lh3 runs tangentially (pinwheel)",
    ),
    "strip_turned": Layout(
        "lh4", _RADIAL_PATH, "fold_plane",
        "as 'paper' but the strip turned 90 degrees: width in the fold plane",
    ),
}

_DIRECTIONS = ("out", "down", "up", "tangential")


@dataclass(frozen=True)
class FoldedBeamPlatform:
    """Folded-beam isolation platform; immutable, builders return new objects.

    SI units; the defaults are Zhou & Li (2012) Table 1.

    Parameters
    ----------
    n_beams : int
        Number of folded beams, equally spaced about z (default 4, orthogonal).
    lh1, lv1, lh2, lv2, lh3, lh4 : float
        Segment lengths [m] (horizontal lh*, vertical lv*); which one is the plate radius
        depends on ``layout``.
    width, thickness : float
        Strip width ``b`` and thickness (depth) ``tb`` [m]; ``thickness <= width``.
    material : Material
        Beam material (default :data:`wheeliso.fe.material.STEEL`).
    layout : str
        Key of :data:`LAYOUTS` (default ``"paper"``).
    elements_per_segment : int
        Beam elements per segment (default 4).
    width_orientation : str or None
        Override of the layout's width rule: ``"flat"`` or ``"fold_plane"`` (see
        :class:`Layout`); ``None`` keeps the layout's own.
    shear_deformation : bool
        Timoshenko correction of the element stiffness with ``kappa = 5/6`` (default
        ``False``: Euler-Bernoulli, as the paper, section 4.1).
    """

    n_beams: int = 4
    lh1: float = 0.020
    lv1: float = 0.050
    lh2: float = 0.030
    lv2: float = 0.050
    lh3: float = 0.020
    lh4: float = 0.025
    width: float = 0.010
    thickness: float = 0.0015
    material: Material = STEEL
    layout: str = "paper"
    elements_per_segment: int = 4
    width_orientation: str | None = None
    shear_deformation: bool = False

    #: Its row of :data:`wheeliso.io.designfile.isolators.ISOLATORS`.
    kind: ClassVar[str] = "folded_beam"

    def __post_init__(self) -> None:
        for name in ("lh1", "lv1", "lh2", "lv2", "lh3", "lh4", "width", "thickness"):
            object.__setattr__(self, name, check_positive(f"{name} [m]", getattr(self, name)))
        for name, lo in (("n_beams", 1), ("elements_per_segment", 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < lo:
                raise InputError(f"{name} must be an integer >= {lo}, got {v!r}")
            object.__setattr__(self, name, int(v))
        if self.layout not in LAYOUTS:
            raise InputError(
                f"layout must be one of {sorted(LAYOUTS)}, got {self.layout!r}"
            )
        if self.width_orientation not in (None, "flat", "fold_plane"):
            raise InputError(
                "width_orientation must be None, 'flat' or 'fold_plane', got "
                f"{self.width_orientation!r}"
            )
        if self.thickness > self.width:
            raise InputError(
                f"thickness [m] must be <= width ({self.width:g}) for a strip, got "
                f"{self.thickness:g}; turn the strip with layout='strip_turned' instead"
            )
        if not isinstance(self.material, Material):
            raise InputError(f"material must be a Material, got {type(self.material).__name__}")
        self._check_clearance()

    # ------------------------------------------------------------------ builders
    def with_lengths(self, **lengths: float) -> FoldedBeamPlatform:
        """A copy with some of ``lh1, lv1, lh2, lv2, lh3, lh4`` replaced [m]."""
        allowed = {"lh1", "lv1", "lh2", "lv2", "lh3", "lh4"}
        unknown = set(lengths) - allowed
        if unknown:
            raise InputError(f"unknown length(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
        return replace(self, **lengths)  # type: ignore[arg-type]  # all lengths are float

    def with_beam_thickness(self, thickness: float) -> FoldedBeamPlatform:
        """A copy with strip thickness ``tb`` [m]."""
        return replace(self, thickness=thickness)

    def with_beam_width(self, width: float) -> FoldedBeamPlatform:
        """A copy with strip width ``b`` [m]."""
        return replace(self, width=width)

    def with_layout(self, layout: str) -> FoldedBeamPlatform:
        """A copy with another named layout (a key of :data:`LAYOUTS`)."""
        return replace(self, layout=layout)

    def with_width_orientation(self, orientation: str | None) -> FoldedBeamPlatform:
        """A copy with the strip's width ``"flat"``, ``"fold_plane"`` or as the layout."""
        return replace(self, width_orientation=orientation)

    def with_material(self, material: Material) -> FoldedBeamPlatform:
        """A copy with another beam material."""
        return replace(self, material=material)

    def with_elements_per_segment(self, n: int) -> FoldedBeamPlatform:
        """A copy with another mesh density."""
        return replace(self, elements_per_segment=n)

    def with_n_beams(self, n: int) -> FoldedBeamPlatform:
        """A copy with ``n`` equally spaced folded beams."""
        return replace(self, n_beams=n)

    # ------------------------------------------------------------------ geometry
    @property
    def section(self) -> RectangularSection:
        """The strip's cross-section."""
        return RectangularSection(self.width, self.thickness)

    @property
    def width_rule(self) -> str:
        """``"flat"`` or ``"fold_plane"``: the override, else the layout's rule."""
        return self.width_orientation or LAYOUTS[self.layout].width

    @property
    def plate_radius(self) -> float:
        """Radius of the rigid upper plate [m] (depends on the layout)."""
        return float(getattr(self, LAYOUTS[self.layout].plate_radius))

    def beam_angles(self) -> FloatArray:
        """Azimuth of each folded beam [rad]: ``2 pi k / n_beams``, beam 0 along +x."""
        return 2.0 * np.pi * np.arange(self.n_beams) / self.n_beams

    def corner_points(self) -> FloatArray:
        """Segment end points, shape ``(n_beams, 6, 3)`` [m]: plate edge, ..., clamp."""
        lay = LAYOUTS[self.layout]
        out = np.empty((self.n_beams, 6, 3))
        for k, th in enumerate(self.beam_angles()):
            er = np.array([np.cos(th), np.sin(th), 0.0])
            et = np.array([-np.sin(th), np.cos(th), 0.0])
            ez = np.array([0.0, 0.0, 1.0])
            dirs = {"out": er, "down": -ez, "up": ez, "tangential": et}
            p = self.plate_radius * er
            out[k, 0] = p
            for s, (name, d) in enumerate(lay.path):
                p = p + float(getattr(self, name)) * dirs[d]
                out[k, s + 1] = p
        return out

    def _check_clearance(self) -> None:
        """Raise if two segments that do not share an end come closer than the strip.

        Same beam: closer than the thickness; different beams: closer than the width
        (strips stand side by side across their width).
        """
        pts = self.corner_points()
        segs = [(k, s, pts[k, s], pts[k, s + 1]) for k in range(self.n_beams) for s in range(5)]
        for i, (k1, s1, a1, b1) in enumerate(segs):
            for k2, s2, a2, b2 in segs[i + 1:]:
                if k1 == k2 and abs(s1 - s2) <= 1:
                    continue
                gap = _segment_distance(a1, b1, a2, b2)
                clearance = self.thickness if k1 == k2 else self.width
                if gap < clearance:
                    raise InputError(
                        f"geometry: segment {s1 + 1} of beam {k1} and segment {s2 + 1} of beam "
                        f"{k2} come within {gap * 1e3:.3g} mm (< {clearance * 1e3:.3g} mm); the "
                        f"folds intersect for layout={self.layout!r}, n_beams={self.n_beams}; "
                        "change the lengths, the layout or the number of beams"
                    )

    # ------------------------------------------------------------------ the isolator seam
    @classmethod
    def of(cls, isolator: Isolator, what: str) -> FoldedBeamPlatform:
        """``isolator`` as the template, for ``what`` needs it (a paper's studies vary
        its layouts and lengths); an :class:`InputError` for any other isolator."""
        if not isinstance(isolator, cls):
            raise InputError(f"{what} needs the folded-beam template platform, got a "
                             f"{isolator.describe()} ({isolator.kind!r})")
        return isolator

    @property
    def label(self) -> str:
        """The layout's name (:class:`~wheeliso.fe.isolator.Isolator`)."""
        return self.layout

    @property
    def interface_radius(self) -> float:
        """The rigid plate's radius [m]."""
        return self.plate_radius

    @property
    def mesh_density(self) -> int:
        """Elements per segment."""
        return self.elements_per_segment

    def describe(self) -> str:
        """``"folded-beam platform"``."""
        return "folded-beam platform"

    def lowest_z(self) -> float:
        """Height of the lowest segment end above A [m]."""
        return float(self.corner_points()[..., 2].min())

    def strips(self) -> FoldedBeamPlatform:
        """Itself: five segments per beam, 2 and 4 vertical."""
        return self

    def segment_counts(self) -> tuple[int, ...]:
        """Five segments on every beam."""
        return (5,) * self.n_beams

    def check_laminable(self, beam: int, segment: int) -> None:
        """Raise unless ``segment`` is one of the five (every segment can carry layers)."""
        if int(segment) not in range(1, 6):
            raise InputError(f"segment {segment} does not exist; allowed: 1..5 (2, 4 are "
                             "vertical)")

    def materials(self) -> tuple[Material, ...]:
        """The one strip material."""
        return (self.material,)

    def unsupported(self, feature: str) -> None:
        """The template serves every feature."""
        return None

    # ------------------------------------------------------------------ mesh
    def mesh(self, *, master_height: float = 0.0) -> FrameMesh:
        """Frame mesh with node numbering in the style of Zhou & Li (2012) Fig. 3.

        Node index 0 (label 1) is the rigid master on the axis at ``z = master_height``
        (``0`` = A; ``h_AF`` = the wheel CoM). The beam nodes follow station by station:
        index ``1 + s n_beams + k`` for station ``s`` (0 = plate edge) of beam ``k``, so
        with one element per segment and four beams the labels match the paper (plate
        nodes 2-5, base nodes 22-25). Plate-edge nodes are rigid slaves of the master;
        the last station is clamped.

        ``tags``: ``"beam"`` and ``"segment"`` (1..5, segments 2 and 4 are vertical) of
        each element.
        """
        return self.general.mesh(master_height=master_height)

    @cached_property
    def general(self) -> GeneralPlatform:
        """This template as a :class:`~wheeliso.fe.fold.GeneralPlatform` (a named preset
        of the general description: :func:`wheeliso.fe.fold_presets.general_from_template`);
        :meth:`mesh` meshes it."""
        from wheeliso.fe.fold_presets import general_from_template

        return general_from_template(self)


def _segment_distance(p1: FloatArray, q1: FloatArray, p2: FloatArray, q2: FloatArray) -> float:
    """Minimum distance between segments [p1, q1] and [p2, q2] (Ericson 2005, 5.1.9)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = float(d1 @ d1), float(d2 @ d2), float(d2 @ r)
    c, b = float(d1 @ r), float(d1 @ d2)
    denom = a * e - b * b
    s = min(max((b * f - c * e) / denom, 0.0), 1.0) if denom > 1e-20 * a * e else 0.0
    t = (b * s + f) / e
    if t < 0.0:
        t, s = 0.0, min(max(-c / a, 0.0), 1.0)
    elif t > 1.0:
        t, s = 1.0, min(max((b - c) / a, 0.0), 1.0)
    return float(np.linalg.norm(p1 + d1 * s - (p2 + d2 * t)))


def segment_distances(p1: FloatArray, q1: FloatArray, p2: FloatArray, q2: FloatArray
                      ) -> FloatArray:
    """:func:`_segment_distance` of every row of the (N, 3) end points at once: the same
    steps (Ericson 2005, 5.1.9) on arrays, for the clearance checks of many segments."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = (np.einsum("ij,ij->i", x, y) for x, y in ((d1, d1), (d2, d2), (d2, r)))
    c, b = np.einsum("ij,ij->i", d1, r), np.einsum("ij,ij->i", d1, d2)
    denom = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(denom > 1e-20 * a * e, np.clip((b * f - c * e) / denom, 0.0, 1.0), 0.0)
        t = (b * s + f) / e
        s = np.where(t < 0.0, np.clip(-c / a, 0.0, 1.0),
                     np.where(t > 1.0, np.clip((b - c) / a, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    return np.asarray(np.linalg.norm(p1 + d1 * s[:, None] - (p2 + d2 * t[:, None]), axis=1))
