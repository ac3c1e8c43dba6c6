"""The size rule of issue 24 (section 8): no source file over 400 lines, no function over 80.

Files of one concept stay readable in one sitting; a function that needs more than a
screenful is two functions. The limits are counted as ``wc -l`` counts lines (a file) and
from the ``def`` line to the function's last line, docstring included (a function).
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src" / "wheeliso"
MAX_FILE_LINES = 400
MAX_FUNCTION_LINES = 80

#: Files and functions allowed over the limit, each with its reason (none today). An
#: entry that is within the limit again (or gone) fails the test below, so the lists
#: cannot rot: remove it.
ALLOWED_LONG_FILES: set[str] = set()
ALLOWED_LONG_FUNCTIONS: set[str] = set()


def _sources() -> list[Path]:
    return sorted(SRC.rglob("*.py"))


def _name(path: Path) -> str:
    return path.relative_to(SRC).as_posix()


def _file_lines(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


def _function_lines(source: str, file: str) -> dict[str, int]:
    """``file:qualified.name`` -> lines, for every function and method in ``source``."""
    found: dict[str, int] = {}

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                qual = f"{prefix}{child.name}"
                if not isinstance(child, ast.ClassDef):
                    assert child.end_lineno is not None
                    found[f"{file}:{qual}"] = child.end_lineno - child.lineno + 1
                visit(child, qual + ".")
            else:
                visit(child, prefix)

    visit(ast.parse(source), "")
    return found


def _all_functions() -> dict[str, int]:
    out: dict[str, int] = {}
    for p in _sources():
        out.update(_function_lines(p.read_text(encoding="utf-8"), _name(p)))
    return out


def test_the_function_counter_counts_def_to_last_line_and_names_methods():
    source = ("class A:\n    def m(self):\n        x = 1\n\n        return x\n"
              "def g():\n    def inner():\n        pass\n    return inner\n")
    assert _function_lines(source, "f.py") == {"f.py:A.m": 4, "f.py:g": 4,
                                               "f.py:g.inner": 2}


def test_no_source_file_is_over_400_lines():
    over = [f"{_name(p)} ({n} lines)" for p in _sources()
            if (n := _file_lines(p)) > MAX_FILE_LINES and _name(p) not in ALLOWED_LONG_FILES]
    assert not over, f"over {MAX_FILE_LINES} lines, split by concept: {', '.join(over)}"


def test_no_function_is_over_80_lines():
    over = [f"{k} ({n} lines)" for k, n in sorted(_all_functions().items())
            if n > MAX_FUNCTION_LINES and k not in ALLOWED_LONG_FUNCTIONS]
    assert not over, f"over {MAX_FUNCTION_LINES} lines, split it: {', '.join(over)}"


def test_the_allow_lists_name_only_what_is_still_over():
    """An allowed file or function that is gone, or within the limit again, must leave
    the list (so the list only ever shrinks)."""
    lines = {_name(p): _file_lines(p) for p in _sources()}
    stale = [f"{f} ({lines[f]} lines)" if f in lines else f"{f} (no such file)"
             for f in sorted(ALLOWED_LONG_FILES) if lines.get(f, 0) <= MAX_FILE_LINES]
    functions = _all_functions()
    stale += [f"{k} ({functions[k]} lines)" if k in functions else f"{k} (no such function)"
              for k in sorted(ALLOWED_LONG_FUNCTIONS)
              if functions.get(k, 0) <= MAX_FUNCTION_LINES]
    assert not stale, ("listed as allowed but now within the limit -> remove it from the "
                       f"list in tests/unit/test_sizes.py: {', '.join(stale)}")
