"""Benchmark: the wall time of every long example in README.md (issue 23, section 3).

Run: ``PYTHONPATH=src python benchmarks/bench_examples.py [--only TEXT ...]``.
Each example runs as the README writes it, one at a time, in a fresh process, with the
current directory a fresh temporary folder holding a copy of ``examples/``:

- every ``wheeliso analyze`` and ``wheeliso study`` command of a ``bash`` or ``sh``
  block whose design is the built-in one or a file under ``examples/`` (not a command
  for a cluster the machine does not have, ``--scheduler``), run as
  ``python -m wheeliso ...``;
- every ```python block marked ``<!-- test: slow -->`` (the long snippets), run as a
  script (``MPLBACKEND=Agg``).

``OPENBLAS_NUM_THREADS`` and ``OMP_NUM_THREADS`` are removed from the environment, so
BLAS threads as it does for a user who sets nothing. The wall times go to
``benchmarks/example_times.json`` with the machine, the date and this command; ``--only``
re-measures the examples whose key contains one of the given texts and keeps the others.
``--repeat N`` runs each example N times in a row and keeps the smallest wall time
(``wall_s``; every run in ``runs_s``): on a shared machine the load only adds time.
The file is written after each example, so an interrupted run keeps what it measured.
``tests/unit/test_readme_run_times.py`` checks that every such example states its time
in the README, in the form ``about N s on 2 cores`` (or ``min``), within a factor of 2 of
this file. Not part of the test suite.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from perf_record import as_a_user  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
TIMES = ROOT / "benchmarks" / "example_times.json"
COMMAND = "PYTHONPATH=src nice python benchmarks/bench_examples.py --repeat 2"

#: a stated run time: "about 40 s on 2 cores", "about 15 min on 2 cores"
STATED = re.compile(r"about (\d+(?:\.\d+)?) (s|min) on 2 cores")
_FENCE = re.compile(r"^ *(`{3,})\s*([^\s`]*)")


@dataclass(frozen=True)
class Example:
    """One README example: its key in the times file, what runs, the stated time [s]
    (None if the README states none) and the README line it is on."""

    key: str
    kind: str  # "cli" | "python"
    text: str  # the command's arguments after "wheeliso", or the python code
    stated_s: float | None
    line: int


def stated_seconds(text: str) -> float | None:
    """The run time ``text`` states, in seconds, or None."""
    m = STATED.search(text)
    if m is None:
        return None
    return float(m.group(1)) * (60.0 if m.group(2) == "min" else 1.0)


def _cli(line: str, number: int) -> Example | None:
    """The example a shell line runs, or None if it runs none this benchmark times."""
    code, _, comment = line.partition("#")
    for part in code.split("&&"):
        words = part.split()
        if words[:1] != ["wheeliso"] or words[1:2] not in (["analyze"], ["study"]):
            continue
        if "--scheduler" in words:
            return None  # needs a Dask cluster
        files = [w for w in words[2:] if w.endswith(".toml")]
        if any(not f.startswith("examples/") for f in files):
            return None  # the user's own file, written by an earlier command
        return Example(" ".join(words), "cli", " ".join(words[1:]),
                       stated_seconds(comment), number)
    return None


def readme_examples(readme: Path = README) -> list[Example]:
    """The README's long examples, in page order."""
    lines = readme.read_text(encoding="utf-8").splitlines()
    examples: list[Example] = []
    heading = ""
    per_heading: dict[str, int] = {}
    i = 0
    while i < len(lines):
        if lines[i].startswith("#"):
            heading = lines[i].lstrip("#").strip()
        m = _FENCE.match(lines[i])
        if m is None:
            i += 1
            continue
        fence, lang = m.groups()
        j = i + 1
        while j < len(lines) and not re.fullmatch(rf" *`{{{len(fence)},}}\s*", lines[j]):
            j += 1
        body = lines[i + 1:j]
        if lang in ("bash", "sh"):
            for k, line in enumerate(body):
                if (ex := _cli(line, i + 2 + k)) is not None:
                    examples.append(ex)
        elif lang == "python" and i > 0 and lines[i - 1].strip() == "<!-- test: slow -->":
            n = per_heading[heading] = per_heading.get(heading, 0) + 1
            code = "\n".join(body) + "\n"
            examples.append(Example(f"python: {heading} #{n}", "python", code,
                                    stated_seconds(body[0]) if body else None, i + 1))
        i = j + 1
    return examples


def _machine() -> str:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{os.cpu_count()} cores, {cpu}, {platform.system()} {platform.release()}, " \
           f"Python {platform.python_version()}"


def measure(example: Example) -> tuple[float, int]:
    """Wall time [s] and exit status of one example, run as the README writes it."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    env["PYTHONPATH"] = str(ROOT / "src")
    env["MPLBACKEND"] = "Agg"
    env = as_a_user(env)
    with tempfile.TemporaryDirectory(prefix="bench-examples-") as tmp:
        shutil.copytree(ROOT / "examples", Path(tmp) / "examples")
        if example.kind == "cli":
            args = [sys.executable, "-m", "wheeliso", *example.text.split()]
        else:
            (Path(tmp) / "example.py").write_text(example.text, encoding="utf-8")
            args = [sys.executable, "example.py"]
        start = time.perf_counter()
        done = subprocess.run(args, cwd=tmp, env=env, stdin=subprocess.DEVNULL,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        wall = time.perf_counter() - start
    if done.returncode != 0:
        tail = done.stderr.strip().splitlines()[-1:] or [""]
        print(f"  exit {done.returncode}: {tail[0]}", file=sys.stderr)
    return wall, done.returncode


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", nargs="+", metavar="TEXT",
                        help="re-measure only the examples whose key contains a TEXT")
    parser.add_argument("--repeat", type=int, default=1, metavar="N",
                        help="runs per example; the smallest wall time is kept")
    parser.add_argument("--note", default="",
                        help="a note on the conditions (e.g. a shared, loaded machine)")
    args = parser.parse_args(argv)
    data = json.loads(TIMES.read_text(encoding="utf-8")) if TIMES.exists() else {}
    examples = readme_examples()
    keys = {ex.key for ex in examples}
    times = {k: v for k, v in data.get("examples", {}).items() if k in keys} \
        if args.only else {}
    data.update(machine=_machine(), command=COMMAND, examples=times)
    if args.note:
        data["note"] = args.note
    for ex in examples:
        if args.only and not any(t in ex.key for t in args.only):
            continue
        print(f"{ex.key} ...", flush=True)
        runs = [measure(ex) for _ in range(max(1, args.repeat))]
        walls = [round(w, 1) for w, _ in runs]
        status = max((s for _, s in runs), key=abs)
        now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
        times[ex.key] = {"wall_s": min(walls), "runs_s": walls, "exit_status": status,
                         "measured": now}
        data["date"] = now
        TIMES.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        print(f"  {min(walls):.1f} s wall, runs {walls} (README line {ex.line})", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
