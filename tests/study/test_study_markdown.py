"""``study.md`` shows the base design's name and the two files' paths as written: never
read as Markdown or raw HTML (the rule of summary.md, :mod:`wheeliso.user_text`).

Source of every expected value: markdown-it-py in CommonMark mode with raw HTML on, an
implementation independent of :mod:`wheeliso.user_text`: the text it shows must hold the
name and the paths, and it must make no element of theirs.
"""

from __future__ import annotations

import html
import re

import pandas as pd
from markdown_it import MarkdownIt

from wheeliso.study.seam import POINT_COLUMN, StudyOutcome
from wheeliso.study.study_report import StudyContext, study_markdown

MD = MarkdownIt("commonmark", {"html": True}).enable(["table", "strikethrough"])
HOSTILE = "A<B> & C <img src=x onerror=alert(1)> *e* [l](javascript:1) `c` \\*"


def test_the_design_name_and_the_paths_reach_study_md_as_written() -> None:
    context = StudyContext(study_path=f"/s/{HOSTILE}.toml", study_sha256="0" * 64,
                           design_path=f"/d/{HOSTILE}.toml", design_name=f"design {HOSTILE}",
                           kind="grid", seed=1, seed_given=True, executor="serial",
                           evaluated=0, served=0, elapsed_s=0.0)
    outcome = StudyOutcome("grid", pd.DataFrame({POINT_COLUMN: []}))
    out = MD.render(study_markdown(outcome, [], context, ["study.md"]))
    text = html.unescape(re.sub(r"<[^>]*>", "", out))
    made = [m for m in ("<img", "<b>", "<em>", "<a ", "<code>c</code>") if m in out]
    assert not made, (made, out)
    assert f"Study (grid): design {HOSTILE}\n" in text
    assert f"study file: /s/{HOSTILE}.toml (SHA-256" in text
    assert f"base design: /d/{HOSTILE}.toml\n" in text
