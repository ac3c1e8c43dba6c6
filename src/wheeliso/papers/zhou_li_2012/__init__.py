"""Zhou & Li (2012): the paper's printed numbers, designs, studies and comparison.

Zhou, W.-Y., Li, D.-X., "Design and analysis of an intelligent vibration isolation
platform for reaction/momentum wheel assemblies", J. Sound Vib. 331 (2012) 2984-3005.

- :mod:`.printed`: every number the paper prints, each with where it stands;
- :mod:`.designs`: the paper's designs (:func:`zhou_li_2012`, :func:`zhou_li_2012_platform`,
  :func:`zhou_li_2012_two_body`: the MWA with its Table 2 wheel modes);
- :mod:`.studies`: the paper's studies (0.98 inertia ratio, fold layouts, mesh), typed;
- :mod:`.presets`: the paper's wheel as design-file presets (MWA, RWA);
- :mod:`.comparison`: :func:`compare` sets the printed values beside an analysis.
"""

from wheeliso.papers.zhou_li_2012.comparison import (
    TITLE,
    compare,
    comparison,
    control_comparison,
    platform_comparison,
)
from wheeliso.papers.zhou_li_2012.designs import (
    REFERENCE,
    paper_bearing,
    paper_wheel,
    zhou_li_2012,
    zhou_li_2012_platform,
    zhou_li_2012_two_body,
)
from wheeliso.papers.zhou_li_2012.presets import WHEEL_PRESETS
from wheeliso.papers.zhou_li_2012.printed import *  # noqa: F403 (the printed values)
from wheeliso.papers.zhou_li_2012.printed import __all__ as _printed
from wheeliso.papers.zhou_li_2012.studies import (
    LayoutRow,
    MeshRow,
    Table2Study,
    ZhouLi2012Studies,
    layout_study,
    mesh_study,
    ratio_098_critical_speeds,
    run_studies,
    table2_study,
    verdict_wheels,
)

__all__ = [
    "REFERENCE", "TITLE", "WHEEL_PRESETS", "LayoutRow", "MeshRow", "ZhouLi2012Studies",
    "compare", "comparison", "paper_bearing", "control_comparison", "layout_study",
    "mesh_study", "paper_wheel",
    "platform_comparison", "ratio_098_critical_speeds", "run_studies", "zhou_li_2012",
    "zhou_li_2012_platform", "zhou_li_2012_two_body", "Table2Study", "table2_study",
    "verdict_wheels", *_printed,
]
