"""Load on the planning service (`hatp serve`, docs/service.md), beside one process per plan.

    python bench/serve_load.py [--clients 4] [--seconds 20] [--workers 2] [--write]
                               [--warm-compare]

Starts `cli.py serve` on the paper's scenarios (6.1, 6.2, 7) on a free port of 127.0.0.1 and
runs, one after the other, N concurrent clients for a fixed time each:

- `asp`: POST /plan with the ASP planner, the scenario and the state changed at each request
  (each client goes round the scenarios and, per scenario, round STATES: the robot's and the
  human's beliefs about the tapes); then the same with one client for half the time, the
  service's own latency without a wait for a free worker;
- `procedural`: the same with the procedural planner;
- `answer`: the supervisor's loop of 6.2 under other states: plan (a question), then
  POST /answer; the answers' latency is what is counted;
- `cli`: the same requests as `asp`, each as one process, `python3 cli.py solve --format
  json` on a scenario file with the state's statements, N at a time.

Before the timed runs every state is requested once (the first request of a state grounds its
program: that time is reported as `first request`). Latency is the client's, from sending
the request to the whole answer read. `--write` puts the table into bench/RESULTS.md under
its own heading (the command, the commit, the machine and its load); other sections of the
file are kept. `--warm-compare` also measures, in this process, the two ways of keeping a
program warm across states (docs/service.md, "Warm programs").
"""

from __future__ import annotations

import argparse
import dataclasses
import http.client
import json
import os
import platform
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
SCENARIOS = {"clean_table_6_1": ROOT / "scenarios" / "clean_table_6_1.hatp",
             "clean_table_6_2": ROOT / "scenarios" / "clean_table_6_2.hatp",
             "clean_table_7": ROOT / "scenarios" / "clean_table_7.hatp"}
# the states a request may carry, per scenario: the statements after the scenario's own
STATES = {
    "clean_table_6_1": [
        [],
        ["BLACK_TAPE(HERAKLES_HUMAN).isIn = PINK_TRASHBIN;"],
        ["BLACK_TAPE(HERAKLES_HUMAN).isIn = BLUE_TRASHBIN;"],
        ["GREY_TAPE(HERAKLES_HUMAN).isOn = NULL;"],
        ["BLACK_TAPE(HERAKLES_HUMAN).isIn = BLUE_TRASHBIN;", "GREY_TAPE(HERAKLES_HUMAN).isOn = unknown;"],
    ],
    "clean_table_6_2": [
        [],
        ["GREY_TAPE(HERAKLES_HUMAN).isOn = unknown;"],
        ["BLACK_TAPE(JIDO_ROBOT).isIn = BLUE_TRASHBIN;", "BLACK_TAPE(HERAKLES_HUMAN).isIn = BLUE_TRASHBIN;"],
        ["BLACK_TAPE(JIDO_ROBOT).isIn = BLUE_TRASHBIN;", "BLACK_TAPE(HERAKLES_HUMAN).isIn = PINK_TRASHBIN;"],
    ],
    "clean_table_7": [
        [],
        ["GREY_TAPE(HERAKLES_HUMAN).isBehind = BOX2;"],
        ["GREY_TAPE(HERAKLES_HUMAN).isBehind = NULL;"],
    ],
}
# the 6.2 states whose plan is a question (for the answer runs): the robot does not know
# where the black tape is in each
QUESTION_STATES = [[], ["GREY_TAPE(HERAKLES_HUMAN).isOn = unknown;"]]
HEADING = "## Planning service: bench/serve_load.py"


def requests_cycle() -> list[tuple[str, list[str]]]:
    """(scenario, statements), going round the scenarios, each round its next state."""
    out = []
    for i in range(max(len(s) for s in STATES.values())):
        for name, states in STATES.items():
            if i < len(states):
                out.append((name, states[i]))
    return out


def start_server(workers: int):
    cmd = [sys.executable, "cli.py", "serve", *map(str, SCENARIOS.values()), "--port", "0",
           "--workers", str(workers)]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    for line in proc.stderr:
        m = re.search(r"listening on (http://127\.0\.0\.1:\d+)", line)
        if m:
            threading.Thread(target=lambda: [None for _ in proc.stderr], daemon=True).start()
            return proc, m.group(1)
    proc.wait()
    raise SystemExit("the server did not start")


class Client:
    """One kept-alive connection with the standard library's http.client: its cost per
    request is a fraction of a millisecond (httpx's was about 10 ms more on this machine),
    so that the latencies are the service's."""

    def __init__(self, url: str):
        host, port = url.removeprefix("http://").split(":")
        self.conn = http.client.HTTPConnection(host, int(port), timeout=120)

    def post(self, path: str, body: dict) -> tuple[int, dict, dict]:
        for attempt in (1, 2):
            try:
                self.conn.request("POST", path, body=json.dumps(body).encode(),
                                  headers={"content-type": "application/json"})
                r = self.conn.getresponse()
                break
            except (http.client.RemoteDisconnected, ConnectionError):
                # the server closes a connection kept idle past its keep-alive time (5 s:
                # between the runs): once more on a new one
                self.conn.close()
                if attempt == 2:
                    raise
        data = json.loads(r.read())
        if r.status != 200:
            raise SystemExit(f"{path} {body}: {r.status} {data}")
        return r.status, dict(r.getheaders()), data

    def close(self) -> None:
        self.conn.close()


def run_clients(n: int, seconds: float, one) -> list[float]:
    """n threads calling one(client_index, request_number) until the time is up; latencies."""
    latencies: list[float] = []
    lock = threading.Lock()
    stop = time.perf_counter() + seconds

    failed: list[BaseException] = []

    def client(i: int) -> None:
        k = i
        try:
            while time.perf_counter() < stop:
                t = one(i, k)
                k += n
                with lock:
                    latencies.append(t)
        except BaseException as err:        # a client lost would make the run lighter
            failed.append(err)

    threads = [threading.Thread(target=client, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if failed:
        raise SystemExit(f"a client failed: {failed[0]!r}")
    return latencies


def summary(label: str, latencies: list[float], seconds: float) -> dict:
    xs = sorted(latencies)
    p = lambda q: xs[min(len(xs) - 1, int(q * len(xs)))] * 1000 if xs else float("nan")
    return {"run": label, "requests": len(xs), "p50_ms": p(0.50), "p99_ms": p(0.99),
            "per_s": len(xs) / seconds}


def scenario_file(name: str, statements: list[str], directory: str) -> str:
    text = SCENARIOS[name].read_text()
    start = text.index("factdatabase {")
    end = text.index("\n}\n", start)
    path = os.path.join(directory, f"{name}_{len(os.listdir(directory))}.hatp")
    with open(path, "w") as fh:
        fh.write(text[:end] + "\n" + "\n".join(statements) + text[end:])
    return path


def warm_compare() -> list[str]:
    """The two ways of serving many states from one ground program, in this process: (a) one
    program whose initial values are externals for every value each dynamic variable may
    take (AspSession's variants, as the belief sweep), against (b) one program per state, ground
    on its first request and solved again on the later ones. Per scenario: the first
    grounding and solve, and the median of 10 later solves."""
    from translator.asp.solve import AspSession
    from translator.frontend.load import load_scenario
    from translator.model import KNOWN, UNKNOWN, InitialValue
    from translator.options import PlanOptions
    from contextlib import redirect_stderr
    import io
    rows = ["| scenario | (a) externals: variants | first ground + solve | later solve (median) "
            "| (b) a program per state: first ground + solve | later solve (median) |",
            "| --- | --- | --- | --- | --- | --- |"]
    for name, path in SCENARIOS.items():
        d, _ = load_scenario((str(path),))
        holders = [d.myself] + [a for a in d.agents if a != d.myself]
        variants = [d]
        for o in d.objects:
            for a in d.attributes_of(o.type):
                if a.static:
                    continue
                if a.value_type == "bool":
                    values = [True, False, None]
                elif a.value_type in ("int", "number", "string"):
                    values = [None]
                else:
                    values = [x.name for x in (d.objects if a.value_type == "Entity"
                                               else d.objects_of(a.value_type))] + [None]
                for h in holders:
                    for v in values + [UNKNOWN] + ([KNOWN] if h != d.myself else []):
                        if a.is_set and v not in (UNKNOWN, KNOWN):
                            iv = (InitialValue(o.name, a.name, h, "<<=", v) if v is not None
                                  else InitialValue(o.name, a.name, h, "=", UNKNOWN))
                        else:
                            iv = InitialValue(o.name, a.name, h, "=", v)
                        variants.append(dataclasses.replace(d, initial=d.initial + (iv,)))
        opts = PlanOptions()
        with redirect_stderr(io.StringIO()):
            t0 = time.perf_counter()
            s = AspSession(d, opts, tuple(variants))
            s.select(0)
            s.solve()
            first_a = time.perf_counter() - t0
            later_a = []
            for _ in range(10):
                t0 = time.perf_counter()
                s.select(0)
                s.solve()
                later_a.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            p = AspSession(d, opts)
            p.solve()
            first_b = time.perf_counter() - t0
            later_b = []
            for _ in range(10):
                t0 = time.perf_counter()
                p.solve()
                later_b.append(time.perf_counter() - t0)
        rows.append(f"| {name} | {len(variants)} variants | {first_a * 1000:.0f} ms | "
                    f"{statistics.median(later_a) * 1000:.1f} ms | {first_b * 1000:.0f} ms | "
                    f"{statistics.median(later_b) * 1000:.1f} ms |")
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--clients", type=int, default=4)
    ap.add_argument("--seconds", type=float, default=20.0, help="per run")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--write", action="store_true", help="write the table into bench/RESULTS.md")
    ap.add_argument("--warm-compare", action="store_true")
    args = ap.parse_args(argv)

    load_before = os.getloadavg()
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    proc, url = start_server(args.workers)
    rows = []
    try:
        cycle = requests_cycle()
        clients = [Client(url) for _ in range(args.clients)]

        def plan(i, k, planner="asp"):
            name, statements = cycle[k % len(cycle)]
            t0 = time.perf_counter()
            clients[i].post("/plan", {"domain": name, "initial": statements, "planner": planner})
            return time.perf_counter() - t0

        for planner, what in (("asp", ", which grounds its program"), ("procedural", "")):
            first = [plan(0, k, planner) for k in range(len(cycle))]
            rows.append({"run": f"{planner}: the first request of each state{what}, one client (p99: the slowest)",
                         "requests": len(first), "p50_ms": statistics.median(first) * 1000,
                         "p99_ms": max(first) * 1000, "per_s": float("nan")})
        # untimed: every state through every worker (a free worker without the program
        # grounds it), as the timed run's clients will send them
        warm = [threading.Thread(target=lambda i=i: [plan(i, k) for k in range(i, 2 * args.workers * len(cycle), args.clients)])
                for i in range(args.clients)]
        for t in warm:
            t.start()
        for t in warm:
            t.join()
        by_name: dict[str, list[float]] = {}

        def plan_noted(i, k):
            t = plan(i, k)
            by_name.setdefault(cycle[k % len(cycle)][0], []).append(t)
            return t

        lat = run_clients(args.clients, args.seconds, plan_noted)
        rows.append(summary(f"asp, {args.clients} clients, state changed at each request", lat, args.seconds))
        for name, xs in sorted(by_name.items()):
            rows.append(summary(f"  of which {name}", xs, args.seconds))
        # one client: the service's own time, without waiting for a free worker
        lat = run_clients(1, args.seconds / 2, plan)
        rows.append(summary("asp, 1 client (no wait for a worker)", lat, args.seconds / 2))
        lat = run_clients(args.clients, args.seconds, lambda i, k: plan(i, k, "procedural"))
        rows.append(summary(f"procedural, {args.clients} clients", lat, args.seconds))

        def answer(i, k):
            statements = QUESTION_STATES[k % len(QUESTION_STATES)]
            _, headers, asked = clients[i].post("/plan", {"domain": "clean_table_6_2", "initial": statements})
            assert asked["report"] == "QUESTION", asked
            t0 = time.perf_counter()
            _, _, done = clients[i].post("/answer", {"id": headers["plan-id"]})
            assert done["report"] == "OK", done
            return time.perf_counter() - t0

        lat = run_clients(args.clients, args.seconds, answer)
        rows.append(summary(f"/answer (6.2), {args.clients} clients", lat, args.seconds))
        for c in clients:
            c.close()
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(60)

    with tempfile.TemporaryDirectory(prefix="hatp-serve-load-") as tmp:
        files = [scenario_file(name, statements, tmp) for name, statements in requests_cycle()]

        def cli(i, k):
            t0 = time.perf_counter()
            out = subprocess.run([sys.executable, "cli.py", "solve", files[k % len(files)], "--format", "json"],
                                 cwd=ROOT, capture_output=True, text=True)
            assert out.returncode in (0, 1), out.stderr
            json.loads(out.stdout)
            return time.perf_counter() - t0

        lat = run_clients(args.clients, args.seconds, cli)
        rows.append(summary(f"one process per plan (cli.py solve, asp), {args.clients} at a time", lat, args.seconds))
    load_after = os.getloadavg()

    table = ["| run | requests | p50 | p99 | per second |", "| --- | --- | --- | --- | --- |"]
    for r in rows:
        per_s = "" if r["per_s"] != r["per_s"] else f"{r['per_s']:.1f}"
        table.append(f"| {r['run']} | {r['requests']} | {r['p50_ms']:.1f} ms | {r['p99_ms']:.1f} ms | {per_s} |")
    asp = next(r for r in rows if r["run"].startswith("asp, "))
    cli_row = rows[-1]
    ratio = asp["per_s"] / cli_row["per_s"] if cli_row["per_s"] else float("inf")
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip() or "unknown"
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                           capture_output=True, text=True).stdout.strip()
    lines = [HEADING, "",
             f"`python3 bench/serve_load.py --clients {args.clients} --seconds {args.seconds:g} "
             f"--workers {args.workers}{' --warm-compare' if args.warm_compare else ''} --write`, "
             f"commit {commit}{' (with uncommitted changes)' if dirty else ''}, {started}; "
             f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
             f"load average {load_before[0]:.2f} before, {load_after[0]:.2f} after (the machine "
             f"is shared: the load is other work's as well as this run's).", "",
             f"States: {len(requests_cycle())} (scenario, statements) pairs, the next at each request; "
             f"latency on the client, from the request sent to the answer read. The server "
             f"ran {args.workers} worker processes; the clients, the server and the command "
             f"lines share the same {os.cpu_count()} cores.", ""] + table + [
             "", f"Throughput of the service (asp) over one process per plan: {ratio:.1f} times.", ""]
    if args.warm_compare:
        lines += ["Warm programs, in one process (`--warm-compare`; docs/service.md):", ""]
        lines += warm_compare() + [""]
    text = "\n".join(lines)
    print(text)
    if args.write:
        path = ROOT / "bench" / "RESULTS.md"
        old = path.read_text() if path.exists() else "# Benchmark results\n\n"
        if HEADING in old:           # this section replaced, the others kept as they are
            before, rest = old.split(HEADING, 1)
            at = rest.find("\n## ")
            after = rest[at + 1:] if at >= 0 else ""
            new = before + text + ("\n\n" + after if after else "")
        else:
            new = old.rstrip("\n") + "\n\n" + text
        path.write_text(new.rstrip("\n") + "\n")
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
