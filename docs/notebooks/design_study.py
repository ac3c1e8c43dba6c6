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
# # A design study of the strip thickness
#
# How the peak force at O and the criteria move with the thickness of the paper's folded
# beams: a batch of FE designs evaluated with `evaluate` (one lean row per design, no
# figures), gathered into a DataFrame, and the lightest-force design that meets every
# criterion picked out. `wheeliso study` does the same from a study file, on Dask
# (docs/studies.md); this notebook shows the Python side.
#
# A plain-text notebook (jupytext percent format), run as written by the test suite
# (tests/unit/test_notebooks.py) in about a minute on 2 cores.

# %%
from dataclasses import replace

import numpy as np
import pandas as pd

from wheeliso import zhou_li_2012_platform
from wheeliso.study.evaluate import evaluate

paper = zhou_li_2012_platform()
# The paper's wheel has its own rocking mode (Table 2): its forward whirl crosses 1x at
# 4956 rpm, inside the working range, whatever the platform, so every design of this batch
# fails that criterion with the wheel's own modes. The platform is what the study varies:
# the verdict counts the rigid-wheel models (`criteria.apply_to`), as the study examples
# do; the per-model columns below still show both.
base = replace(paper, criteria=replace(paper.criteria, apply_to=("rigid_wheel",)))
pf = base.platform.platform
thickness_mm = np.array([1.2, 1.35, 1.5, 1.65, 1.8])
designs = [replace(base, platform=replace(base.platform,
                                           platform=pf.with_beam_thickness(t * 1e-3)))
           for t in thickness_mm]

# %% [markdown]
# ## Evaluate the batch
#
# `nominal=base` reuses the modal basis size chosen (and checked) for the paper's design
# for every design of the batch, which is what makes a study cheap.

# %%
rows = evaluate(designs, nominal=base)
table = pd.DataFrame([r.values for r in rows])
table.insert(0, "strip_thickness_mm", thickness_mm)
table["error"] = [r.error or "" for r in rows]
print(table[["strip_thickness_mm", "critical_speed_rpm", "peak_Fx_out_N", "passes_all",
             "passes_reduced_model_wheel_own_modes"]].round(4).to_string(index=False))

# %% [markdown]
# ## The best design
#
# The lowest peak force among the designs that meet every criterion.

# %%
ok = table[(table.error == "") & (table.passes_all == 1.0)]
if ok.empty:
    print("no design of the batch meets every criterion")
else:
    best = ok.loc[ok.peak_Fx_out_N.idxmin()]
    print(f"best: {best.strip_thickness_mm:g} mm, peak Fx at O {best.peak_Fx_out_N:.4f} N")

# %% [markdown]
# ## A figure

# %%
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(5, 3.2))
ax.plot(table.strip_thickness_mm, table.peak_Fx_out_N, "o-")
ax.set_xlabel("strip thickness [mm]")
ax.set_ylabel("peak force Fx at O [N]")
fig.tight_layout()
fig.savefig("thickness_study.png", dpi=80)
print("wrote thickness_study.png")
