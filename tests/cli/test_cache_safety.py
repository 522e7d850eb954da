"""The caches kept between processes (translator/cache/private_dir.py) in a shared temporary
directory that another user has prepared: files and symbolic links planted at every name the
planner may use (its directory, the files in it, the table names beside it, lark's own cache
name) are never loaded, never written through, and the planner's answer stays right; what a
run writes lies in its own directory only. Without any writable temporary directory the
planner still plans, with the caches off."""

from __future__ import annotations

import json
import os
import pickle
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = "scenarios/clean_table_6_1.hatp"          # 5 actions, objective [[1, 7]]
OTHER_UID = 54321
DIRNAME = f"hatp-asp-{os.getuid()}"

# what a run does: the command line's solve (the model, lark's parser, the statement table),
# check, and a solve with per-tick names (the rewriting ticks.py keeps)
TICKS = ("import json, sys\n"
         "from translator.frontend.load import load_scenario\n"
         "from translator.asp.solve import solve\n"
         "from translator.options import PlanOptions\n"
         f"domain, _ = load_scenario([{SCENARIO!r}])\n"
         "r = solve(domain, PlanOptions(tick_names=2))\n"
         "print(json.dumps({'report': r.report, 'objective': r.objective,"
         " 'actions': len(r.primitives)}))\n")
RUNS = (
    [sys.executable, "cli.py", "solve", SCENARIO, "--format", "json"],
    [sys.executable, "cli.py", "check", "scenarios/clean_table_6_2.hatp"],
    [sys.executable, "-c", TICKS],
)

# lark's own `cache=True` name for the parser as parser.py builds it (the name the planner
# must not use): found by building it that way
LARK_NAME = ("import translator.frontend.parse_cache as pc\n"
             "from translator.frontend.lark_import import Lark\n"
             "pc.lark_parser = lambda grammar, **options: Lark(grammar, **options, cache=True)\n"
             "import translator.frontend.parser\n")


def _env(tmpdir) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "HATP_ASP_PARSE_CACHE")}
    if tmpdir is None:
        env.pop("TMPDIR", None)
    else:
        env["TMPDIR"] = str(tmpdir)
    return env


def _run_all(tmpdir, prefix=(), runs=RUNS):
    """Every run's (exit code, stdout, stderr)."""
    out = []
    for cmd in runs:
        p = subprocess.run([*prefix, *cmd], cwd=ROOT, env=_env(tmpdir), capture_output=True,
                           text=True, timeout=300)
        out.append((p.returncode, p.stdout, p.stderr))
    return out


def _assert_right(results, clean=None):
    """Every run succeeded with the right answer (and, given a clean run's results, printed
    what it printed)."""
    for rc, _, err in results:
        assert rc == 0 and err == "", err
    plan = json.loads(results[0][1])
    assert plan["report"] == "OK" and plan["objective"] == [[1, 7]]
    assert sum(1 for t in plan["tasks"] if t["primitive"]) == 5
    if len(results) == 1:
        return
    (_, check_out, _), (_, ticks_out, _) = results[1:]
    assert json.loads(ticks_out) == {"report": "OK", "objective": [[1, 7]], "actions": 5}
    if clean is not None:
        assert check_out == clean[1][1]
        assert plan["tasks"] == json.loads(clean[0][1])["tasks"]


@pytest.fixture(scope="module")
def names(tmp_path_factory):
    """(names in the private directory, names beside it): what a run in a clean temporary
    directory writes, and lark's own cache name."""
    clean = tmp_path_factory.mktemp("clean")
    results = _run_all(clean)
    _assert_right(results)
    private = sorted(os.listdir(clean / DIRNAME))
    beside = sorted(set(os.listdir(clean)) - {DIRNAME})
    assert beside == []                            # a run writes nothing beside its directory
    kinds = {n.split("-")[0] for n in private}
    assert kinds == {"model", "lark", "rules", "ticks"}, private
    lark = tmp_path_factory.mktemp("lark")
    subprocess.run([sys.executable, "-c", LARK_NAME], cwd=ROOT, env=_env(lark), check=True)
    (lark_name,) = os.listdir(lark)
    # the tables' names as they were directly in the temporary directory
    beside = [lark_name] + [f"hatp-asp-{n}" for n in private if n.endswith(".json")]
    return private, beside, results


class _Payload:
    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):                       # loading this pickle makes the marker
        return os.mkdir, (str(self.marker),)


def _bad(name: str, marker: Path) -> bytes:
    """What a planted file holds: a pickle that runs code, or a table that would give a
    wrong plan (no statements; a step part without rules)."""
    if name.startswith(".lark"):
        return b"0" * 64 + b"\n" + pickle.dumps(_Payload(marker))
    if name.endswith(".pickle"):
        return pickle.dumps(_Payload(marker))
    if "rules-" in name:
        return b"[]"
    return json.dumps({"step": "", "split": [], "low": -1, "high": 1}).encode()


def _snapshot(folder: Path) -> dict:
    """Every path under folder (links not followed) with its kind, owner, mode and content."""
    seen = {}
    for dirpath, dirnames, filenames in os.walk(folder):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            st = os.lstat(p)
            if stat.S_ISLNK(st.st_mode):
                seen[p] = ("link", os.readlink(p))
            elif stat.S_ISREG(st.st_mode):
                seen[p] = ("file", st.st_uid, stat.S_IMODE(st.st_mode), p.read_bytes())
            else:
                seen[p] = ("dir", st.st_uid, stat.S_IMODE(st.st_mode))
    return seen


@pytest.mark.parametrize("case", ["foreign directory", "directory link", "group-writable directory",
                                  "directory is a file", "links in our own directory"])
def test_nothing_planted_is_loaded_or_written_through(case, names, tmp_path):
    if case in ("foreign directory", "directory is a file") and os.geteuid() != 0:
        pytest.skip("planting another user's files needs root")
    private, beside, clean = names
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o1777)                    # as /tmp: sticky, everyone may write
    victims = tmp_path / "victims"              # files of the user a link points to
    victims.mkdir()
    marker = tmp_path / "marker"

    def victim(name):
        v = victims / name
        v.write_bytes(_bad(name, marker))
        return v

    def plant_files(folder, which):
        for n in which:
            (folder / n).write_bytes(_bad(n, marker))

    def plant_links(folder, which):
        for n in which:
            os.symlink(victim(n), folder / n)

    target = shared / DIRNAME
    if case == "foreign directory":
        target.mkdir(mode=0o700)
        plant_files(target, private)
        for p in [target, *target.iterdir()]:
            os.chown(p, OTHER_UID, OTHER_UID)
        plant_files(shared, beside)
        for n in beside:
            os.chown(shared / n, OTHER_UID, OTHER_UID)
    elif case == "directory link":
        elsewhere = tmp_path / "elsewhere"
        elsewhere.mkdir(mode=0o700)             # ours and private, but reached by a link
        plant_files(elsewhere, private)
        os.symlink(elsewhere, target)
        plant_links(shared, beside)
    elif case == "group-writable directory":
        target.mkdir()
        os.chmod(target, 0o770)
        plant_files(target, private)
        plant_links(shared, beside)
    elif case == "directory is a file":
        target.write_bytes(b"not a directory")
        os.chown(target, OTHER_UID, OTHER_UID)
        plant_files(shared, beside)
    else:
        target.mkdir(mode=0o700)
        plant_links(target, private)
        plant_links(shared, beside)
    before = _snapshot(tmp_path)

    results = _run_all(shared)
    assert not marker.exists()                  # no planted pickle was loaded
    _assert_right(results, clean)               # no planted table was
    after = _snapshot(tmp_path)
    own = target if case == "links in our own directory" else None
    for p, was in before.items():
        if own is not None and p.parent == own:
            continue                            # our own directory's entries may be replaced
        assert after.get(p) == was, p           # nothing planted changed, no victim written
    for p in set(after) - set(before):          # what the runs wrote lies in their directory
        assert own is not None and p.parent == own, p
        assert after[p][0] == "file" and after[p][1] == os.getuid() and after[p][2] == 0o600
    if own is not None:                         # the links were replaced, not followed
        assert {p.name: after[p][:3] for p in own.iterdir()} == \
            {n: ("file", os.getuid(), 0o600) for n in private}


def _no_cache_runs(tmpdir, prefix=()):
    here = sorted(os.listdir(ROOT))
    results = _run_all(tmpdir, prefix, RUNS[:1])
    _assert_right(results)
    assert sorted(os.listdir(ROOT)) == here     # no cache falls back to the working directory
    for _, out, err in results:
        assert "Traceback" not in out + err


def test_a_missing_temporary_directory_turns_the_caches_off(tmp_path):
    _no_cache_runs(tmp_path / "missing")
    assert not (tmp_path / "missing").exists()


def test_a_temporary_directory_that_is_a_file_turns_the_caches_off(tmp_path):
    (tmp_path / "file").write_text("x")
    _no_cache_runs(tmp_path / "file")
    assert (tmp_path / "file").read_text() == "x"


def _read_only(*folders):
    """A command prefix that runs in a mount namespace with /tmp and the folders read-only
    (bind mounts), or None where mount namespaces are not available."""
    if shutil.which("unshare") is None or os.geteuid() != 0:
        return None
    mounts = " && ".join(f"mount --bind {f} {f} && mount -o remount,bind,ro {f}"
                         for f in ("/tmp", *map(str, folders)))
    probe = subprocess.run(["unshare", "-m", "sh", "-c", mounts + " && ! touch /tmp"],
                           capture_output=True)
    if probe.returncode != 0:
        return None
    return ["unshare", "-m", "sh", "-c", mounts + ' && exec "$@"', "sh"]


@pytest.mark.parametrize("tmpdir", ["unset", "read-only"])
def test_no_writable_temporary_directory_at_all(tmpdir, tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    prefix = _read_only(ro)
    if prefix is None:
        pytest.skip("no mount namespace here to make /tmp read-only")
    _no_cache_runs(None if tmpdir == "unset" else ro, prefix)
    assert list(ro.iterdir()) == []
