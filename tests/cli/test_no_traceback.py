"""Bad input never ends in a traceback: each case runs `python3 cli.py ...` as its own
process from the repository root and must exit 2 with exactly one line on stderr, the
positioned `FILE:LINE:COL: error: MESSAGE`, and no "Traceback".

The inputs are under tests/corpus/ (plans/*.json: one file per wrong shape of a plan file;
hddl/: a small valid pair); the large or generated ones (a 100000-deep JSON array, 200 nested
NOT, 600 nested `(and`, files past the size bound) are written into tmp_path. The nesting
limit is measured too: a scenario nested exactly MAX_NESTING levels deep goes through every
command.
"""

from __future__ import annotations

import os
import re
import shutil
import resource
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from translator.frontend.load import MAX_INPUT_BYTES
from translator.frontend.hddl_sexp import MAX_NESTING as HDDL_MAX_NESTING
from translator.frontend.parser import MAX_NESTING
from translator.plan import MAX_JSON_DEPTH

ROOT = Path(__file__).resolve().parents[2]
CORPUS = Path(__file__).resolve().parents[1] / "corpus"
PLANS = CORPUS / "plans"
SCENARIO = "scenarios/clean_table_6_1.hatp"
CT7 = ROOT / "scenarios" / "clean_table_7.hatp"
HDDL = (str(CORPUS / "hddl" / "domain.hddl"), str(CORPUS / "hddl" / "problem.hddl"))


def cli(*args: str, env: dict | None = None, preexec=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "cli.py", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=300, preexec_fn=preexec,
                          env={**os.environ, "HATP_ASP_PARSE_CACHE": "0", **(env or {})})


def one_error(p: subprocess.CompletedProcess, file: str, where: str | None = None,
              message: str | None = None) -> str:
    """Exit 2, one line on stderr, `file:LINE:COL: error: ...` (at `where` and starting with
    `message` when given); the line's message is returned."""
    assert "Traceback" not in p.stderr + p.stdout, p.stderr
    assert p.returncode == 2, (p.returncode, p.stderr)
    lines = p.stderr.splitlines()
    assert len(lines) == 1, p.stderr
    m = re.fullmatch(re.escape(file) + r":(\d+):(\d+): error: (.+)", lines[0])
    assert m, lines[0]
    if where is not None:
        assert f"{m[1]}:{m[2]}" == where, lines[0]
    if message is not None:
        assert m[3].startswith(message), lines[0]
    return m[3]


# --------------------------------------------------------------------------- validate --plan

# each file of tests/corpus/plans: the position of the offending value and the message
PLAN_ERRORS = {
    "agents_number": ("1:74", 'tasks[0].agents[0]: expected a string, got a number'),
    "agents_string": ("1:73", 'tasks[0].agents: expected an array, got a string'),
    "begin_1e16": ("1:72", "tasks[0].begin: the number 1e+16 is out of range: a plan's n"),
    "begin_1e309": ("1:72", 'tasks[0].begin: the number (too large for a float) is out of'),
    "begin_5000_digits": ("1:72", 'tasks[0].begin: the number 99999999999999999999... is out of'),
    "begin_huge_int": ("1:72", 'tasks[0].begin: the number 10000000000000000000... is out of'),
    "begin_nan": ("1:72", 'tasks[0].begin: NaN is not a number of JSON: expected a fini'),
    "children_strings": ("1:74", 'tasks[0].children[0]: expected an integer, got a string'),
    "communication_number": ("1:80", 'tasks[0].communication: expected a string, got a number'),
    "cost_infinity": ("1:10", 'cost: -Infinity is not a number of JSON: expected a finite n'),
    "cost_string": ("1:10", 'cost: expected a number, got a string'),
    "cost_true": ("1:10", 'cost: expected a number, got true'),
    "duration_number": ("1:75", 'tasks[0].duration: expected an array, got a number'),
    "duration_string": ("1:79", 'tasks[0].duration[1]: expected a number, got a string'),
    "duration_three": ("1:75", 'tasks[0].duration: expected two numbers [low, high], got 3'),
    "id_float": ("1:19", 'tasks[0].id: expected an integer, got a number'),
    "id_string": ("1:19", 'tasks[0].id: expected an integer, got a string'),
    "link_missing_to": ("1:12", "links[0]: missing field 'to'"),
    "link_variables_number": ("1:46", 'links[0].variables: expected an array, got a number'),
    "links_object": ("1:11", 'links: expected an array, got an object'),
    "makespan_string": ("1:14", 'makespan: expected a number, got a string'),
    "method_name_number": ("1:76", 'tasks[0].method_name: expected a string, got a number'),
    "method_string": ("1:71", 'tasks[0].method: expected an integer, got a string'),
    "name_null": ("1:49", 'tasks[0].name: expected a string, got null'),
    "name_surrogate": ("1:49", 'tasks[0].name: not valid Unicode text (a lone surrogate esca'),
    "not_utf8": ("1:1", 'not a UTF-8 text file (invalid start byte)'),
    "objective_number": ("1:15", 'objective: expected an array, got a number'),
    "objective_priority_string": ("1:17", 'objective[0][0]: expected an integer, got a string'),
    "objective_short": ("1:16", 'objective[0]: expected [priority, value], got 1 element(s)'),
    "optimal_string": ("1:13", 'optimal: expected true or false, got a string'),
    "parameter_nested_set": ("1:79", 'tasks[0].parameters[0][0]: expected a string, a number, true'),
    "parameter_null": ("1:78", 'tasks[0].parameters[0]: expected a string, a number, true or'),
    "parameters_object": ("1:77", 'tasks[0].parameters: expected an array, got an object'),
    "penalties_list": ("1:15", 'penalties: expected an object, got an array'),
    "penalty_string": ("1:30", 'penalties.wastedTime: expected a number, got a string'),
    "planner_list": ("1:13", 'planner: expected a string, got an array'),
    "primitive_string": ("1:35", 'tasks[0].primitive: expected true or false, got a string'),
    "question_missing_entity": ("1:14", "question: missing field 'entity'"),
    "question_number": ("1:14", 'question: expected an object, got a number'),
    "report_number": ("1:12", 'report: expected a string, got a number'),
    "root_number": ("1:10", 'root: expected an array, got a number'),
    "rounds_object": ("1:12", 'rounds: expected an array, got an object'),
    "stats_list": ("1:11", 'stats: expected an object, got an array'),
    "step_float": ("1:71", 'tasks[0].step: expected an integer, got a number'),
    "stream_strings": ("1:29", 'streams.JIDO_ROBOT[0]: expected an integer, got a string'),
    "streams_list": ("1:13", 'streams: expected an object, got an array'),
    "syntax_empty": ("2:1", 'not a JSON plan: Expecting value'),
    "syntax_trailing_comma": ("1:14", 'not a JSON plan: Expecting property name enclosed in double '),
    "syntax_truncated": ("1:201", 'not a JSON plan: Invalid control character at'),
    "task_missing_id": ("1:12", "tasks[0]: missing field 'id'"),
    "task_missing_name": ("1:12", "tasks[0]: missing field 'name'"),
    "task_number": ("1:12", 'tasks[0]: expected an object, got a number'),
    "tasks_number": ("1:27", 'tasks: expected an array, got a number'),
    "tasks_string": ("1:27", 'tasks: expected an array, got a string'),
    "top_array": ("1:1", 'the plan: expected an object, got an array'),
    "top_null": ("1:1", 'the plan: expected an object, got null'),
    "top_string": ("1:1", 'the plan: expected an object, got a string'),
    "valid_but_begin_string": ("94:13", 'tasks[3].begin: expected a number, got a string'),
    "valid_but_parameter_object": ("47:5", 'tasks[1].parameters[1]: expected a string, a number, true or'),
}


def test_every_corpus_plan_has_an_expected_error():
    assert sorted(PLAN_ERRORS) == sorted(p.stem for p in PLANS.glob("*.json"))


@pytest.mark.parametrize("name", sorted(PLAN_ERRORS))
def test_bad_plan_files(name):
    where, message = PLAN_ERRORS[name]
    path = f"tests/corpus/plans/{name}.json"
    one_error(cli("validate", SCENARIO, "--plan", path), path, where, message)


def test_a_valid_plan_still_validates(tmp_path):
    plan = tmp_path / "plan.json"
    p = cli("solve", SCENARIO, "--format", "json")
    assert p.returncode == 0
    plan.write_text(p.stdout)
    p = cli("validate", SCENARIO, "--plan", str(plan))
    assert (p.returncode, p.stdout.strip(), p.stderr) == (0, "valid", "")


def test_a_deep_json_array(tmp_path):
    plan = tmp_path / "deep.json"
    plan.write_text("[" * 100000)
    one_error(cli("validate", SCENARIO, "--plan", str(plan)), str(plan), f"1:{MAX_JSON_DEPTH + 1}",
              f"not a JSON plan: arrays and objects nested more than {MAX_JSON_DEPTH} levels")


def test_a_deep_json_object_inside_a_valid_plan(tmp_path):
    plan = tmp_path / "deep.json"
    plan.write_text('{"stats": ' + '{"a": ' * 200 + "1" + "}" * 200 + "}")
    one_error(cli("validate", SCENARIO, "--plan", str(plan)), str(plan),
              f"1:{11 + 6 * (MAX_JSON_DEPTH - 1)}", "not a JSON plan: arrays and objects nested")


def test_a_plan_file_past_the_size_bound(tmp_path):
    plan = tmp_path / "big.json"
    with open(plan, "wb") as f:
        f.truncate(MAX_INPUT_BYTES + 1)            # sparse: no disk used
    one_error(cli("validate", SCENARIO, "--plan", str(plan)), str(plan), "1:1", "the file is too large")


def test_a_plan_that_is_a_device():
    one_error(cli("validate", SCENARIO, "--plan", "/dev/zero"), "/dev/zero", "1:1", "not a regular file")


# --------------------------------------------------------------------------- render -o

def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def test_render_into_a_missing_folder(tmp_path):
    out = tmp_path / "missing" / "plan.svg"
    one_error(cli("render", SCENARIO, "-o", str(out)), str(out), "1:1", "cannot write the file: no folder")


def test_render_into_a_read_only_place():
    one_error(cli("render", SCENARIO, "-o", "/proc/plan.svg"), "/proc/plan.svg", "1:1", "cannot write the file")


def test_render_onto_a_device_or_fifo_is_refused_before_writing(tmp_path):
    """The output is checked before planning: no .svg/.html name, or a name that exists and is
    no regular file (which the rename would replace), is refused and nothing is written."""
    one_error(cli("render", SCENARIO, "-o", "/dev/full"), "/dev/full", "1:1", "the output must end with")
    fifo = tmp_path / "plan.svg"
    os.mkfifo(fifo)
    one_error(cli("render", SCENARIO, "-o", str(fifo)), str(fifo), "1:1",
              "cannot write the file: it exists and is not a regular file")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.svg"]


def _ignore_xfsz_and_limit_files():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000))


def test_render_past_the_file_size_limit_keeps_the_old_file(tmp_path):
    """A write that fails midway (here EFBIG: the process may write files of 2000 bytes at most,
    the picture is larger) leaves the old file as it was and no temporary file."""
    out = tmp_path / "plan.svg"
    out.write_text("old picture")
    p = cli("render", SCENARIO, "-o", str(out), preexec=_ignore_xfsz_and_limit_files)
    one_error(p, str(out), "1:1", "cannot write the file: File too large")
    assert out.read_text() == "old picture"
    assert leftovers(tmp_path) == []


@pytest.fixture
def small_tmpfs(tmp_path):
    """A 16 KB tmpfs (root only: skipped where mount is not permitted), unmounted after."""
    mnt = tmp_path / "mnt"
    mnt.mkdir()

    def mount(*options: str) -> Path:
        opts = ",".join(("size=16k",) + options)
        if subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(mnt)],
                          capture_output=True).returncode != 0:
            pytest.skip("mounting a tmpfs is not permitted here")
        return mnt
    yield mount
    subprocess.run(["umount", str(mnt)], capture_output=True)


def test_render_onto_a_full_disk(small_tmpfs):
    mnt = small_tmpfs()
    (mnt / "filler").write_bytes(b"x" * 12000)
    out = mnt / "plan.html"
    out.write_text("old page")
    one_error(cli("render", "scenarios/clean_table_7.hatp", "-o", str(out)), str(out), "1:1",
              "cannot write the file: No space left on device")
    assert out.read_text() == "old page"
    assert leftovers(mnt) == []


def test_render_onto_a_read_only_file_system(small_tmpfs):
    mnt = small_tmpfs("ro")
    out = mnt / "plan.svg"
    one_error(cli("render", SCENARIO, "-o", str(out)), str(out), "1:1",
              "cannot write the file: Read-only file system")


def test_render_writes_the_whole_file(tmp_path):
    out = tmp_path / "plan.svg"
    p = cli("render", SCENARIO, "-o", str(out))
    assert p.returncode == 0, p.stderr
    assert out.read_text().rstrip().endswith("</svg>")
    assert leftovers(tmp_path) == []
    assert out.stat().st_mode & 0o777 == 0o666 & ~_umask()


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# --------------------------------------------------------------------------- deep nesting

def ct7_with_nots(n: int) -> str:
    """clean_table_7 with PickObject's first precondition under n NOTs (n even: the same
    meaning)."""
    src = CT7.read_text()
    first = "      A.hasInRightHand == NULL;\n      OR { A in O.isReachableBy; }"
    assert first in src
    cond = "NOT { " * n + "A.hasInRightHand == NULL;" + " }" * n
    return src.replace(first, "      " + cond + "\n      OR { A in O.isReachableBy; }", 1)


def test_200_nested_not(tmp_path):
    path = tmp_path / "deep.hatp"
    text = ct7_with_nots(200)
    path.write_text(text)
    line = next(k for k, l in enumerate(text.split("\n"), 1) if "NOT { NOT" in l)
    # the precondition block is level 1; the NOT whose block is level MAX_NESTING + 1 is refused
    col = text.split("\n")[line - 1].index("NOT") + 1 + 6 * (MAX_NESTING - 1) + 4
    for command in ("check", "solve", "translate"):
        one_error(cli(command, str(path)), str(path), f"{line}:{col}", f"nested more than {MAX_NESTING} levels")


def deepest_scenario() -> str:
    """clean_table_7 nested MAX_NESTING levels deep in a condition, an effect and expressions."""
    # the preconditions block, 62 NOT blocks, and `A.hasInRightHand`'s attribute step: 64 levels
    text = ct7_with_nots(MAX_NESTING - 2)
    cost = "    cost { 2 };\n    duration { 2 };"
    assert cost in text
    parens = "(" * MAX_NESTING + "2" + ")" * MAX_NESTING
    chain = " + ".join(["1"] * MAX_NESTING) + f" - {MAX_NESTING - 2}"   # 64 operators, value 2
    text = text.replace(cost, f"    cost {{ {parens} }};\n    duration {{ {chain} }};", 1)
    effect = "      O.isBehind = NULL;\n"
    ifs = "IF { A != NULL; } { " * (MAX_NESTING // 2 - 1) + "O.isBehind = NULL;" + " }" * (MAX_NESTING // 2 - 1)
    return text.replace(effect, effect + "      " + ifs + "\n", 1)


def test_the_nesting_limit_goes_through_every_command(tmp_path):
    """At MAX_NESTING levels every command works and gives clean_table_7's plan (cost 14);
    one level more is refused."""
    path = tmp_path / "deepest.hatp"
    path.write_text(deepest_scenario())
    for args in (["check"], ["translate"], ["solve", "--planner", "procedural"],
                 ["render", "-o", str(tmp_path / "p.html")]):
        p = cli(*args, str(path))
        assert p.returncode == 0 and p.stderr == "", (args, p.stderr[-2000:])
    p = cli("solve", "--format", "json", str(path))
    assert p.returncode == 0 and '"cost": 14' in p.stdout, p.stderr[-2000:]
    (tmp_path / "plan.json").write_text(p.stdout)
    p = cli("validate", str(path), "--plan", str(tmp_path / "plan.json"))
    assert (p.returncode, p.stdout.strip()) == (0, "valid"), p.stdout + p.stderr[-2000:]
    path.write_text(ct7_with_nots(MAX_NESTING - 1))             # 65 levels
    one_error(cli("check", str(path)), str(path), None, f"nested more than {MAX_NESTING} levels")
    for one_more in (deepest_scenario().replace("cost { (", "cost { ((", 1).replace(")) }", "))) }", 1),
                     deepest_scenario().replace("duration { 1 +", "duration { 1 + 1 +", 1)):
        path.write_text(one_more)
        one_error(cli("check", str(path)), str(path), None, f"nested more than {MAX_NESTING} levels")


def hddl_with(condition: str) -> str:
    domain = Path(HDDL[0]).read_text()
    old = "(exists (?x - place) (road ?x ?l))"
    assert old in domain
    return domain.replace(old, condition, 1)


def test_600_nested_and_in_hddl(tmp_path):
    path = tmp_path / "domain.hddl"
    text = hddl_with("(and " * 600 + "(road ?l ?l)" + ")" * 600)
    path.write_text(text)
    line = next(k for k, l in enumerate(text.split("\n"), 1) if "(and (and" in l)
    # `(define` is level 1, `(:action` 2, `:precondition (and` 3, the first `(and` here 4
    col = text.split("\n")[line - 1].index("(and (and") + 1 + 5 * (HDDL_MAX_NESTING + 1 - 4)
    for command in ("check", "solve"):
        one_error(cli(command, str(path), HDDL[1]), str(path), f"{line}:{col}",
                  f"parentheses nested more than {HDDL_MAX_NESTING} levels deep")


def test_the_hddl_nesting_limit_goes_through_both_planners(tmp_path):
    path = tmp_path / "domain.hddl"
    # `(define` 1, `(:action` 2, `:precondition (and` 3, then 59 `(and`, `(exists` 63, and its
    # `(?x - place)` and `(road ?x ?l)` at 64
    wraps = HDDL_MAX_NESTING - 5
    path.write_text(hddl_with("(and " * wraps + "(exists (?x - place) (road ?x ?l))" + ")" * wraps))
    for planner in ("asp", "procedural"):
        p = cli("solve", str(path), HDDL[1], "--planner", planner)
        assert p.returncode == 0 and "objective: [[1, 7]]" in p.stdout, (planner, p.stderr[-2000:])
    path.write_text(hddl_with("(and " * (wraps + 1) + "(exists (?x - place) (road ?x ?l))" + ")" * (wraps + 1)))
    one_error(cli("check", str(path), HDDL[1]), str(path), None, "parentheses nested more than")


def test_a_deep_task_option():
    task = "PutInto(" + "(" * 200 + "BLACK_TAPE" + ")" * 200 + ", PINK_TRASHBIN)"
    one_error(cli("check", SCENARIO, "--task", task), "<--task>", None, f"nested more than {MAX_NESTING} levels")


# --------------------------------------------------------------------------- input files

def test_check_dev_zero():
    one_error(cli("check", "/dev/zero"), "/dev/zero", "1:1", "not a regular file")


def test_check_a_fifo(tmp_path):
    fifo = tmp_path / "scenario.hatp"
    os.mkfifo(fifo)
    one_error(cli("check", str(fifo)), str(fifo), "1:1", "not a regular file")


def test_check_an_unreadable_file(tmp_path):
    # /proc/self/mem is a regular file that cannot be read at offset 0, even by root
    one_error(cli("check", "/proc/self/mem"), "/proc/self/mem", "1:1", "cannot read the file")
    if os.geteuid() != 0:
        path = tmp_path / "secret.hatp"
        path.write_text("factdatabase { }")
        path.chmod(0)
        one_error(cli("check", str(path)), str(path), "1:1", "cannot read the file: Permission denied")


def test_check_a_file_past_the_size_bound(tmp_path):
    path = tmp_path / "big.hatp"
    with open(path, "wb") as f:
        f.truncate(MAX_INPUT_BYTES + 1)
    one_error(cli("check", str(path)), str(path), "1:1", "the file is too large")
    one_error(cli("check", HDDL[0], str(path)), str(path), "1:1", "the file is too large")


def test_check_a_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "latin1.hatp"
    path.write_bytes(b"factdatabase { } // caf\xe9\n")
    one_error(cli("check", str(path)), str(path), "1:1", "not a UTF-8 text file")


def test_check_a_directory():
    one_error(cli("check", "scenarios"), "scenarios", "1:1", "is a directory")


# ------------------------------------------------------------- file names and directories

@pytest.mark.parametrize("command", [
    ["check", "{d}"],
    ["check", "scenarios/clean_table_6_1.hatp", "--costs", "{d}"],
    ["validate", "scenarios/clean_table_6_1.hatp", "--plan", "{d}"],
])
def test_a_directory_where_a_file_belongs(tmp_path, command):
    """Directories are read by the project's own reader (one positioned line), not refused by
    click's three-line usage error."""
    args = [a.format(d=tmp_path) for a in command]
    one_error(cli(*args), str(tmp_path), "1:1")


def test_a_file_name_that_is_not_utf8(tmp_path):
    """A name of bytes that are not UTF-8 is used as the operating system gives it (the parse
    cache's key is made of its bytes); errors name it with Python's escapes."""
    bad = os.fsdecode(bytes(tmp_path) + b"/\xfe.hatp")
    with open(os.fsencode(bad), "w") as fh:
        fh.write("factdatabase { x }")
    p = subprocess.run([sys.executable, "cli.py", "check", bad], cwd=ROOT, capture_output=True,
                       timeout=300, env={**os.environ, "HATP_ASP_PARSE_CACHE": "1"})
    assert b"Traceback" not in p.stderr, p.stderr
    assert p.returncode == 2
    assert p.stderr.count(b"\n") == 1 and b": error: unexpected '}'" in p.stderr
    shutil.copy(ROOT / "scenarios" / "first_domain.hatp", os.fsencode(bad))
    p = subprocess.run([sys.executable, "cli.py", "check", bad], cwd=ROOT, capture_output=True,
                       timeout=300, env={**os.environ, "HATP_ASP_PARSE_CACHE": "1"})
    assert p.returncode == 0, p.stderr


@pytest.mark.parametrize("vary", ["/dev/zero", "{d}"])
def test_a_vary_file_that_is_not_a_regular_file(tmp_path, vary):
    """The --vary file is read as a scenario is: a device (read whole, it would fill the
    memory) or a directory is refused before reading, in one line."""
    path = vary.format(d=tmp_path)
    message = one_error(cli("sweep", "scenarios/clean_table_7.hatp", "--vary", path), path, "1:1")
    assert message.startswith("cannot read the --vary file: ")
