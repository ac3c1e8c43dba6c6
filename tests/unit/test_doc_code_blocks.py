"""Every ```python block of README.md and docs/**/*.md runs, as written, and prints what
the text shows (issue 23).

Conventions (the markdown source is the test's input; these rules are all it reads):

- **Blocks.** A fenced block whose info string is exactly ``python`` is run, each block
  on its own, in a fresh namespace, as one test named ``<file>:<line of its fence>``
  (a fence indented in a list item counts; its indentation is removed from the code).
  Any other fence that names a Python dialect (``py``, ``python3``, ``pycon``, ...) fails
  the collection test, so no example escapes the suite by its spelling.
- **Directives** are HTML comments (invisible on the rendered page, visible in the
  source) on the lines directly above a block's fence, one per line, with no blank line
  between them and the fence:

  - ``<!-- group: NAME -->``: the blocks of one file carrying the same NAME run in order
    in one shared namespace, as one test named after the first block and NAME. A block
    without a group never sees another block's names.
  - ``<!-- test: replace "OLD" with "NEW" -->``: the test runs the block with OLD replaced
    by NEW (a smaller mesh or a shorter record for a long example, so the page says what
    the test changes). OLD must occur in the block exactly once, else the test fails.
  - ``<!-- test: slow -->``: the block takes more than about 10 s; its test is marked
    ``slow`` (deselected by default, run with ``--full``).

- **Output.** A ```text block that follows a python block with only blank lines between
  them is the block's printed output: standard output must equal it line by line (each
  line's trailing spaces ignored). The printed numbers are rounded by the example's own
  format, so no tolerance is applied; a block whose numbers carry more digits than the
  method's accuracy must round them in the example rather than in the test.
- **Folders.** Each block runs with the current directory set to a fresh temporary
  folder holding a copy of ``examples/``, so ``examples/...`` paths resolve as they do
  from the repository root and anything a block writes lands in the temporary folder,
  never in the repository (the test also fails if a visible entry appears at the
  repository's top level). Figures are drawn with the Agg backend and closed afterwards.
"""

from __future__ import annotations

import contextlib
import io
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
PAGES = [p for p in PAGES if "_build" not in p.relative_to(ROOT).parts]

_FENCE = re.compile(r"^( *)(`{3,}|~{3,})\s*([^\s`]*)")
_DIRECTIVE = re.compile(r"^<!--\s*(group|test):\s*(.*?)\s*-->$")
_REPLACE = re.compile(r'^replace\s+"(.*)"\s+with\s+"(.*)"$')


@dataclass
class Block:
    """One fenced block of a page: its language, first line (the fence's, 1-based), code
    and the directives above it."""

    page: Path
    line: int
    lang: str
    code: str
    end: int  # line of the closing fence
    group: str | None = None
    replacements: list[tuple[str, str]] = field(default_factory=list)
    slow: bool = False
    output: str | None = None

    @property
    def name(self) -> str:
        page = self.page.relative_to(ROOT) if self.page.is_relative_to(ROOT) else self.page
        return f"{page.as_posix()}:{self.line}"


def _directives(lines: list[str], fence: int, block: Block) -> None:
    """Read the HTML-comment directives on the non-blank lines directly above ``fence``
    (0-based index), into ``block``."""
    i = fence - 1
    while i >= 0 and lines[i].strip().startswith("<!--"):
        m = _DIRECTIVE.match(lines[i].strip())
        if m is None:
            i -= 1
            continue
        kind, arg = m.groups()
        if kind == "group":
            block.group = arg
        elif arg == "slow":
            block.slow = True
        elif (r := _REPLACE.match(arg)) is not None:
            block.replacements.append((r.group(1), r.group(2)))
        else:
            raise ValueError(f"{block.name}: unknown test directive {arg!r}")
        i -= 1


def parse(page: Path) -> list[Block]:
    """The fenced blocks of a Markdown page, in order, with their directives and, for a
    python block, the text block printed after it."""
    lines = page.read_text(encoding="utf-8").splitlines()
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if m is None:
            i += 1
            continue
        indent, fence, lang = m.groups()  # a fence in a list item is indented: so is its code
        j = i + 1
        while j < len(lines) and not re.fullmatch(rf" *{fence[0]}{{{len(fence)},}}\s*",
                                                  lines[j]):
            j += 1
        code = "\n".join(ln.removeprefix(indent) for ln in lines[i + 1:j]) + "\n"
        block = Block(page, i + 1, lang, code, j + 1)
        if lang == "python":
            _directives(lines, i, block)
        blocks.append(block)
        i = j + 1
    for prev, nxt in zip(blocks, blocks[1:], strict=False):
        between = lines[prev.end:nxt.line - 1]
        if prev.lang == "python" and nxt.lang == "text" and all(not s.strip() for s in between):
            prev.output = nxt.code
    return blocks


def runs(page: Path) -> list[tuple[str, list[Block]]]:
    """The page's python blocks as runs, each with its test id: a block on its own, or
    the blocks of one group in order (the run sits where its first block is)."""
    by_key: dict[str, list[Block]] = {}
    for block in parse(page):
        if block.lang == "python":
            key = block.group if block.group is not None else f"#{block.line}"
            by_key.setdefault(key, []).append(block)
    return [(group[0].name + ("" if key.startswith("#") else f"[{key}]"), group)
            for key, group in by_key.items()]


CASES = [pytest.param(group, id=ident,
                      marks=[pytest.mark.slow] if any(b.slow for b in group) else [])
         for page in PAGES for ident, group in runs(page)]


def test_every_python_example_is_collected():
    """Every block that looks like Python is spelt ``python`` (so it is run here), and the
    pages hold the examples this test is meant to run."""
    odd = [b.name for p in PAGES for b in parse(p)
           if b.lang != "python" and re.fullmatch(r"(?i)py\w*|ipython\w*", b.lang)]
    assert odd == []
    assert sum(len(c.values[0]) for c in CASES) >= 8


def test_the_conventions_read_groups_replacements_and_output(tmp_path):
    """The rules above, on a page written for this test."""
    page = tmp_path / "page.md"
    page.write_text("\n".join([
        "<!-- group: g -->", "```python", "x = 1", "```", "",
        "```python", "print(2)", "```", "", "```text", "2", "```", "",
        "<!-- test: slow -->", '<!-- test: replace "x + 1" with "x + 2" -->',
        "<!-- group: g -->", "````python", "print(x + 1)", "````", "```text", "3", "```",
        "", "text between", "```python", "pass", "```", "", "prose", "```text", "no", "```",
        "", "- a list item:", "", "  ```python", "  if True:", "      pass", "  ```",
    ]) + "\n", encoding="utf-8")
    (one, g), (two, alone), (three, last), (_, listed) = runs(page)
    assert [b.line for b in g] == [2, 17] and one.endswith("page.md:2[g]")
    assert g[1].slow and g[1].replacements == [("x + 1", "x + 2")] and g[1].output == "3\n"
    assert two.endswith("page.md:6") and alone[0].output == "2\n" and not alone[0].slow
    assert last[0].output is None  # prose between the blocks: not its output
    assert listed[0].code == "if True:\n    pass\n"


def _source(block: Block) -> str:
    code = block.code
    for old, new in block.replacements:
        assert code.count(old) == 1, f"{block.name}: {old!r} occurs {code.count(old)} times"
        code = code.replace(old, new)
    return code


def _visible(folder: Path) -> set[str]:
    """The folder's entries but hidden ones (``.hypothesis``, ``.pytest_cache``: written
    by the test tools of other workers while a block runs)."""
    return {p.name for p in folder.iterdir() if not p.name.startswith(".")}


def _same_lines(text: str) -> list[str]:
    return [s.rstrip() for s in text.strip("\n").splitlines()]


def run(group: list[Block]) -> None:
    """Run a group's blocks in order in one namespace (a lone block: a group of one),
    each with its replacements, and check each printed output the page shows."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    namespace: dict = {"__name__": "__main__"}
    try:
        for block in group:
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                exec(compile(_source(block), block.name, "exec"), namespace)  # noqa: S102
            if block.output is not None:
                assert _same_lines(out.getvalue()) == _same_lines(block.output), block.name
    finally:
        plt.close("all")


def test_a_group_shares_its_names_and_a_wrong_output_fails(tmp_path):
    """The runner on a page written for this test: a group sees its earlier blocks' names
    and its replacements, a lone block sees none, and printed text that differs from the
    page's text block fails."""
    page = tmp_path / "page.md"
    page.write_text("\n".join([
        "<!-- group: g -->", "```python", "x = 1", "```", "",
        '<!-- test: replace "x + 1" with "x + 2" -->', "<!-- group: g -->", "```python",
        "print(x + 1)", "```", "", "```text", "3", "```", "",
        "```python", "print(x)", "```", "",
        "```python", "print(1.0)", "```", "", "```text", "1.00", "```", "",
    ]) + "\n", encoding="utf-8")
    (_, group), (_, alone), (_, wrong) = runs(page)
    run(group)
    with pytest.raises(NameError):
        run(alone)
    with pytest.raises(AssertionError):
        run(wrong)


@pytest.mark.parametrize("group", CASES)
def test_code_block_runs_and_prints_what_the_text_shows(group: list[Block], tmp_path,
                                                        monkeypatch):
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    top = _visible(ROOT)  # a block writing outside its folder would add an entry here
    run(group)
    assert _visible(ROOT) == top
