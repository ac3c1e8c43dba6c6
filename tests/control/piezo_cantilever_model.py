"""Shared builders for the control tests: a piezo-laminated cantilever on the spine."""

from __future__ import annotations

import numpy as np

from wheeliso.control.piezo.beam import PiezoBeamElement
from wheeliso.control.piezo.loops import FeedbackLoops, loop_from_element
from wheeliso.control.piezo.materials import ZHOU_LI_2012
from wheeliso.control.piezo.section import intelligent_section
from wheeliso.models.system import SecondOrderSystem


def piezo_cantilever(
    n_el: int = 4, length: float = 0.05, Rf: float = 1.0e4
) -> tuple[SecondOrderSystem, FeedbackLoops]:
    """Clamped-free vertical beam of the paper's section (Zhou & Li 2012 Table 1, steel
    density 7850 assumed) with one sensor/actuator pair per element; tip force input."""
    sec = intelligent_section(
        width=0.010, host_thickness=0.0015, host_modulus=2.1e11, host_density=7850.0,
        sensor_thickness=0.00025, actuator_thickness=0.00025, material=ZHOU_LI_2012,
    )
    el = PiezoBeamElement(sec, length / n_el)
    N = 2 * n_el + 2
    K, M = np.zeros((N, N)), np.zeros((N, N))
    for e in range(n_el):
        sl = slice(2 * e, 2 * e + 4)
        K[sl, sl] += el.stiffness(electrodes="open")
        M[sl, sl] += el.mass()
    free = np.arange(2, N)  # clamp w0, theta0
    n = free.size
    dofs = [f"n{i // 2}_{'w' if i % 2 == 0 else 'theta'}" for i in free]
    B = np.zeros((n, 1))
    B[n - 2, 0] = 1.0
    Cd = np.zeros((1, n))
    Cd[0, n - 2] = 1.0
    sys = SecondOrderSystem.build(
        M=M[np.ix_(free, free)], K=K[np.ix_(free, free)], dofs=dofs, B=B, inputs=["F_tip"],
        Cd=Cd, outputs=["w_tip"], name="piezo cantilever",
    )
    loops = None
    for e in range(n_el):
        Lmap = np.zeros((4, N))
        Lmap[np.arange(4), 2 * e + np.arange(4)] = 1.0
        pair = loop_from_element(el, Lmap[:, free], Rf=Rf, name=f"e{e}")
        loops = pair if loops is None else loops + pair
    assert loops is not None
    return sys, loops
