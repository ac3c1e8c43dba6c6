"""Every number Zhou & Li (2012) print, each with where in the paper it stands.

Zhou, W.-Y., Li, D.-X., "Design and analysis of an intelligent vibration isolation
platform for reaction/momentum wheel assemblies", J. Sound Vib. 331 (2012) 2984-3005.
Values as printed (their units in the names); wheeliso's inputs built from them are in
:mod:`wheeliso.papers.zhou_li_2012.designs`. Nothing outside ``wheeliso.papers`` holds
these numbers.
"""

from __future__ import annotations

__all__ = [
    "FLYWHEEL_MASS_KG", "FLYWHEEL_INERTIA_KG_M2", "BASE_MASS_KG", "BASE_INERTIA_KG_M2",
    "MWA_SPEED_RANGE_RPM", "RWA_SPEED_RANGE_RPM", "STATIC_IMBALANCE_G_CM",
    "DYNAMIC_IMBALANCE_G_CM2", "H_AF_M", "H_AO_M", "ISOLATION_LIMIT_HZ",
    "AXIAL_ROTATION_MIN_HZ", "RAYLEIGH",
    "KS_PAPER", "H_AS_PAPER_M", "TABLE3_FEM_HZ", "TABLE3_MATH_MODEL_HZ", "CRITICAL_GYRO_RPM",
    "CRITICAL_NO_GYRO_RPM", "AXIAL_TRANSLATION_HZ", "AXIAL_ROTATION_HZ", "ASYMPTOTE_RATIO",
    "RATIO_098", "RATIO_098_CRITICAL_RPM", "CRITICAL_WITH_PIEZO_RPM", "TABLE4",
    "CONTROLLABILITY_RANK", "CONTROLLABILITY_SIZE", "UNCONTROLLABLE_MODE",
    "STEADY_RATIO_BELOW", "GAIN_STUDY_FX_OUT_N", "GAIN_STUDY_KNEE", "GAIN_STUDY_VA_MAX_V",
    "TABLE4_SPEED_RPM", "TABLE4_CONTROLLABLE", "FIG11_FX_OUT_UNCONTROLLED_N",
    "FIG14_SPECTRUM_MAX_HZ",

    "TABLE3_MODE_TYPES", "MOMENT_ARM_LH_SUM_M",
    "TABLE2_ROCKING_HZ", "TABLE2_AXIAL_HZ", "TABLE2_RADIAL_HZ",
]

# --- Table 1: the wheel ---------------------------------------------------------------
#: Table 1: flywheel mass [kg] and principal inertias Ifx, Ify, Ifz [kg m^2].
FLYWHEEL_MASS_KG = 4.0
FLYWHEEL_INERTIA_KG_M2 = (0.021, 0.021, 0.040)
#: Table 1: wheel base mass [kg] and inertias Ibx, Iby, Ibz [kg m^2].
BASE_MASS_KG = 2.0
BASE_INERTIA_KG_M2 = (0.014, 0.014, 0.020)
#: Table 1: working speed range of the wheel as an MWA and as an RWA [rpm].
MWA_SPEED_RANGE_RPM = (3600.0, 6000.0)
RWA_SPEED_RANGE_RPM = (-3600.0, 3600.0)
#: Section 3.3.4: static imbalance Us [g cm] and dynamic imbalance Ud [g cm^2].
STATIC_IMBALANCE_G_CM = 1.8
DYNAMIC_IMBALANCE_G_CM2 = 3.6

# --- Table 2: the wheel's own modes ---------------------------------------------------
#: Table 2: the wheel's own natural frequencies on a rigid mount [Hz]: rocking, axial
#: translation, radial translation. The paper's models treat the wheel as rigid; wheeliso
#: reads them as undamped, at rest, base fixed, and fits a bearing to them (docs/wheel.md).
TABLE2_ROCKING_HZ = 120.0
TABLE2_AXIAL_HZ = 200.0
TABLE2_RADIAL_HZ = 80.0

#: Table 1: height of the wheel CoM above the plate centre A, of A above O [m].
H_AF_M = 0.02
H_AO_M = 0.055

# --- Section 3.1: design criteria -----------------------------------------------------
#: Section 3.1: the design's limit for the first six natural frequencies [Hz].
ISOLATION_LIMIT_HZ = 25.0
#: Section 3.1: lower limit of the axial rotation frequency [Hz] (attitude torques pass).
AXIAL_ROTATION_MIN_HZ = 8.0

# --- Section 3.3.1: the platform by the effective-stiffness method -------------------
#: Section 4.3 (also used for the FE model of section 3.3): Rayleigh aa [1/s], bb [s].
RAYLEIGH = (1e-4, 1e-4)
#: Section 3.3.1: diagonal stiffness at S, (kx, ky, kz [N/m], ka, kb, kg [N m/rad]).
KS_PAPER = (42816.0, 42816.0, 46056.0, 112.0, 112.0, 208.0)
#: Section 3.3.1: distance from A down to S [m].
H_AS_PAPER_M = 0.0223

# --- Section 3.3.2-3.3.3: the passive analysis ----------------------------------------
#: Table 3, "FEM" row [Hz], modes 1-7 (7: the local beam mode).
TABLE3_FEM_HZ = (8.72, 8.72, 9.36, 13.80, 14.39, 14.39, 330.23)
#: Table 3, "mathematical model" row [Hz] (radial values inconsistent: digest section 7).
TABLE3_MATH_MODEL_HZ = (8.74, 8.74, 9.37, 13.94, 14.49, 14.49)
#: Section 3.3.2: forward-whirl critical speed read off Fig. 6 [rpm].
CRITICAL_GYRO_RPM = 650.0
#: Section 3.3.3: critical speeds without the gyroscopic term [rpm].
CRITICAL_NO_GYRO_RPM = (449.0, 969.0)
#: Section 3.3.2: axial translation w5 and axial rotation w6 frequencies [Hz] (text).
AXIAL_TRANSLATION_HZ = 13.9
AXIAL_ROTATION_HZ = 9.3
#: Section 3.3.2: slope of the second forward branch, Ifz / (Ifx + Ibx) = 1.143.
ASYMPTOTE_RATIO = 1.143
#: Section 3.3.3: the what-if wheel's inertia ratio Ifz / (Ifx + Ibx) ...
RATIO_098 = 0.98
#: ... and its second critical speed, "about 4600 rpm" [rpm].
RATIO_098_CRITICAL_RPM = 4600.0

# --- Section 4.3: the intelligent platform --------------------------------------------
#: Section 4.3: critical speed with the piezo layers' stiffness [rpm] (650 without).
CRITICAL_WITH_PIEZO_RPM = 681.0
#: Table 4 at 681 rpm: mode -> (type, eigenvalue before control as printed (real, imag)
#: [Hz], damping ratio before, damping ratio after).
TABLE4: dict[str, tuple[str, float, float, float, float]] = {
    "w1": ("backward whirl", -0.01053, 4.73353, 0.00223, 0.09558),
    "w2": ("forward whirl", -0.03196, 11.26559, 0.00284, 0.02934),
    "w3": ("backward whirl", -0.07831, 15.40333, 0.00508, 0.01099),
    "w4": ("forward whirl", -0.09754, 21.81197, 0.00447, 0.02764),
    "w5": ("axial translation", -0.068670, 14.786481, 0.00465, 0.12093),
    "w6": ("axial rotation", -0.031682, 10.04091, 0.00316, 0.00316),
}
#: Section 4.2, Eqs. (30)-(33): rank of the controllability matrix of the first six
#: modes, its size, and the mode that is not controllable.
CONTROLLABILITY_RANK = 10
CONTROLLABILITY_SIZE = 12
UNCONTROLLABLE_MODE = "axial rotation"
#: Fig. 11 text: controlled / uncontrolled steady Fx_out amplitude "below one third".
STEADY_RATIO_BELOW = 1.0 / 3.0
#: Fig. 16 (read off the figure): steady Fx_out [N] at Gc = 0 and towards Gc = 500, the
#: gain above which it flattens, and the largest actuator voltage [V].
GAIN_STUDY_FX_OUT_N = (5.5, 1.5)
GAIN_STUDY_KNEE = 200.0
GAIN_STUDY_VA_MAX_V = 60.0

# --- Section 4.3, the control comparison made like for like ---------------------------
#: Table 4's caption: the eigenvalues are those at 681 rpm, the critical speed with the
#: layers, where the paper also evaluates Fig. 11 and Fig. 16 [rpm].
TABLE4_SPEED_RPM = 681.0
#: Table 4: the modes the velocity feedback can damp (all but the axial rotation w6,
#: whose damping ratio is the same before and after control; Eqs. 30-33).
TABLE4_CONTROLLABLE = ("w1", "w2", "w3", "w4", "w5")
#: Fig. 11 (read off the figure): steady uncontrolled Fx_out amplitude at 681 rpm [N]
#: (Fig. 16 at Gc = 0 shows the same value).
FIG11_FX_OUT_UNCONTROLLED_N = 5.5
#: Fig. 14's spectrum panel runs to this frequency [Hz].
FIG14_SPECTRUM_MAX_HZ = 100.0


#: Which figure of section 4.3 each record of the active-control study reproduces.
FIGURE_LABELS: dict[str, str] = {
    "static": "Fig. 11", "dynamic": "Fig. 12", "axial_harmonic": "Fig. 13",
    "impulse_x": "Fig. 14", "impulse_z": "Fig. 15", "gain_study": "Fig. 16",
}

# --- Mode types and geometry read from the paper (issue 8, like-for-like comparison) --
#: Table 3 / section 3.3.2: the type of each of modes 1-7 (wheeliso's mode-type names:
#: "radial" a tilt-translation pair, "torsional" the axial rotation w6, "axial" the axial
#: translation w5, "local" the seventh, a beam mode); the comparison pairs by type.
TABLE3_MODE_TYPES = ("radial", "radial", "axial_rotation", "axial_translation", "radial",
                     "radial", "local")
#: Section 3.3.1 (effective-stiffness derivation): the moment arm lh1 + lh2 + lh3 [m]
#: (conflicts with the 0.095 m clamp radius of the layout that reproduces Ks: docs/fe.md).
MOMENT_ARM_LH_SUM_M = 0.07
