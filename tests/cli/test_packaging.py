"""The package as a user installs it: the wheel holds the encodings and the grammar, and the
planner installed from it into a fresh virtual environment plans from a directory outside
the checkout with the installed code and encodings (never the checkout's). The encodings'
manifest (encodings/hatp.lp) is the one list of the files the planner reads, and a missing
or unreadable encoding is a positioned error, never a smaller program."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from translator.asp.solve import program as S
from translator.errors import HatpError

ROOT = Path(__file__).resolve().parents[2]
SOURCES = ("pyproject.toml", "README.md", "cli.py", "translator", "encodings")

# Runs the installed console script in this process and, at exit, writes where the project's
# modules and the encodings were loaded from. The script ends through os._exit (cli.py's
# run_and_exit), which runs no atexit handler, so the report is also made there.
PROBE = """\
import atexit, json, os, runpy, sys
script, out = sys.argv[1], sys.argv[2]
def report():
    files = {name: getattr(m, "__file__", None) for name, m in list(sys.modules.items())
             if name == "cli" or name.split(".")[0] == "translator"}
    solve = sys.modules.get("translator.asp.solve")
    with open(out, "w") as fh:
        json.dump({"files": files, "executable": sys.executable,
                   "encodings": str(solve.encodings_dir()) if solve else None}, fh)
atexit.register(report)
_exit = os._exit
def exit_after_report(code):
    report()
    _exit(code)
os._exit = exit_after_report
sys.argv = [script] + sys.argv[3:]
runpy.run_path(script, run_name="__main__")
"""


def _run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(venv python, venv purelib, wheel path): the wheel built from a copy of the checkout
    (so that the build writes nothing into it), installed without dependencies into a venv
    that sees this interpreter's packages (clingo, click, lark need no download)."""
    tmp = tmp_path_factory.mktemp("packaging")
    src = tmp / "src"
    src.mkdir()
    for name in SOURCES:
        if (ROOT / name).is_dir():
            shutil.copytree(ROOT / name, src / name,
                            ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        else:
            shutil.copy2(ROOT / name, src / name)
    wheels = tmp / "wheels"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    build = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--disable-pip-version-check",
                  "-q", "-w", str(wheels), str(src)], cwd=tmp, env=env)
    assert build.returncode == 0, build.stderr[-3000:]
    (wheel,) = wheels.glob("hatp_asp-*.whl")
    venv = tmp / "venv"
    made = _run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)])
    assert made.returncode == 0, made.stderr
    python = venv / "bin" / "python"
    # the outer pip installs into the venv (--python); --ignore-installed: an editable
    # install of the project in this interpreter's packages is not the venv's
    inst = _run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps",
                 "--ignore-installed", "--disable-pip-version-check", "-q", str(wheel)], env=env)
    assert inst.returncode == 0, inst.stderr[-3000:]
    purelib = _run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                   env=env, check=True).stdout.strip()
    return python, Path(purelib).resolve(), wheel


@pytest.fixture
def outside(tmp_path):
    """A working directory outside the checkout holding the two scenarios, and an
    environment with a fresh temporary directory and no PYTHONPATH."""
    work = tmp_path / "work"
    work.mkdir()
    for name in ("clean_table_6_1.hatp", "clean_table_6_2.hatp"):
        shutil.copy2(ROOT / "scenarios" / name, work / name)
    (tmp_path / "tmp").mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "HATP_ASP_PARSE_CACHE")}
    env["TMPDIR"] = str(tmp_path / "tmp")
    return work, env


def _probe(python, work, env, *args):
    probe = work.parent / "probe.py"
    probe.write_text(PROBE)
    out = work.parent / "probe.json"
    script = python.parent / "hatp"
    proc = _run([str(python), str(probe), str(script), str(out), *args], cwd=work, env=env)
    return proc, json.loads(out.read_text())


def _under(path, folder) -> bool:
    return Path(path).resolve().is_relative_to(folder)


def test_the_wheel_holds_the_encodings_the_grammar_and_every_module(installed):
    _, _, wheel = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    encodings = {p.name for p in (ROOT / "encodings").glob("*.lp")}
    assert "hatp.lp" in encodings and len(encodings) > 5
    assert {f"translator/encodings/{n}" for n in encodings} <= names
    assert "translator/frontend/grammar.lark" in names and "cli.py" in names
    modules = {p.relative_to(ROOT).as_posix() for p in (ROOT / "translator").rglob("*.py")
               if "__pycache__" not in p.parts}
    assert modules <= names
    assert not any(n.startswith("encodings/") for n in names)   # never a top-level `encodings`


def test_the_installed_planner_solves_from_outside_the_checkout(installed, outside):
    python, purelib, _ = installed
    work, env = outside
    proc, where = _probe(python, work, env, "solve", "clean_table_6_1.hatp", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    assert result["report"] == "OK" and result["optimal"] is True
    assert result["objective"] == [[1, 7]]
    assert sum(1 for t in result["tasks"] if t["primitive"]) == 5
    # the code and the encodings were the venv's, not the checkout's
    assert Path(where["executable"]).parent == python.parent
    assert where["files"]["cli"] and _under(where["files"]["cli"], purelib)
    assert len(where["files"]) > 5
    assert all(_under(f, purelib) for f in where["files"].values()), where["files"]
    assert not any(_under(f, ROOT) for f in where["files"].values())
    assert _under(where["encodings"], purelib / "translator" / "encodings")


def test_the_installed_console_script_runs_6_2_as_the_checkout_does(installed, outside):
    python, _, _ = installed
    work, env = outside
    proc = _run([str(python.parent / "hatp"), "run", "clean_table_6_2.hatp"], cwd=work, env=env)
    assert proc.returncode == 0, proc.stderr
    assert "report: OK" in proc.stdout and "plan: " in proc.stdout
    here = _run([sys.executable, str(ROOT / "cli.py"), "run", "clean_table_6_2.hatp"], cwd=work,
                env=env)
    assert here.returncode == 0, here.stderr

    def same(text):         # the times differ from run to run
        return [re.sub(r"\([0-9.]+ s\)", "(s)", line) for line in text.splitlines()
                if not line.startswith("stats:")]
    assert same(proc.stdout) == same(here.stdout)


@pytest.mark.parametrize("missing", ["state.lp", "every encoding"])
def test_a_missing_installed_encoding_is_one_positioned_error(missing, installed, outside, tmp_path):
    python, purelib, _ = installed
    work, env = outside
    # a copy of the installed package without one encoding (or all), found first on the path
    broken = tmp_path / "broken"
    shutil.copytree(purelib / "translator", broken / "translator")
    shutil.copy2(purelib / "cli.py", broken / "cli.py")
    manifest = broken / "translator" / "encodings" / "hatp.lp"
    if missing == "state.lp":
        number = next(n for n, text in enumerate(manifest.read_text().splitlines(), 1)
                      if '"state.lp"' in text)
        (broken / "translator" / "encodings" / "state.lp").unlink()
    else:
        number = 1
        shutil.rmtree(broken / "translator" / "encodings")
    env = dict(env, PYTHONPATH=str(broken))
    proc = _run([str(python), "-c", "import sys, cli; sys.exit(cli.main())", "solve",
                 "clean_table_6_1.hatp"], cwd=work, env=env)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    (line,) = proc.stderr.splitlines()
    assert line.startswith(f"{manifest}:{number}:1: error: cannot read the encoding ")
    assert ("state.lp" if missing == "state.lp" else "hatp.lp") in line


def test_the_manifest_includes_every_encoding_once():
    names = [n for n, _ in S.encoding_names()]
    assert len(names) == len(set(names))
    assert set(names) == {p.name for p in (ROOT / "encodings").glob("*.lp")} - {"hatp.lp"}
    text = S.encodings_text()
    assert [line[len("% ---- encodings/"):] for line in text.splitlines()
            if line.startswith("% ---- encodings/")] == names


@pytest.fixture
def encodings_copy(tmp_path, monkeypatch):
    copy = tmp_path / "encodings"
    shutil.copytree(ROOT / "encodings", copy)
    monkeypatch.setattr(S, "ENC_DIR", str(copy))
    return copy


def test_a_missing_or_unreadable_encoding_is_an_error_not_a_smaller_program(encodings_copy):
    full = len(S.encodings_text())
    (encodings_copy / "nesting.lp").unlink()
    (encodings_copy / "show.lp").unlink()
    (encodings_copy / "show.lp").mkdir()          # unreadable: a directory
    S._ENCODINGS_TEXT.clear()
    with pytest.raises(HatpError) as err:
        S.encodings_text()
    assert err.value.pos.file == f"{encodings_copy}/hatp.lp" and err.value.pos.line > 1
    assert "nesting.lp" in err.value.message
    assert full > 0


def test_the_manifest_holds_only_includes(encodings_copy):
    manifest = encodings_copy / "hatp.lp"
    lines = manifest.read_text().splitlines()
    lines.insert(len(lines) - 1, 'a :- b.')
    manifest.write_text("\n".join(lines) + "\n")
    S._ENCODINGS_TEXT.clear()
    with pytest.raises(HatpError, match="only comments and lines #include") as err:
        S.encodings_text()
    assert err.value.pos.line == len(lines) - 1
    manifest.write_text("% nothing\n")
    with pytest.raises(HatpError, match="includes no encoding"):
        S.encodings_text()
    manifest.write_text('#include "../state.lp".\n')    # only files of the directory
    with pytest.raises(HatpError):
        S.encodings_text()
    manifest.unlink()
    with pytest.raises(HatpError, match="cannot read the encoding"):
        S.encodings_text()
