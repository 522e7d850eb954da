"""bench/RESULTS.md, written by the benchmark scripts: one section per benchmark, each with the
command that reproduces it, the commit and the machine. A script's `--write` replaces its own
section (found by its heading) and leaves the others as they are, so the file holds the
current figures only."""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RESULTS = HERE / "RESULTS.md"


def machine() -> str:
    """The processor, its cores, the Python and the load average before the run."""
    model = "?"
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        load = f", load average {os.getloadavg()[0]:.2f}"
    except OSError:
        load = ""
    return (f"{platform.machine()}, {os.cpu_count()} cores, {model}, "
            f"Python {platform.python_version()}{load}")


def commit() -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                             capture_output=True, text=True).stdout.strip()
        # RESULTS.md itself is what the scripts change: it does not count as a local change
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", ".",
                                ":!bench/RESULTS.md"], cwd=ROOT,
                               capture_output=True, text=True).stdout.strip()
    except OSError:
        return "?"
    return (out or "?") + (" with local changes" if dirty else "")


def header(command: str, machine_text: str) -> list[str]:
    """The lines under a section's heading: command, commit, machine, date."""
    return [f"Command: `{command}`  ", f"Commit: {commit()}  ", f"Machine: {machine_text}  ",
            f"Run: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}", ""]


def command_line() -> str:
    """The command that ran this script, as a user would type it from the repository."""
    script = os.path.relpath(os.path.abspath(sys.argv[0]), ROOT)
    return " ".join(["python3", script] + sys.argv[1:])


def write_section(heading: str, lines: list[str], machine_text: str) -> None:
    """Replace (or add) the section `## heading` of bench/RESULTS.md."""
    title = f"## {heading}"
    section = "\n".join([title, ""] + header(command_line(), machine_text) + lines).rstrip() + "\n"
    old = RESULTS.read_text() if RESULTS.exists() else "# Benchmark results\n"
    if title + "\n" in old:
        start = old.index(title + "\n")
        nxt = old.find("\n## ", start + len(title))
        new = old[:start] + section + ("" if nxt < 0 else "\n" + old[nxt + 1:])
    else:
        new = old.rstrip("\n") + "\n\n" + section
    RESULTS.write_text(new)
    print(f"wrote the section \"{heading}\" of {RESULTS}")
