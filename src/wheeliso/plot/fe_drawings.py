"""3-D drawings of the finite element platform: the undeformed frame and its mode shapes.

Both functions draw from the mesh data a FE system (``system.fe.mesh``) or a
:class:`~wheeliso.fe.modes.NodalModes` carries: nodes, elements and the node sets (the
wheel CoM node 1, the rigid plate nodes linked to it, the clamped base nodes); nothing is
recomputed here, so full models, modal reductions and mode sets are drawn alike.

Coordinates are drawn in mm; A is the origin (the plate centre) and O lies ``h_AO``
below it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.modal import mode_type_name
from wheeliso.errors import InputError, check_positive
from wheeliso.fe.modes import NodalModes
from wheeliso.models.fe_data import FEData, MeshData

if TYPE_CHECKING:
    from wheeliso.models.system import SecondOrderSystem

__all__ = ["plot_platform", "plot_mode_shapes"]

FloatArray = NDArray[np.float64]

MM = 1e3  # drawing unit: mm per m
#: Colour, legend label per element class.
BEAM_STYLE = {"horizontal": ("tab:blue", "horizontal beam"),
              "vertical": ("tab:orange", "vertical beam")}
LINK_COLOUR = "dimgray"
WHEEL_COLOUR = "black"
CLAMP_COLOUR = "tab:red"
DEFORMED_COLOUR = "tab:red"
UNDEFORMED_COLOUR = "0.62"
#: matplotlib's default 3-D view azimuth [deg], kept unless a beam lies along the line of
#: sight (:meth:`_Frame.view_azimuth`).
VIEW_AZIMUTH_DEG = -60.0
#: Largest drawn displacement of a mode, as a fraction of the platform size.
MODE_SCALE_FRACTION = 0.15


@dataclass(frozen=True, eq=False)
class _Frame:
    """What is drawn: geometry [m] and the node sets of the mesh."""

    nodes: FloatArray  # (nn, 3)
    elements: NDArray[np.int64]  # (ne, 2)
    master: int
    slaves: tuple[int, ...]
    clamped: tuple[int, ...]
    h_AO: float | None

    def vertical(self) -> NDArray[np.bool_]:
        """Per element: ``True`` if its axis is closer to z than to the horizontal plane."""
        d = self.nodes[self.elements[:, 1]] - self.nodes[self.elements[:, 0]]
        return np.asarray(np.abs(d[:, 2]) > np.hypot(d[:, 0], d[:, 1]))

    def wheel_radius(self) -> float:
        """Radius of the drawn wheel outline [m]: the plate radius (slaves' distance to z)."""
        if not self.slaves:
            return 0.0
        return float(np.max(np.hypot(*self.nodes[list(self.slaves), :2].T)))

    def size(self) -> float:
        """Largest extent of the node cloud [m] (the platform size)."""
        return float(np.max(np.ptp(self.nodes, axis=0)))

    def view_azimuth(self) -> float:
        """Azimuth of the 3-D view [deg]: matplotlib's -60 unless a beam (the direction
        of a clamp seen from the axis) lies within 20 deg of the line of sight, which
        would draw that beam on top of itself; then the candidate within 45 deg of -60
        that keeps every beam farthest from the line of sight."""
        xy = self.nodes[list(self.clamped), :2] if self.clamped else np.zeros((0, 2))
        xy = xy[np.hypot(xy[:, 0], xy[:, 1]) > 1e-9 * max(self.size(), 1e-300)]
        if xy.shape[0] == 0:
            return VIEW_AZIMUTH_DEG
        angles = np.arctan2(xy[:, 1], xy[:, 0])

        def clearance(azim_deg: float) -> float:
            return float(np.min(np.abs(np.sin(np.radians(azim_deg) - angles))))

        if clearance(VIEW_AZIMUTH_DEG) >= np.sin(np.radians(20.0)):
            return VIEW_AZIMUTH_DEG
        candidates = VIEW_AZIMUTH_DEG + np.arange(-45.0, 45.1, 5.0)
        order = np.argsort(np.abs(candidates - VIEW_AZIMUTH_DEG), kind="stable")
        return float(max(candidates[order], key=clearance))


def _frame(mesh: MeshData, h_AO: float | None) -> _Frame:
    """What to draw, read off the mesh data and its node sets."""
    return _Frame(mesh.nodes, mesh.elements, mesh.wheel_node, mesh.plate_nodes,
                  mesh.clamp_nodes, h_AO)


def _frame_of(obj: Any, h_AO: float | None) -> _Frame:
    if isinstance(obj, NodalModes):
        return _frame(obj.mesh, h_AO)
    fe = getattr(obj, "fe", None)
    if not isinstance(fe, FEData):
        raise InputError(
            "expected a finite element SecondOrderSystem (with fe data) or a NodalModes, "
            f"got {type(obj).__name__}"
        )
    return _frame(fe.mesh, h_AO if h_AO is not None else fe.h_AO)


def _new_3d_axes(ax: Any, figsize: tuple[float, float]) -> Any:
    """``ax`` if it is a 3-D axes, else a fresh one on a new figure (no pyplot state)."""
    if ax is not None:
        if getattr(ax, "name", None) != "3d":
            raise InputError("ax must be a 3-D axes (add_subplot(projection='3d'))")
        return ax
    from wheeliso.plot.style import fixed_figure

    fig = fixed_figure(figsize, left=0.1, right=0.1, bottom=0.1, top=0.4)
    return fig.add_subplot(projection="3d")


def _circle(centre: FloatArray, radius: float, n: int = 73) -> FloatArray:
    """Points (n, 3) of a horizontal circle plus one spoke to +x, so spin shows."""
    t = np.linspace(0.0, 2 * np.pi, n)
    ring = centre + radius * np.column_stack([np.cos(t), np.sin(t), np.zeros_like(t)])
    return np.vstack([ring, centre[None, :]])  # ring ends at +x, then back to the centre


def _displaced(frame: _Frame, u: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Deformed nodes and wheel outline for nodal displacements ``u`` (nn, 6), scaled."""
    nodes = frame.nodes + u[:, :3]
    m = frame.master
    ring = _circle(frame.nodes[m], frame.wheel_radius())
    ring = ring + u[m, :3] + np.cross(u[m, 3:], ring - frame.nodes[m])  # rigid wheel
    return nodes, ring


def _segments3d(ax: Any, segments: Sequence[FloatArray], *, gid: str, label: str | None,
                **style: Any) -> Any:
    """One ``Line3DCollection`` of polylines ``segments`` (each (k, 3) [mm]) on ``ax``:
    thousands of elements cost one artist, not one line each."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    lines = Line3DCollection(list(segments), label=label, **style)
    lines.set_gid(gid)
    ax.add_collection3d(lines)
    return lines


def _chains(elements: NDArray[np.int64], keys: NDArray[Any]) -> list[NDArray[np.int64]]:
    """Node paths of runs of consecutive elements, in element order: a run goes on while
    an element starts at the node where the previous one ends and has the same key."""
    if elements.shape[0] == 0:
        return []
    breaks = (elements[1:, 0] != elements[:-1, 1]) | (keys[1:] != keys[:-1])
    bounds = np.r_[0, np.flatnonzero(breaks) + 1, elements.shape[0]]
    return [np.r_[elements[a:b, 0], elements[b - 1, 1]]
            for a, b in zip(bounds[:-1], bounds[1:], strict=True)]


def _draw_frame(ax: Any, frame: _Frame, nodes: FloatArray, ring: FloatArray, *,
                colours: Sequence[str] | None, linewidth: float, legend: bool,
                gid_prefix: str = "") -> None:
    """Beams, rigid links and wheel outline of one configuration (``nodes`` [m]).

    The beams are one :class:`~mpl_toolkits.mplot3d.art3d.Line3DCollection` per colour,
    each run of consecutive elements one polyline (in element order); the rigid links one
    collection of segments; the wheel outline one line.
    """
    P = nodes * MM
    vertical = frame.vertical()
    kinds = np.where(vertical, "vertical", "horizontal")
    beam_colours = ([BEAM_STYLE[str(k)][0] for k in kinds] if colours is None
                    else list(colours))
    colour_of = np.asarray(beam_colours, dtype=object)
    chains = _chains(frame.elements, colour_of)
    first = np.r_[0, np.cumsum([c.size - 1 for c in chains])[:-1]]  # first element of each
    for colour in dict.fromkeys(beam_colours):  # each colour once, in element order
        mine = [c for c, e in zip(chains, first, strict=True) if colour_of[e] == colour]
        kind = str(kinds[np.argmax(colour_of == colour)])
        _segments3d(ax, [P[c] for c in mine], gid=gid_prefix + "beam",
                    label=BEAM_STYLE[kind][1] if legend else None, colors=colour,
                    linewidths=linewidth, capstyle="round", joinstyle="round")
    if frame.slaves:
        ends = [np.array([P[frame.master], P[s]]) for s in frame.slaves]
        _segments3d(ax, ends, gid=gid_prefix + "link",
                    label="rigid link" if legend else None,
                    colors=LINK_COLOUR if colours is None else colours[0], linestyles="--",
                    linewidths=0.9 * linewidth)
    if ring.size:
        (line,) = ax.plot(*(ring * MM).T, color=WHEEL_COLOUR if colours is None
                          else colours[0], linewidth=0.8 * linewidth, alpha=0.7,
                          label="wheel outline" if legend else None)
        line.set_gid(gid_prefix + "wheel")


def _set_box(ax: Any, points: FloatArray, *, zoom: float = 1.0) -> None:
    """Limits around ``points`` [mm] with a small margin, and equal aspect."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    span = float(np.max(hi - lo))
    pad = 0.04 * span
    extent = np.maximum(hi - lo, 0.05 * span) + 2 * pad  # never a zero-thickness axis
    mid = 0.5 * (lo + hi)
    ax.set_xlim(mid[0] - extent[0] / 2, mid[0] + extent[0] / 2)
    ax.set_ylim(mid[1] - extent[1] / 2, mid[1] + extent[1] / 2)
    ax.set_zlim(mid[2] - extent[2] / 2, mid[2] + extent[2] / 2)
    ax.set_box_aspect(tuple(float(v) for v in extent), zoom=zoom)


def _clamps(ax: Any, frame: _Frame, *, legend: bool, size: float = 30.0) -> None:
    if frame.clamped:
        c = frame.nodes[list(frame.clamped)] * MM
        ax.scatter(*c.T, marker="s", s=size, color=CLAMP_COLOUR, depthshade=False,
                   label="clamped base node" if legend else None, zorder=5)


def plot_platform(
    system_or_modes: SecondOrderSystem | NodalModes,
    ax: Any = None,
    *,
    title: str | None = None,
    h_AO: float | None = None,
    legend: bool = True,
) -> Any:
    """Draw the undeformed folded-beam platform with the wheel in 3-D.

    Beam elements are lines coloured by direction (horizontal / vertical segments), the
    rigid links from the wheel CoM (node 1) to the plate nodes are dashed, the wheel CoM
    is a marker with a wheel outline (a circle of the plate radius at the CoM height,
    with one spoke), clamped base nodes are red squares, and the points A (plate centre,
    the origin) and O (centre of the mounting plane) are marked and labelled. Axes are
    in mm with equal aspect.

    Parameters
    ----------
    system_or_modes : SecondOrderSystem or NodalModes
        A FE system of :func:`wheeliso.fe.model.wheel_on_platform` (or its
        :func:`~wheeliso.models.modal_basis.modal_reduction`), or the result of
        :func:`wheeliso.fe.modes.nodal_mode_shapes`.
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes to draw on; a new figure is made when ``None``.
    title : str, optional
        Axes title (default: the number of nodes and elements).
    h_AO : float, optional
        Height of A above O [m]; default the system's ``fe.h_AO``. A
        :class:`NodalModes` does not carry it: without ``h_AO`` O is not drawn.
    legend : bool
        Draw a legend (default ``True``).

    Returns
    -------
    Axes3D
        The axes drawn on. The beams are one ``Line3DCollection`` per colour (horizontal,
        vertical) with gid ``"beam"``, each run of consecutive elements one polyline in
        element order; the links one collection of segments with gid ``"link"``; the
        wheel outline a line with gid ``"wheel"``.

    Raises
    ------
    InputError
        ``system_or_modes`` carries no FE geometry, ``ax`` is not 3-D, or ``h_AO <= 0``.
    """
    if h_AO is not None:
        h_AO = check_positive("h_AO [m]", h_AO)
    frame = _frame_of(system_or_modes, h_AO)
    ax = _new_3d_axes(ax, (7.0, 5.5))
    if (ax.elev, ax.azim) == (30.0, VIEW_AZIMUTH_DEG):  # an axes at matplotlib's default view
        ax.view_init(elev=30.0, azim=frame.view_azimuth())
    nodes, ring = _displaced(frame, np.zeros((frame.nodes.shape[0], 6)))
    _draw_frame(ax, frame, nodes, ring, colours=None, linewidth=2.0, legend=legend)
    drawn = [nodes * MM, ring * MM]
    ax.scatter(*(nodes[frame.master] * MM), marker="o", s=60, color=WHEEL_COLOUR,
               depthshade=False, label="wheel centre of mass" if legend else None)
    _clamps(ax, frame, legend=legend)
    points = {"A": np.zeros(3)}
    if frame.h_AO is not None:
        points["O"] = np.array([0.0, 0.0, -frame.h_AO])
    for name, p in points.items():
        q = p * MM
        ax.scatter(*q, marker="x", s=45, color="black", depthshade=False)
        ax.text(q[0], q[1], q[2], f"  {name}", fontsize=10, fontweight="bold")
        drawn.append(q[None, :])
    if "O" in points:
        ax.plot(*(np.array([points["A"], points["O"]]) * MM).T, color="black",
                linestyle=":", linewidth=0.8)
    _set_box(ax, np.vstack(drawn))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.set_title(title or f"FE platform: {frame.nodes.shape[0]} nodes, "
                 f"{frame.elements.shape[0]} beam elements")
    if legend:
        ax.legend(fontsize=8, loc="upper left")
    return ax


def mode_scale(modes: NodalModes, index: int) -> float:
    """Drawing scale [m per unit shape] of mode ``index``: its largest translation becomes
    :data:`MODE_SCALE_FRACTION` of the platform size (the node cloud's largest extent)."""
    u = np.real(modes.shapes[index, :, :3])
    peak = float(np.max(np.linalg.norm(u, axis=1)))
    size = float(np.max(np.ptp(np.asarray(modes.nodes, dtype=float), axis=0)))
    return MODE_SCALE_FRACTION * size / peak if peak > 0 else 0.0


def deformed_nodes(modes: NodalModes, index: int, scale: float) -> FloatArray:
    """Node coordinates [m] of mode ``index`` drawn at ``scale``: ``nodes + scale Re(u)``.

    For a complex (rotating) mode this is the shape at phase zero.
    """
    return np.asarray(modes.nodes, dtype=float) + scale * np.real(modes.shapes[index, :, :3])


def plot_mode_shapes(
    modes: NodalModes,
    fig: Any = None,
    *,
    n_modes: int = 7,
    scale: float | None = None,
    types: Sequence[str] | None = None,
    ncols: int = 4,
) -> Any:
    """Grid of 3-D views, one per mode: undeformed (light grey) and deformed shape.

    The deformed shape moves every node by ``scale * Re(shapes[i, :, :3])``, the wheel
    outline as the rigid body at node 1; nodes are joined by straight lines (no
    interpolation inside an element, so use a few elements per segment).

    Parameters
    ----------
    modes : NodalModes
        From :func:`wheeliso.fe.modes.nodal_mode_shapes`.
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw on; a new one is made when ``None``.
    n_modes : int
        Number of modes drawn, the lowest first; ``1 <= n_modes <= len(modes)``.
    scale : float, optional
        Displacement scale [m per unit of shape], the same for every mode; default per
        mode, so that its largest translation is 15 % of the platform size.
    types : sequence of str, optional
        One label per mode drawn, added to the titles; mode types (``"forward"``,
        ``"axial_rotation"``) are shown by their display names (:data:`MODE_TYPE_NAMES` of
        :mod:`wheeliso.analysis.modal`), other labels as given.
    ncols : int
        Columns of the grid (default 4).

    Returns
    -------
    matplotlib.figure.Figure
        One 3-D axes per mode, titled ``"mode i: f Hz"`` (2 decimals) and the type; no
        ticks nor grid lines (the shape against the grey frame at rest, in the same mm box
        as :func:`plot_platform`), the axes named x, y, z.

    Raises
    ------
    InputError
        ``modes`` is not a NodalModes, ``n_modes`` or ``ncols`` out of range, ``scale``
        not positive, or ``types`` of the wrong length.
    """
    if not isinstance(modes, NodalModes):
        raise InputError(f"modes must be a NodalModes, got {type(modes).__name__}")
    available = int(modes.shapes.shape[0])
    if isinstance(n_modes, bool) or not isinstance(n_modes, int | np.integer) or not (
            1 <= n_modes <= available):
        raise InputError(f"n_modes must be an integer in [1, {available}], got {n_modes!r}")
    if isinstance(ncols, bool) or not isinstance(ncols, int | np.integer) or ncols < 1:
        raise InputError(f"ncols must be an integer >= 1, got {ncols!r}")
    if scale is not None:
        scale = check_positive("scale [m]", scale)
    if types is not None:
        types = [str(t) for t in types]
        if len(types) != n_modes:
            raise InputError(f"types must hold {n_modes} labels, got {len(types)}")
    from matplotlib.ticker import NullLocator

    frame = _frame(modes.mesh, None)
    cols = min(int(ncols), n_modes)
    rows = -(-n_modes // cols)
    if fig is None:
        from wheeliso.plot.style import fixed_figure

        fig = fixed_figure((3.3 * cols, 3.3 * rows), left=0.3, right=0.3, bottom=0.1,
                           top=0.7, wspace=0.25, hspace=0.25)
    rest, rest_ring = _displaced(frame, np.zeros((frame.nodes.shape[0], 6)))
    azimuth = frame.view_azimuth()
    for i in range(n_modes):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        ax.view_init(elev=30.0, azim=azimuth)
        s = mode_scale(modes, i) if scale is None else scale
        u = s * np.real(modes.shapes[i])
        nodes, ring = _displaced(frame, u)
        grey = [UNDEFORMED_COLOUR] * frame.elements.shape[0]
        _draw_frame(ax, frame, rest, rest_ring, colours=grey, linewidth=1.0, legend=False,
                    gid_prefix="undeformed-")
        red = [DEFORMED_COLOUR] * frame.elements.shape[0]
        _draw_frame(ax, frame, nodes, ring, colours=red, linewidth=1.6, legend=False)
        _clamps(ax, frame, legend=False, size=12.0)
        _set_box(ax, np.vstack([rest * MM, rest_ring * MM, nodes * MM, ring * MM]), zoom=1.0)
        text = f"mode {i + 1}: {modes.frequencies_hz[i]:.2f} Hz"
        if types is not None:
            text += f"\n{mode_type_name(types[i])}"
        ax.set_title(text, fontsize=9)
        for axis, name in ((ax.xaxis, "x"), (ax.yaxis, "y"), (ax.zaxis, "z")):
            # shapes, not coordinates, matter here: no ticks, and no grid lines beside
            # the grey frame at rest (a Tick object each: most of the drawing time)
            axis.set_major_locator(NullLocator())
            axis.set_label_text(name, fontsize=8)
            axis.labelpad = -12
    return fig
