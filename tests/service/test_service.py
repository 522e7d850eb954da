"""The planning service, `hatp serve` (docs/service.md), tested as a client sees it: the real
server process on a free port of 127.0.0.1, called over HTTP.

Each module-level server is started once and stopped (SIGTERM, then waited for) at the end of
the module; the SIGTERM test starts its own. Plans are compared with the command line's
(`cli.py solve --format json`, `cli.py run --format json`) on the same state, less the
timings (`stats`, the rounds' `time_s`).
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
PAPER = ["clean_table_6_1", "clean_table_6_2", "clean_table_7"]
ALL = sorted(p.stem for p in SCENARIOS.glob("*.hatp"))
COSTS = {"fetch_deliver": SCENARIOS / "fetch_deliver_costs.py"}
# scenarios whose optimum is not unique (docs/scenarios.md: clean_table_7's three root tasks
# are unordered, six plans tie at cost 14): a warm program, solved again, may give another of
# them than a fresh process, so there the plan is checked to be one of the tied optima (the
# same report, objective, cost and proof, and valid by `cli.py validate`)
TIES = {"clean_table_7"}
LISTENING = re.compile(r"listening on http://127\.0\.0\.1:(\d+)")


class Server:
    """A `cli.py serve` process and a client for it."""

    def __init__(self, paths: list[str], *options: str, start_timeout: float = 180.0):
        self.process = subprocess.Popen(
            [sys.executable, "cli.py", "serve", *paths, "--port", "0", *options],
            cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        self.lines: list[str] = []
        deadline = time.monotonic() + start_timeout
        port = None
        while port is None:
            line = self.process.stderr.readline()
            if not line:
                self.process.wait(5)
                raise AssertionError(f"the server ended before listening: {''.join(self.lines)}")
            self.lines.append(line)
            m = LISTENING.search(line)
            if m:
                port = int(m.group(1))
            assert time.monotonic() < deadline, "the server did not start in time"
        # the rest of stderr is read so that the pipe never fills
        self.reader = threading.Thread(target=self._drain, daemon=True)
        self.reader.start()
        self.url = f"http://127.0.0.1:{port}"
        self.client = httpx.Client(base_url=self.url, timeout=120.0)

    def _drain(self) -> None:
        for line in self.process.stderr:
            self.lines.append(line)

    def plan(self, **body) -> httpx.Response:
        return self.client.post("/plan", json=body)

    def stop(self) -> int:
        self.client.close()
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)
        self.reader.join(5)
        return self.process.returncode


def _paths(names) -> list[str]:
    return [str(SCENARIOS / f"{n}.hatp") for n in names]


def _costs(names) -> list[str]:
    return [f"--costs={n}={COSTS[n]}" for n in names if n in COSTS]


@pytest.fixture(scope="module")
def server():
    s = Server(_paths(ALL), *_costs(ALL), "--workers", "2", "--max-request-bytes", "65536")
    try:
        yield s
    finally:
        assert s.stop() == 0


HDDL = [str(ROOT / "tests" / "data" / "ipc2020-feature-tests" / f) for f in ("forall-domain.hddl", "forall.hddl")]


@pytest.fixture(scope="module")
def one_worker():
    s = Server(_paths(PAPER) + HDDL, "--workers", "1")
    try:
        yield s
    finally:
        assert s.stop() == 0


def _cli(command: str, path, *options: str) -> dict:
    paths = [str(p) for p in path] if isinstance(path, list) else [str(path)]
    out = subprocess.run([sys.executable, "cli.py", command, *paths, "--format", "json",
                          *options], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert out.returncode in (0, 1), out.stderr
    return json.loads(out.stdout)


def _plain(plan: dict) -> dict:
    """The plan less what is timing: stats, and each round's time_s."""
    plan = dict(plan)
    plan.pop("stats")
    plan["rounds"] = [{k: v for k, v in r.items() if k != "time_s"} for r in plan["rounds"]]
    return plan


def _with_statements(name: str, statements: list[str], tmp_path: Path) -> Path:
    """The scenario with `statements` at the end of its factdatabase (after its own, as the
    service applies a request's), as a file."""
    text = (SCENARIOS / f"{name}.hatp").read_text()
    start = text.index("factdatabase {")
    end = text.index("\n}\n", start)
    text = text[:end] + "\n" + "\n".join(statements) + text[end:]
    path = tmp_path / f"{name}_{abs(hash(tuple(statements)))}.hatp"
    path.write_text(text)
    return path


# --------------------------------------------------------------------------- the plans

@pytest.mark.parametrize("name", ALL)
def test_every_scenario_plans_as_the_command_line(server, name, tmp_path):
    options = [f"--costs={COSTS[name]}"] if name in COSTS else []
    expected = _cli("solve", SCENARIOS / f"{name}.hatp", *options)
    for _ in range(2):              # the warm program's first request, and a later one
        r = server.plan(domain=name)
        assert r.status_code == 200, r.text
        assert re.fullmatch(r"[0-9a-f]{32}", r.headers["Plan-Id"])
        if name in TIES:
            _assert_tied(r.json(), expected, SCENARIOS / f"{name}.hatp", tmp_path, *options)
        else:
            assert _plain(r.json()) == _plain(expected)


def _assert_tied(got: dict, expected: dict, path: Path, tmp_path: Path, *options: str) -> None:
    """`got` is as good as `expected` and a valid plan of the scenario."""
    for key in ("report", "planner", "optimal", "objective", "cost", "penalties", "question"):
        assert got[key] == expected[key], key
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps(got))
    check = subprocess.run([sys.executable, "cli.py", "validate", str(path), "--plan", str(plan),
                            *options], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert check.returncode == 0, check.stdout + check.stderr


@pytest.mark.parametrize("name", PAPER)
def test_the_procedural_planner_plans_as_the_command_line(server, name):
    """The procedural planner searches the same way on every request: the same plan."""
    expected = _cli("solve", SCENARIOS / f"{name}.hatp", "--planner", "procedural")
    for _ in range(2):
        r = server.plan(domain=name, planner="procedural")
        assert r.status_code == 200, r.text
        assert _plain(r.json()) == _plain(expected)


def test_the_plan_json_follows_the_schema(server):
    import jsonschema
    schema = json.loads((ROOT / "docs" / "plan.schema.json").read_text())
    for name in PAPER:
        jsonschema.validate(server.plan(domain=name).json(), schema)


def test_a_task_and_statements_plan_as_the_command_line_with_them(server, tmp_path):
    statements = ["BLACK_TAPE(HERAKLES_HUMAN).isIn = PINK_TRASHBIN;"]
    path = _with_statements("clean_table_6_1", statements, tmp_path)
    task = "PutInto(BLACK_TAPE, PINK_TRASHBIN)"
    expected = _cli("solve", path, "--task", task)
    json_form = {"entity": "BLACK_TAPE", "agent": "HERAKLES_HUMAN", "attribute": "isIn",
                 "value": "PINK_TRASHBIN"}
    for initial in (statements, [json_form]):
        r = server.plan(domain="clean_table_6_1", task=task, initial=initial)
        assert r.status_code == 200, r.text
        assert _plain(r.json()) == _plain(expected)
        assert r.json()["tasks"][0]["communication"] == "contradiction"


def test_replace_gives_the_whole_state(server, tmp_path):
    """With replace, the domain's statements about dynamic attributes are dropped: here the
    grey tape is nowhere and nobody reaches anything, so no plan exists."""
    r = server.plan(domain="clean_table_6_1", replace=True, initial=[])
    assert r.status_code == 200, r.text
    assert r.json()["report"] == "NO_PLAN" and r.json()["optimal"] is True


def test_options_reach_the_planner(server):
    first = server.plan(domain="clean_table_7", first=True).json()
    assert first["optimal"] is False and first["report"] == "OK"
    off = server.plan(domain="wasted_time", no_rule=["wastedTime"]).json()
    on = server.plan(domain="wasted_time").json()
    assert off["objective"] == [[1, 8]] and on["objective"] == [[1, 9]]


def test_an_hddl_pair_is_served_under_its_problem_s_name(one_worker):
    expected = _cli("solve", HDDL)
    names = [d["name"] for d in one_worker.client.get("/domains").json()]
    assert names == PAPER + ["forall"]
    r = one_worker.plan(domain="forall")
    assert r.status_code == 200, r.text
    assert _plain(r.json()) == _plain(expected)


# --------------------------------------------------------------------------- questions

def test_the_6_2_loop_plan_question_answer_replan(server):
    """The supervisor's loop of the paper's 6.2: the plan is a question; the answer (the
    world block's, as `hatp run`) gives the complete plan, equal to `hatp run`'s."""
    expected = _cli("run", SCENARIOS / "clean_table_6_2.hatp")
    asked = server.plan(domain="clean_table_6_2")
    assert asked.json()["report"] == "QUESTION"
    assert asked.json()["question"] == {"agent": "HERAKLES_HUMAN", "entity": "BLACK_TAPE",
                                        "attribute": "isIn"}
    plan_id = asked.headers["Plan-Id"]
    done = server.client.post("/answer", json={"id": plan_id, "value": "BLUE_TRASHBIN"})
    assert done.status_code == 200, done.text
    assert _plain(done.json()) == _plain(expected)
    # the answer left out: the world block's, as `hatp run`
    again = server.client.post("/answer", json={"id": plan_id})
    assert _plain(again.json()) == _plain(expected)


def test_another_answer_gives_the_plan_for_that_state(server, tmp_path):
    """An answer is myself's and the asked agent's initial value (S12): the plan is the one
    of the scenario with both statements."""
    asked = server.plan(domain="clean_table_6_2")
    r = server.client.post("/answer", json={"id": asked.headers["Plan-Id"], "value": "PINK_TRASHBIN"})
    assert r.status_code == 200, r.text
    path = _with_statements("clean_table_6_2", [
        "BLACK_TAPE(JIDO_ROBOT).isIn = PINK_TRASHBIN;",
        "BLACK_TAPE(HERAKLES_HUMAN).isIn = PINK_TRASHBIN;"], tmp_path)
    expected = _plain(_cli("solve", path))
    got = _plain(r.json())
    rounds = got.pop("rounds")
    assert [x["report"] for x in rounds] == ["QUESTION", "OK"]
    assert rounds[0]["answer"] == "PINK_TRASHBIN"
    expected.pop("rounds")
    assert got == expected


def test_bad_answers(server):
    asked = server.plan(domain="clean_table_6_2")
    plan_id = asked.headers["Plan-Id"]
    r = server.client.post("/answer", json={"id": plan_id, "value": "EXP_ROOM"})
    assert r.status_code == 422
    assert r.json()["error"].startswith("<request>:1:")
    assert "type mismatch" in r.json()["error"]
    r = server.client.post("/answer", json={"id": "0" * 32, "value": "BLUE_TRASHBIN"})
    assert r.status_code == 404 and r.json()["error"].startswith("<request>:1:7: error: no question")
    ok = server.plan(domain="clean_table_6_1")
    r = server.client.post("/answer", json={"id": ok.headers["Plan-Id"], "value": "BLUE_TRASHBIN"})
    assert r.status_code == 404       # an OK plan asked nothing


# --------------------------------------------------------------------------- bad requests

BAD = [
    # (body as sent, status, the error line)
    (b'{"domain": "clean_table_6_1"', 400, "<request>:1:29: error: not a JSON request: Expecting ',' delimiter"),
    (b'[1, 2]', 422, "<request>:1:1: error: expected a JSON object"),
    (b'{"domain": "nowhere"}', 404, "<request>:1:12: error: unknown domain 'nowhere': loaded: "),
    (b'{"domain": "clean_table_6_1", "colour": 1}', 422, "<request>:1:31: error: unknown field 'colour'"),
    (b'{"planner": "asp"}', 422, "<request>:1:1: error: missing field 'domain'"),
    (b'{"domain": "clean_table_6_1",\n "max_steps": "many"}', 422, "<request>:2:15: error: max_steps: input should be a valid integer"),
    (b'{"domain": "clean_table_6_1", "time_limit": 100000}', 422, "<request>:1:45: error: time_limit 100000.0 is above this server's limit"),
    (b'{"domain": "clean_table_6_1", "no_rule": ["wastedTime"]}', 422, "<request>:1:43: error: 'wastedTime' is not a social rule of the domain; it declares: none"),
    (b'{"domain": "clean_table_6_1", "task": "PutInto(BLACK_TAPE, MOON)"}', 422, "<request>:1:60: error: unknown name MOON"),
    (b'{"domain": "clean_table_6_1", "task": "Fly(BLACK_TAPE)"}', 422, "<request>:1:40: error: "),
    (b'{"domain": "clean_table_6_1", "initial": ["GREY_TAPE.isOn = MOON;"]}', 422, "<request>:1:44: error: undeclared object MOON"),
    (b'{"domain": "clean_table_6_1", "initial": ["GREY_TAPE.isOn = 3;"]}', 422, "<request>:1:44: error: type mismatch: isOn holds an entity (Table), got a number"),
    (b'{"domain": "clean_table_6_1", "initial": ["GREY_TAPE.isOn = EXP_TABLE;",\n  "GREY_TAPE.colour = 3;"]}', 422, "<request>:2:4: error: undeclared attribute colour of GameArtifact (GREY_TAPE)"),
    (b'{"domain": "clean_table_6_1", "initial": ["GREY_TAPE.isOn = EXP_TABLE;\\nGREY_TAPE.isOn ="]}', 422, "<request>:1:89: error: unexpected end of the statements"),
    (b'{"domain": "clean_table_6_1", "initial": ["HUMAN2 = new Agent;"]}', 422, "<request>:1:44: error: expected an initial statement (E.a = v;), not a declaration"),
    (b'{"domain": "clean_table_6_1", "initial": [{"entity": "GREY_TAPE", "attribute": "isOn", "value": "A; B.c = D"}]}', 422, "<request>:1:97: error: 'A; B.c = D' is not a value"),
    (b'{"domain": "clean_table_6_1", "initial": [{"entity": "GREY_TAPE", "attribute": "isOn", "value": 1.5}]}', 422, "<request>:1:43: error: type mismatch: isOn holds an entity (Table), got a number"),
    (b'{"domain": "clean_table_6_1", "initial": [{"entity": "GREY_TAPE", "attribute": "isIn", "op": "<<=", "value": "PINK_TRASHBIN"}]}', 422, "<request>:1:43: error: GREY_TAPE.isIn is not a set: expected '=' instead of '<<='"),
    (b'{"domain": "clean_table_6_1", "initial": ["BLACK_TAPE(JIDO_ROBOT).isIn = known;"]}', 422, "<request>:1:44: error: 'known' is only for agents other than myself"),
    (b'{"domain": "clean_table_6_1", "initial": [{"entity": "GREY_TAPE", "colour": "red"}]}', 422, "<request>:1:67: error: unknown field 'colour'"),
    (b'{"domain": "clean_table_6_1", "initial": [{"entity": 7}]}', 422, "<request>:1:54: error: initial.0.entity: input should be a valid string"),
    (b'{"domain": "clean_table_6_1", "max_depth": 1e400}', 422, "<request>:1:44: error: number 1e400 is too large"),
    (b'{"domain": "clean_table_6_1", "max_depth": NaN}', 400, "<request>:1:1: error: not a JSON request: NaN is not a JSON number"),
    (b'{"domain": "clean_table_6_1", "initial": [{"entity": "GREY_TAPE", "attribute": "isOn", "value": 10000000000000000000000}]}', 422, "<request>:1:43: error: type mismatch: isOn holds an entity (Table), got a number"),
]


@pytest.mark.parametrize("body, status, line", BAD, ids=[str(i) for i in range(len(BAD))])
def test_a_bad_request_is_a_4xx_with_the_positioned_line(server, body, status, line):
    r = server.client.post("/plan", content=body, headers={"content-type": "application/json"})
    assert r.status_code == status, r.text
    assert r.json()["error"].startswith(line), r.json()["error"]
    assert server.client.get("/health").json()["status"] == "ok"


def test_a_statement_error_is_the_one_hatp_check_gives(server, tmp_path):
    """The message of a refused statement is `hatp check`'s for the same statement in the
    scenario, at the statement's place in the request."""
    for statement in ["GREY_TAPE.isOn = 3;", "BLACK_TAPE(JIDO_ROBOT).isIn = known;",
                      "GREY_TAPE.isReachableBy = EXP_TABLE;", "PINK_TRASHBIN.isIn = BLUE_TRASHBIN;"]:
        path = _with_statements("clean_table_6_1", [statement], tmp_path)
        check = subprocess.run([sys.executable, "cli.py", "check", str(path)], cwd=ROOT,
                               capture_output=True, text=True, timeout=120)
        assert check.returncode == 2
        message = check.stderr.strip().split(": error: ", 1)[1]
        r = server.plan(domain="clean_table_6_1", initial=[statement])
        assert r.status_code == 422
        assert r.json()["error"].split(": error: ", 1)[1] == message


def test_the_request_size_is_bounded(server):
    body = json.dumps({"domain": "clean_table_6_1", "initial": ["GREY_TAPE.isOn = EXP_TABLE;"] * 3000})
    assert len(body) > 65536
    r = server.client.post("/plan", content=body.encode(), headers={"content-type": "application/json"})
    assert r.status_code == 413 and "at most 65536" in r.json()["error"]
    assert server.plan(domain="clean_table_6_1").status_code == 200


def test_statements_in_process():
    """parse_initial_statements: the statements' places in their text; what is not an
    initial statement is refused at its place."""
    from translator.errors import HatpError
    from translator.frontend.load import load_scenario
    from translator.frontend.parser import parse_initial_statements
    domain, _ = load_scenario((str(SCENARIOS / "clean_table_6_1.hatp"),))
    ivs = parse_initial_statements("GREY_TAPE.isOn = NULL;\n  BLACK_TAPE(myself).isIn = unknown;",
                                   "<s>", domain)
    assert [(iv.entity, iv.attr, iv.agent, iv.pos.line, iv.pos.col) for iv in ivs] == [
        ("GREY_TAPE", "isOn", None, 1, 1), ("BLACK_TAPE", "isIn", "JIDO_ROBOT", 2, 3)]
    for text, place, words in [
            ("GREY_TAPE.isOn = NULL;\ndefine entityType Moon;", (2, 1), "not a declaration"),
            ("GREY_TAPE.isOn = NULL; } HTN { }", (1, 24), "unexpected '}'"),
            ('JIDO_ROBOT.type = "{"; // }\n/* { */ GREY_TAPE.isOn = NULL; {', (2, 32), "unexpected '{'"),
            ("GREY_TAPE.isOn = ", (1, 18), "unexpected end of the statements"),
            ('JIDO_ROBOT.type = "robot', (1, 19), "unterminated string")]:
        with pytest.raises(HatpError) as err:
            parse_initial_statements(text, "<s>", domain)
        assert (err.value.pos.line, err.value.pos.col) == place and words in err.value.message, text


def test_a_place_after_escapes_in_the_body_is_the_body_s(server):
    """A statement's error is placed at its character in the body as sent, past JSON escapes
    (a \\u escape is one character of the statement and six of the body)."""
    body = '{"domain": "clean_table_6_1", "initial": ["JIDO_ROBOT.type = \\"r\\u00f6bot\\";\\n  GREY_TAPE.isOn = MOON;"]}'
    r = server.client.post("/plan", content=body.encode(), headers={"content-type": "application/json"})
    assert r.status_code == 422
    assert r.json()["error"] == f"<request>:1:{body.index('GREY_TAPE') + 1}: error: undeclared object MOON"


# --------------------------------------------------------------------------- the other pages

def test_health_domains_and_openapi(server):
    health = server.client.get("/health").json()
    assert health["status"] == "ok" and health["workers"] == 2 and health["domains"] == ALL
    domains = {d["name"]: d for d in server.client.get("/domains").json()}
    assert set(domains) == set(ALL)
    d = domains["clean_table_6_1"]
    assert d["myself"] == "JIDO_ROBOT" and d["agents"] == ["JIDO_ROBOT", "HERAKLES_HUMAN"]
    assert "BLACK_TAPE.isIn" in d["dynamic"] and "JIDO_ROBOT.isInRoom" in d["static"]
    assert {"name": "PutInto", "parameters": ["GameArtifact O", "Container C"], "kind": "method"} in d["tasks"]
    api = server.client.get("/openapi.json").json()
    assert {"/plan", "/answer", "/health", "/domains"} <= set(api["paths"])
    body = api["paths"]["/plan"]["post"]["requestBody"]["content"]["application/json"]["schema"]
    assert {"domain", "task", "initial", "planner", "first", "time_limit", "no_rule"} <= set(body["properties"])


def test_it_listens_on_localhost_by_default(server):
    assert any("listening on http://127.0.0.1:" in line for line in server.lines)


# --------------------------------------------------------------------------- isolation

def test_interleaved_states_on_one_worker(one_worker, tmp_path):
    """Two states, and a question answered, interleaved on one worker: each answer is the
    command line's on its own state, so no request sees another's externals or answers."""
    a = ["BLACK_TAPE(HERAKLES_HUMAN).isIn = PINK_TRASHBIN;"]
    b = ["GREY_TAPE.isReachableBy <<= HERAKLES_HUMAN;", "BLACK_TAPE(HERAKLES_HUMAN).isIn = unknown;"]
    expected = {name: _plain(_cli("solve", _with_statements("clean_table_6_1", s, tmp_path)))
                for name, s in (("a", a), ("b", b))}
    assert expected["a"] != expected["b"]
    question = _plain(_cli("solve", SCENARIOS / "clean_table_6_2.hatp"))
    for _ in range(3):
        for name, s in (("a", a), ("b", b)):
            r = one_worker.plan(domain="clean_table_6_1", initial=s)
            assert _plain(r.json()) == expected[name]
        asked = one_worker.plan(domain="clean_table_6_2")
        assert _plain(asked.json()) == question
        answered = one_worker.client.post("/answer", json={"id": asked.headers["Plan-Id"]})
        assert answered.json()["report"] == "OK"
    assert one_worker.client.get("/health").json()["served"] >= 12


# --------------------------------------------------------------------------- concurrency, SIGTERM

def _hard_scenario(tmp_path: Path) -> Path:
    """A clean-table of 8 unordered tapes: its optimum takes far longer than the 3 s a
    request gives it here."""
    sys.path.insert(0, str(ROOT))
    from bench.generate import clean_table
    path = tmp_path / "hard.hatp"
    path.write_text(clean_table(8, 2, 7, roots="unordered"))
    return path


def test_a_long_request_blocks_neither_health_nor_others_and_sigterm_finishes_it(tmp_path):
    hard = _hard_scenario(tmp_path)
    s = Server([str(hard), str(SCENARIOS / "clean_table_6_1.hatp")], "--workers", "2",
               "--max-time-limit", "10")
    try:
        long_reply: dict = {}

        def long_request():
            with httpx.Client(base_url=s.url, timeout=60) as c:
                r = c.post("/plan", json={"domain": "hard", "time_limit": 3})
                long_reply.update(status=r.status_code, body=r.json())

        thread = threading.Thread(target=long_request)
        thread.start()
        for _ in range(100):                # until the long request holds a worker
            if s.client.get("/health").json()["busy"] == 1:
                break
            time.sleep(0.1)
        assert s.client.get("/health").json()["busy"] == 1
        other = s.plan(domain="clean_table_6_1")
        assert other.status_code == 200 and other.json()["report"] == "OK"
        assert thread.is_alive()            # answered while the long request still runs
        s.process.send_signal(signal.SIGTERM)     # while the long request is in flight
        thread.join(30)
        assert long_reply["status"] == 200
        assert long_reply["body"]["optimal"] is False       # stopped by its time limit
        assert s.process.wait(30) == 0
        with pytest.raises(httpx.TransportError):
            httpx.get(s.url + "/health", timeout=2)
    finally:
        s.stop()


def test_without_the_serve_extra_it_says_what_to_install():
    code = ("import sys; sys.modules['fastapi'] = None; "
            "sys.argv = ['cli.py', 'serve', 'scenarios/clean_table_6_1.hatp']; "
            "import cli; cli.main()")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert "python3 -m pip install 'hatp-asp[serve]'" in out.stderr


def _workers_of(pid: int) -> list[int]:
    """The worker processes among the server's children: the ones multiprocessing spawned
    (its resource tracker is started otherwise)."""
    children = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        children += [int(c) for c in (task / "children").read_text().split()]
    return [c for c in children if b"spawn_main" in Path(f"/proc/{c}/cmdline").read_bytes()]


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux's /proc to find the worker")
def test_a_worker_that_dies_is_replaced(one_worker):
    """A worker killed between requests: the request that finds it gone is a 500 with the
    error line, the server starts another worker, and the next request is planned."""
    (worker,) = _workers_of(one_worker.process.pid)
    os.kill(worker, signal.SIGKILL)
    r = one_worker.plan(domain="clean_table_6_1")
    assert r.status_code == 500
    assert r.json()["error"].startswith("<request>:1:1: error: the worker planning this request stopped")
    r = one_worker.plan(domain="clean_table_6_1")
    assert r.status_code == 200 and r.json()["report"] == "OK"
    (new,) = _workers_of(one_worker.process.pid)
    assert new != worker


def test_an_address_in_use_is_one_error_line():
    import socket
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        out = subprocess.run([sys.executable, "cli.py", "serve", str(SCENARIOS / "clean_table_6_1.hatp"),
                              "--port", str(port)], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 2
    assert out.stderr.strip() == f"Error: cannot listen on 127.0.0.1:{port}: Address already in use"


def test_the_connections_are_without_nagle_s_delay():
    """asyncio sets TCP_NODELAY on the connections of a listening socket whose protocol is
    IPPROTO_TCP only (a socket made with protocol 0 gets none, and each response of a
    kept-alive connection then waits for the client's delayed acknowledgement)."""
    import socket
    from translator.service.app import listening_socket
    with listening_socket("127.0.0.1", 0) as sock:
        assert sock.proto == socket.IPPROTO_TCP
        with socket.create_connection(sock.getsockname()):
            conn, _ = sock.accept()
            with conn:
                assert conn.proto == socket.IPPROTO_TCP


# --------------------------------------------------------------------------- contingent trees

def _no_stats(data):
    """A JSON value less every plan's `stats` (timings), at any depth."""
    if isinstance(data, dict):
        return {k: _no_stats(v) for k, v in data.items() if k != "stats"}
    if isinstance(data, list):
        return [_no_stats(v) for v in data]
    return data


@pytest.mark.parametrize("planner", ["asp", "procedural"])
def test_contingent_plans_as_the_command_line_in_process(planner):
    """POST /plan with contingent: the JSON of `solve --contingent --format json`, in the
    warm program, which serves a plain request afterwards as before."""
    from translator.service.worker import Planner
    path = SCENARIOS / "clean_table_6_2.hatp"
    planning = Planner({"clean_table_6_2": ((str(path),), None)}, 60.0)
    expected = _no_stats(_cli("solve", path, "--contingent", "--planner", planner))
    for _ in range(2):          # the second in the warm program
        status, text, context = planning.plan(json.dumps(
            {"domain": "clean_table_6_2", "planner": planner, "contingent": True}).encode())
        assert status == 200 and context is None
        assert _no_stats(json.loads(text)) == expected
    status, text, _ = planning.plan(json.dumps({"domain": "clean_table_6_2", "planner": planner}).encode())
    assert json.loads(text)["report"] == "QUESTION"
    status, text, _ = planning.plan(json.dumps(
        {"domain": "clean_table_6_2", "planner": planner, "contingent": True,
         "max_questions": 1}).encode())
    assert _no_stats(json.loads(text)) == expected


@pytest.mark.parametrize("body, line, col, words", [
    ('{"domain": "clean_table_6_2", "contingent": true, "max_questions": 0}', 1, 68, "max_questions"),
    ('{"domain": "clean_table_6_2", "max_questions": 2}', 1, 48, "max_questions needs contingent"),
    ('{"domain": "clean_table_6_2", "contingent": true,\n "first": true}', 2, 11, "first gives a first result"),
])
def test_bad_contingent_requests_are_positioned(body, line, col, words):
    from translator.service.worker import Planner
    planning = Planner({"clean_table_6_2": ((str(SCENARIOS / "clean_table_6_2.hatp"),), None)}, 60.0)
    status, text, _ = planning.plan(body.encode())
    assert status == 422
    error = json.loads(text)["error"]
    assert error.startswith(f"<request>:{line}:{col}: error: ") and words in error, error


def test_contingent_over_http(one_worker):
    r = one_worker.plan(domain="clean_table_6_2", contingent=True)
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["contingent"] is True
    assert [b["answer"] for b in data["branches"]] == ["NULL", "PINK_TRASHBIN", "BLUE_TRASHBIN"]
    # a tree leaves no question open: /answer does not know its id
    again = one_worker.client.post("/answer", json={"id": r.headers["Plan-Id"]})
    assert again.status_code == 404, again.text
