"""A planning worker: the loaded domains and their warm programs, one request at a time.

A worker process (`main`) gets its jobs from the server process over a pipe; `Planner` is
the same work without a process (the tests and the benchmark use it in process too).

Warm programs (docs/service.md, "Warm programs"): the ASP planner keeps one ground program
(`AspSession`) per distinct request (domain, task, statements, grounding options), grounded on
its first use and re-solved on every later one; the least recently used is dropped past
`cache_size`. The answer to a question is an external of that program (`AspSession.answer`,
as `hatp run`), and the answers are switched off again before the program serves another
request, so no request sees another's state. The procedural planner grounds nothing: it
plans on the request's model, which is kept the same way.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import signal
import time
from collections import OrderedDict
from typing import Any, Optional

from ..errors import HatpError
from ..model import Domain
from ..options import PlanOptions
from .request import (REQUEST, AnswerRequest, PlanRequest, RequestError, Statements,
                      _string_offsets, answer_value, read)

DEFAULT_CACHE_SIZE = 32
# the longest a worker's first solve of a domain takes at start (warm_up)
WARM_UP_SECONDS = 2.0


class _Discard(io.TextIOBase):
    """A text stream that keeps nothing."""
    def write(self, text: str) -> int:
        return len(text)


_DEVNULL = _Discard()


@dataclasses.dataclass
class _Program:
    """One request's model, and the ASP program ground for it (None until the ASP planner
    is asked for it)."""
    domain: Domain
    session: Any = None


class Planner:
    """The domains of one worker and its warm programs."""

    def __init__(self, domains: dict[str, tuple[tuple[str, ...], Optional[str]]],
                 max_time_limit: float, cache_size: int = DEFAULT_CACHE_SIZE):
        from ..frontend.load import load_scenario
        self.bases: dict[str, Domain] = {}
        for name, (paths, costs) in domains.items():
            self.bases[name] = load_scenario(paths, costs=costs)[0]
        self.max_time_limit = max_time_limit
        self.cache_size = cache_size
        self.programs: "OrderedDict[tuple, _Program]" = OrderedDict()

    def warm_up(self) -> None:
        """Ground every domain's program for its own state and solve it once, so that the
        first request of that state finds it warm. The solve gets a few seconds at most: a
        hard domain would otherwise hold the start for the server's whole time limit, and
        the program keeps what it ground (the time limit is no part of a program's key)."""
        limit = min(self.max_time_limit, WARM_UP_SECONDS)
        for name in self.bases:
            self.plan(json.dumps({"domain": name, "time_limit": limit}).encode())

    # ------------------------------------------------------------------ requests

    def plan(self, body: bytes) -> tuple[int, str, Optional[dict]]:
        """POST /plan: (status, JSON text, the context an answer to its question needs)."""
        try:
            request, located = read(body, PlanRequest)
            program, options = self._program(request, located)
            if request.contingent or request.max_questions is not None:
                return self._contingent(program, request, located, options)
            started = time.perf_counter()
            result = self._solve(program, request, options, [])
        except RequestError as err:
            return err.status, json.dumps({"error": err.text}), None
        entry = _round_entry(1, result, time.perf_counter() - started)
        return self._reply(result, body, [], [entry], with_rounds=False)

    def answer(self, body: bytes, context: dict) -> tuple[int, str, Optional[dict]]:
        """POST /answer: the question's request planned again with the answers so far and
        this one (S12), in the program that asked; the result carries the rounds so far, as
        `hatp run` reports them."""
        from ..plan import value_to_json
        try:
            answer, located = read(body, AnswerRequest)
            request, req_located = read(context["request"], PlanRequest)
            program, options = self._program(request, req_located)
            question = context["question"]
            value = self._answer_value(program.domain, question, answer, located)
            told = context["told"] + [(question["entity"], question["attribute"], value,
                                       question["agent"])]
            started = time.perf_counter()
            result = self._solve(program, request, options, told)
        except RequestError as err:
            return err.status, json.dumps({"error": err.text}), None
        rounds = [dict(r) for r in context["rounds"]]
        rounds[-1]["answer"] = value_to_json(value)
        rounds.append(_round_entry(len(rounds) + 1, result, time.perf_counter() - started))
        return self._reply(result, context["request"], told, rounds, with_rounds=True)

    def _contingent(self, program: _Program, request: PlanRequest, located,
                    options: PlanOptions) -> tuple[int, str, Optional[dict]]:
        """POST /plan with `contingent`: the JSON of `hatp solve --contingent --format json`,
        planned in the request's warm program (its answers taken back afterwards); a tree has
        no question left for /answer."""
        from ..contingent import MAX_QUESTIONS_DEFAULT, plan_tree, tree_json
        if not request.contingent:
            raise RequestError(422, *located.places[("max_questions",)],
                               "max_questions needs contingent: true")
        if request.first:
            raise RequestError(422, *located.places[("first",)],
                               "contingent plans where the optimal result is a question; "
                               "first gives a first result, not the optimal one")
        limit = MAX_QUESTIONS_DEFAULT if request.max_questions is None else request.max_questions
        with contextlib.redirect_stderr(_DEVNULL):
            session = None
            if request.planner == "asp":
                from ..asp.solve import AspSession
                session = program.session
                if session is None:
                    session = program.session = AspSession(program.domain, options)
                else:
                    _reset(session)
                session.options = options
            try:
                tree = plan_tree(program.domain, request.planner, options, limit, session=session)
            except HatpError as err:
                raise RequestError(422, *located.places[()], err.message) from None
            finally:
                if session is not None:
                    session.forget_answers()
                    session.rounds = 0
        return 200, json.dumps(tree_json(tree)), None

    @staticmethod
    def _reply(result, request_body: bytes, told: list, rounds: list,
               with_rounds: bool) -> tuple[int, str, Optional[dict]]:
        """The plan JSON of `hatp solve` (`hatp run`'s, with its rounds, after an answer),
        and what an answer to its question needs."""
        from ..plan import to_json
        if with_rounds:
            result.rounds = rounds
        context = None
        if result.report == "QUESTION" and result.question is not None:
            q = result.question
            context = {"request": request_body, "told": told,
                       "question": {"agent": q.agent, "entity": q.entity, "attribute": q.attribute},
                       "rounds": rounds}
        return 200, json.dumps(to_json(result)), context

    # ------------------------------------------------------------------ programs

    def _program(self, request: PlanRequest, located) -> tuple[_Program, PlanOptions]:
        base = self.bases.get(request.domain)
        if base is None:
            names = ", ".join(sorted(self.bases))
            raise RequestError(404, *located.places[("domain",)],
                               f"unknown domain {request.domain!r}: loaded: {names}")
        options = self._options(request, located, base)
        statements = Statements(request, located)
        key = (request.domain, request.task, statements.text, request.replace,
               dataclasses.replace(options, time_limit=None))
        program = self.programs.get(key)
        if program is not None:
            self.programs.move_to_end(key)
            return program, options
        domain = self._domain(base, request, located, statements)
        program = _Program(domain)
        self.programs[key] = program
        while len(self.programs) > self.cache_size:
            self.programs.popitem(last=False)
        return program, options

    def _domain(self, base: Domain, request: PlanRequest, located, statements: Statements) -> Domain:
        """The checked model of the request: the domain, its task, its statements."""
        from ..frontend.checks import check_domain
        from ..frontend.parser import parse_initial_statements, parse_task_call
        from ..model import Problem
        domain = base
        try:
            if request.task is not None:
                subtask = parse_task_call(request.task, "<task>", domain)
                problem = domain.problem or Problem((), (), None, subtask.pos)
                domain = dataclasses.replace(domain, problem=dataclasses.replace(problem, tasks=(subtask,)))
            added = parse_initial_statements(statements.text, "<initial>", domain)
            initial = base.initial
            if request.replace:
                initial = tuple(iv for iv in initial if iv.attr is not None and
                                _is_static(base, iv.entity, iv.attr))
            domain = dataclasses.replace(domain, initial=initial + added)
            check_domain(domain)
        except HatpError as err:
            raise self._located(err, located, statements) from None
        return domain

    @staticmethod
    def _located(err: HatpError, located, statements: Statements) -> RequestError:
        """The error at its place in the request body (or in the domain's file, where the
        check names the domain's own text)."""
        pos = err.pos
        if pos.file == "<initial>":
            return RequestError(422, *statements.place(pos.line, pos.col), err.message)
        if pos.file == "<task>":
            offsets = _string_offsets(located.text, located.index[("task",)])
            line, col = located.place(offsets[min(max(pos.col, 1), len(offsets)) - 1])
            return RequestError(422, line, col, err.message)
        return RequestError(422, pos.line, pos.col, err.message, where=pos.file)

    def _options(self, request: PlanRequest, located, base: Domain) -> PlanOptions:
        limit = request.time_limit
        if limit is None:
            limit = self.max_time_limit
        elif limit > self.max_time_limit:
            raise RequestError(422, *located.places[("time_limit",)],
                               f"time_limit {limit} is above this server's limit of "
                               f"{self.max_time_limit} s")
        declared = [rule.name for rule in base.social_rules]
        for i, name in enumerate(request.no_rule):
            if name not in declared:
                listed = ", ".join(declared) if declared else "none"
                raise RequestError(422, *located.places[("no_rule", i)],
                                   f"{name!r} is not a social rule of the domain; it declares: {listed}")
        return PlanOptions(max_steps=request.max_steps, max_depth=request.max_depth,
                           time_limit=limit, threads=1, first=request.first,
                           disabled_rules=frozenset(request.no_rule),
                           symmetry=not request.no_symmetry, progress=None)

    def _answer_value(self, domain: Domain, question: dict, answer: AnswerRequest, located):
        """The answer as a model value, checked against the attribute's type; without one,
        the domain's world block (as `hatp run`)."""
        from ..frontend.checks import check_domain
        from ..driver import world_value
        from ..frontend.parser import parse_initial_statements
        entity, attr = question["entity"], question["attribute"]
        if attr is None:
            raise RequestError(422, *located.places[()],
                               f"the question is about every attribute of {entity}: send "
                               f"what {question['agent']} told as statements to /plan")
        if ("value",) not in located.places:
            try:
                return world_value(domain, entity, attr)
            except HatpError as err:
                raise RequestError(422, *located.places[()], err.message) from None
        where = located.places.get(("value",), located.places[()])
        text = answer_value(answer.value)
        if text is None:
            raise RequestError(422, *where, f"{answer.value!r} is not a value")
        obj = domain.object(entity)
        attribute = domain.attribute(obj.type, attr) if obj else None
        is_set = attribute is not None and attribute.is_set
        if is_set != isinstance(answer.value, list):
            raise RequestError(422, *where, f"{entity}.{attr} is {'a set: expected a list of values' if is_set else 'not a set: expected one value'}")
        pieces = text.split(",") if is_set else [text]
        try:
            ivs = parse_initial_statements(
                "\n".join(f"{entity}.{attr} {'<<=' if is_set else '='} {p};" for p in pieces if p),
                "<answer>", domain)
            check_domain(dataclasses.replace(domain, initial=domain.initial + ivs))
        except HatpError as err:
            raise RequestError(422, *where, err.message) from None
        if is_set:
            return frozenset(iv.value for iv in ivs)
        return ivs[0].value

    # ------------------------------------------------------------------ solving

    def _solve(self, program: _Program, request: PlanRequest, options: PlanOptions, told: list):
        """Plan; the planners' progress lines (on stderr, always with a time limit) go
        nowhere: the service's client reads the result."""
        with contextlib.redirect_stderr(_DEVNULL):
            return self._solve_quietly(program, request, options, told)

    def _solve_quietly(self, program: _Program, request: PlanRequest, options: PlanOptions,
                       told: list):
        if request.planner == "procedural":
            from ..driver import with_answer
            from ..procedural import solve
            domain = program.domain
            for (e, a, v, agent) in told:
                domain = with_answer(domain, e, a, v, agent)
            return solve(domain, options)
        from ..asp.solve import AspSession
        session = program.session
        if session is None:
            session = program.session = AspSession(program.domain, options)
        else:
            _reset(session)
        session.options = options
        facts = session.facts
        for (e, a, v, agent) in told:
            session.answer(e, a, v, agent)
        try:
            return session.solve()
        finally:
            if session.facts is not facts:
                # an answer the program could not take as an external rebuilt it for the
                # answered state: it no longer is the request's program
                program.session = None


def _reset(session) -> None:
    """The answers of an earlier request switched off: the program is its request's again."""
    for ext in session.answers:
        session.ctl.assign_external(ext, False)
    session.answers = []
    session.told = []
    session.rounds = 0


def _is_static(domain: Domain, entity: str, attr: str) -> bool:
    obj = domain.object(entity)
    attribute = domain.attribute(obj.type, attr) if obj else None
    return attribute is not None and attribute.static


def _round_entry(number: int, result, seconds: float) -> dict:
    """A round as `hatp run --format json` reports it (driver.run_rounds)."""
    from ..driver import _objective
    entry = {"round": number, "report": result.report, "objective": _objective(result),
             "steps": len(result.primitives), "time_s": round(seconds, 4)}
    if result.report == "QUESTION" and result.question is not None:
        q = result.question
        entry["question"] = {"agent": q.agent, "entity": q.entity, "attribute": q.attribute}
    return entry


# --------------------------------------------------------------------------- the process

def main(conn, domains, max_time_limit: float, cache_size: int) -> None:
    """A worker process: load and warm up, then serve jobs from `conn` until it is closed
    or told to stop. SIGINT and SIGTERM are the server's to handle: the worker finishes the
    request it has and stops when the server closes its pipe."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    try:
        planner = Planner(domains, max_time_limit, cache_size)
        planner.warm_up()
    except Exception as err:           # reported to the server, which stops with it
        conn.send(("failed", f"{type(err).__name__}: {err}"))
        return
    conn.send(("ready", None))
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError):
            return
        if job[0] == "stop":
            return
        try:
            if job[0] == "plan":
                reply = planner.plan(job[1])
            else:
                reply = planner.answer(job[1], job[2])
        except Exception as err:       # a bug, not the request's fault: a 500, and serving on
            reply = (500, json.dumps({"error": f"{REQUEST}:1:1: error: internal error "
                                               f"({type(err).__name__}: {err})"}), None)
        try:
            conn.send(reply)
        except (OSError, ValueError):       # the server has gone: nothing to answer
            return
