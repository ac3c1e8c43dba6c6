# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # The paper's platform, end to end
#
# The MWA of Zhou & Li (2012) on its folded-beam platform: the FE model of the platform,
# its modes, the Campbell diagram and the critical speeds, the force transmitted to the
# spacecraft at O, the verdict of the design criteria, and the results as data.
#
# A plain-text notebook (jupytext percent format): open it in Jupyter with jupytext, or
# run it as a script. The test suite runs it as written (tests/unit/test_notebooks.py),
# in a temporary folder, in about half a minute on 2 cores.

# %%
import numpy as np

from wheeliso import AnalysisSettings, analyze_design, to_rpm, zhou_li_2012_platform
from wheeliso.pipeline import DesignAnalysis

design = zhou_li_2012_platform()
print(design.name)

# %% [markdown]
# ## The analysis
#
# `analyze_design` builds the FE model of the platform, reduces it to a modal basis
# checked against the full model (by its frequencies and by the responses at O), and runs
# the Campbell diagram, the critical speeds and the imbalance responses on it.

# %%
a = analyze_design(design, AnalysisSettings(n_speeds=301))
print(a)

# %% [markdown]
# ## Modes and critical speeds
#
# The lowest natural frequencies at rest, and the critical speeds (where a whirl branch
# crosses an excitation order) with the disturbances that excite them.

# %%
print("at rest [Hz]:", np.round(np.sort(a.at_rest.frequencies_hz)[:6], 2))
for c in a.critical[:4]:
    print(f"{to_rpm(c.speed):8.1f} rpm  order {c.order:g}  {c.mode_type}")

# %% [markdown]
# ## The force at the spacecraft interface
#
# Peak amplitude of the force Fx at O over the working speed range, per imbalance case,
# and the isolator's transmissibility (the same load on a rigid mount as reference).

# %%
lo, hi = a.speed_range
for name, r in a.responses.items():
    inside = (np.abs(r.speeds) >= lo) & (np.abs(r.speeds) <= hi)
    print(f"{name:9s} peak Fx at O in the working range: "
          f"{r.amplitude('Fx_out')[inside].max():.4f} N")
t = a.transmissibility("static", "Fx_out")
print(f"transmissibility at the top speed: {t[-1]:.3g}")

# %% [markdown]
# ## The verdict
#
# Every criterion the run evaluated, on every model (the FE platform, and the reduced
# model from its equivalent support beside it).

# %%
print("passes every criterion:", a.verdict.passes)
for f in a.verdict.failures:
    print(f"  fails {f.criterion.key} on the {f.model}")

# %% [markdown]
# ## The results as data
#
# A DataFrame with units in the column names, and a netCDF file that loads back exactly.

# %%
df = a.to_dataframe()
print(df.columns[:6].tolist())
a.save("paper_platform.nc")
b = DesignAnalysis.load("paper_platform.nc")
same = np.array_equal(b.responses["static"].amplitude("Fx_out"),
                      a.responses["static"].amplitude("Fx_out"))
print("loads back bit for bit:", same)

# %% [markdown]
# ## A figure

# %%
import matplotlib  # noqa: E402

matplotlib.use("Agg")
fig = a.campbell.plot().figure
fig.savefig("campbell.png", dpi=80)
print("wrote campbell.png")
