"""Benchmark: when a `cli.py` process prints its first output, ends its output, and exits.

The gap between the output and the exit is the process freeing what it built; cli.py's
run_and_exit skips it (os._exit after flushing). Usage, from the project root:

  python bench/teardown.py solve DOMAIN PROBLEM --first --format json [--against REV]

With `--against REV` the same command is also run from a worktree of REV (git worktree, removed
afterwards), after this tree's run, and both rows are printed.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed(cwd: str, args: list[str]) -> tuple[float, float, float, int, int]:
    """(first output, end of output, exit) in seconds, bytes written, exit code."""
    t = time.perf_counter()
    p = subprocess.Popen([sys.executable, "cli.py", *args], cwd=cwd, stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL)
    first, n = None, 0
    while True:
        chunk = p.stdout.read1(65536)
        if not chunk:
            break
        if first is None:
            first = time.perf_counter() - t
        n += len(chunk)
    eof = time.perf_counter() - t
    p.wait()
    return first or eof, eof, time.perf_counter() - t, n, p.returncode


def main(argv: list[str]) -> int:
    against = None
    if "--against" in argv:
        i = argv.index("--against")
        against = argv[i + 1]
        argv = argv[:i] + argv[i + 2:]
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    args = [os.path.abspath(a) if os.path.exists(a) else a for a in argv]
    trees = [("this tree", ROOT)]
    tmp = None
    if against:
        tmp = tempfile.mkdtemp(prefix="teardown-")
        subprocess.run(["git", "worktree", "add", "-q", "--detach", tmp, against], cwd=ROOT, check=True)
        trees.append((against, tmp))
    try:
        print(f"{'tree':12s} {'first output':>12s} {'end of output':>13s} {'exit':>8s} {'bytes':>8s} rc")
        for name, cwd in trees:
            f, e, x, n, rc = timed(cwd, args)
            print(f"{name:12s} {f:11.2f}s {e:12.2f}s {x:7.2f}s {n:8d} {rc}")
    finally:
        if tmp:
            subprocess.run(["git", "worktree", "remove", "--force", tmp], cwd=ROOT)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
