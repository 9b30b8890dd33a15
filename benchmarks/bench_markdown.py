"""Markdown output of the benchmark scripts: their tables with a header line saying when, at which
commit and on what machine they were measured.

A benchmark keeps printing its console table and, given ``--markdown FILE``, also writes::

    ### <title>
    <header line: date, commit, machine, versions, command>

    | col | col | ...
    (notes)

``benchmarks/write_readme.py`` runs the benchmarks (or reads such files) and assembles
benchmarks/README.md from them. Figures never go into docstrings: they live in these files.

Used from a benchmark run as a script (``python benchmarks/bench_x.py``: the script's folder is
first on sys.path, so ``import bench_markdown`` finds this file).
"""
import datetime
import os
import platform
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def markdown_option(argv=None):
    """(FILE or None, argv without ``--markdown FILE``): for the scripts that read sys.argv by hand."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--markdown" in argv:
        k = argv.index("--markdown")
        if k + 1 >= len(argv):
            raise SystemExit("--markdown needs a file name")
        path = argv[k + 1]
        del argv[k:k + 2]
        return path, argv
    return None, argv


def _git(*args):
    try:
        return subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def _cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(module):
    try:
        return __import__(module).__version__
    except Exception:       # not installed or no __version__: say so instead of failing the benchmark
        return "n/a"


def environment():
    """What a reader needs to weigh the figures: date, commit, machine, load, thread settings, versions."""
    commit = _git("rev-parse", "--short", "HEAD") or "unknown"
    if _git("status", "--porcelain", "--untracked-files=no"):
        commit += " (with uncommitted changes)"
    try:
        nproc = len(os.sched_getaffinity(0))
    except AttributeError:
        nproc = os.cpu_count()
    try:
        load = "load average %.2f / %.2f / %.2f" % os.getloadavg()
    except OSError:
        load = "load average n/a"
    threads = ", ".join(f"{k}={os.environ[k]}" for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
                                                          "MKL_NUM_THREADS", "NUMBA_NUM_THREADS") if k in os.environ)
    return dict(date=datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
                commit=commit, nproc=nproc, cpu=_cpu_model(), load=load, threads=threads or "thread pools as set by the code",
                python=platform.python_version(), numpy=_version("numpy"), scipy=_version("scipy"),
                numba=_version("numba"), openmdao=_version("openmdao"))


def header_line(command=None):
    """One line: date, commit, machine (nproc, CPU model, load), versions and the command."""
    e = environment()
    command = command or "python " + " ".join([os.path.relpath(sys.argv[0], REPO)] + markdown_option()[1])
    return (f"{e['date']}, commit {e['commit']}; {e['nproc']} cores ({e['cpu']}), {e['load']}, {e['threads']}; "
            f"Python {e['python']}, numpy {e['numpy']}, scipy {e['scipy']}, numba {e['numba']}, "
            f"OpenMDAO {e['openmdao']}; `{command}`")


def _cell(value, fmt):
    if isinstance(value, str):
        return value
    if fmt:
        return format(value, fmt)
    return str(value)


class Table:
    """A markdown table built beside a console table: ``columns`` [(name, format or None)], ``add`` a row."""

    def __init__(self, title, columns, notes=""):
        self.title, self.columns, self.notes, self.rows = title, list(columns), notes, []

    def add(self, *values):
        if len(values) != len(self.columns):
            raise ValueError(f"{self.title}: {len(values)} values for {len(self.columns)} columns")
        self.rows.append([_cell(v, fmt) for v, (_, fmt) in zip(values, self.columns)])

    def markdown(self):
        names = [name for name, _ in self.columns]
        align = ["---:" if fmt else "---" for _, fmt in self.columns]
        lines = ["| " + " | ".join(names) + " |", "|" + "|".join(align) + "|"]
        lines += ["| " + " | ".join(r) + " |" for r in self.rows]
        if self.notes:
            lines += ["", self.notes]
        return "\n".join(lines)


def write(path, title, tables, command=None, intro=""):
    """Write ``tables`` (Table or preformatted str) under one title and header line to ``path``."""
    if path is None:
        return
    parts = [f"### {title}", "", header_line(command), ""]
    if intro:
        parts += [intro, ""]
    for t in tables:
        if isinstance(t, Table):
            parts += ([f"**{t.title}**", ""] if t.title else []) + [t.markdown(), ""]
        else:
            parts += [str(t), ""]
    Path(path).write_text("\n".join(parts))
    print(f"wrote {path}")
