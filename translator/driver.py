"""Question, answer, re-plan (docs/language.md section 9, the world block; docs/semantics.md S12).

A plan that ends in a question means the robot must ask before it can plan. The driver plays
that loop: plan; if the result is a question, take the answer from the problem's `world` block
(or from the user, with --interactive), give myself and the asked agent that value, and plan
again, until a complete plan, no plan, or the round limit. The ASP planner keeps its grounded
program between rounds (translator.asp.solve.AspSession); the procedural planner simply plans
again on the updated model.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Callable, Optional

from .errors import HatpError
from .model import AGENT, Domain, InitialValue, Pos, StrVal, Value
from .options import PlanOptions
from .plan import PlanResult, Question, value_to_json

Echo = Callable[[str], None]
# asks the user: the prompt and the accepted answers (none: a free value) give the text typed;
# EOFError means the input has ended
AskUser = Callable[[str, list[str]], str]


class NoAnswer(Exception):
    """The input ended at the interactive prompt, so the question has no answer. Neither a
    plan nor "no plan": the CLI exits with its own code (3)."""


def run_rounds(domain: Domain, planner: str, options: PlanOptions, interactive: bool = False,
               max_rounds: int = 10, echo: Echo = print,
               ask_user: Optional[AskUser] = None,
               retain: Optional[Callable[[object], None]] = None) -> PlanResult:
    """Plan until a complete plan, no plan, or `max_rounds`; the last result gets `rounds`.
    `retain` is given the planning session, for a caller that keeps it alive (cli.py: the
    process ends without freeing its ground program)."""
    started = time.perf_counter()
    session = _session(domain, planner, options)   # grounding counts in the first round
    if retain is not None:
        retain(session)
    rounds: list[dict] = []
    result: Optional[PlanResult] = None
    for number in range(1, max_rounds + 1):
        result = session.solve()
        elapsed = time.perf_counter() - started
        entry = {"round": number, "report": result.report,
                 "objective": _objective(result),
                 "steps": len(result.primitives), "time_s": round(elapsed, 4)}
        echo(f"round {number}: {_describe(result)} ({elapsed:.3f} s)")
        if result.report != "QUESTION":
            rounds.append(entry)
            break
        q = result.question
        entry["question"] = {"agent": q.agent, "entity": q.entity, "attribute": q.attribute}
        variable = (q.entity, q.attribute)
        earlier = next((r for r in rounds if "question" in r and
                        (r["question"]["entity"], r["question"]["attribute"]) == variable), None)
        if earlier is not None:
            # S12 plans again from the initial state with the answer, so myself knows the
            # variable from the start: asked about again (of whichever agent), an effect made
            # it unknown, and that happens again after any answer
            rounds.append(entry)
            echo(f"stopped: round {earlier['round']} answered this question already; planning "
                 f"again from the initial state asks it again, since an effect makes "
                 f"{q.entity}.{q.attribute} unknown to myself")
            result.rounds = rounds
            return result
        value = _answer(domain, q, interactive, ask_user)
        entry["answer"] = value_to_json(value)
        rounds.append(entry)
        echo(f"  answer: {q.entity}.{q.attribute} = {value_to_json(value)} (from "
             f"{'the user' if interactive else 'the world block'})")
        started = time.perf_counter()
        session.answer(q.entity, q.attribute, value, q.agent)
    assert result is not None
    if result.report == "QUESTION":
        echo(f"stopped after {max_rounds} rounds with a question still open")
    result.rounds = rounds
    return result


def _describe(result: PlanResult) -> str:
    if result.report == "QUESTION" and result.question:
        q = result.question
        return f"QUESTION to {q.agent} about {q.entity}.{q.attribute}"
    if result.report == "OK":
        comms = sum(1 for p in result.primitives if p.communication)
        return (f"OK, {len(result.primitives)} actions ({comms} communication), "
                f"objective {_objective(result)}")
    return "NO_PLAN"


def _objective(result: PlanResult) -> list:
    """The objective vector as JSON prints it."""
    return [[p, value_to_json(v)] for p, v in result.objective]


# --------------------------------------------------------------------------- answers

def _answer(domain: Domain, q: Question, interactive: bool, ask_user: Optional[AskUser]) -> Value:
    if interactive:
        return _ask(domain, q, ask_user or _click_prompt)
    return world_value(domain, q.entity, q.attribute)


def world_value(domain: Domain, entity: str, attr: str) -> Value:
    """The true value of E.a according to the problem's world block (sets: every `<<=`).
    A parsed scenario gives an atom one value at most (checks.py refuses a second); of a
    model built without the checks, the last `=` counts."""
    world = domain.problem.world if domain.problem else ()
    obj = domain.object(entity)
    attribute = domain.attribute(obj.type, attr) if obj else None
    found = False
    value: Value = frozenset() if attribute is not None and attribute.is_set else None
    for iv in world:
        if iv.entity != entity or iv.attr != attr:
            continue
        found = True
        if iv.op == "<<=":
            value = (value if isinstance(value, frozenset) else frozenset()) | {iv.value}
        else:
            value = iv.value
    if not found:
        pos = domain.problem.pos if domain.problem else Pos(domain.source, 1, 1)
        raise HatpError(pos, f"the question about {entity}.{attr} has no answer: the world "
                             "block gives no value for it (add it, or use --interactive)")
    return value


def answer_choices(domain: Domain, entity: str, attr: str) -> dict[str, Value]:
    """The values E.a can take, by the text a user types for each."""
    obj = domain.object(entity)
    attribute = domain.attribute(obj.type, attr) if obj else None
    vtype = attribute.value_type if attribute else "Entity"
    choices: dict[str, Value] = {"NULL": None}
    if vtype == "bool":
        choices.update({"true": True, "false": False})
    elif vtype in ("int", "number", "string"):
        return {}  # free values: parsed in _ask
    else:
        for o in domain.objects_of(AGENT if vtype == AGENT else vtype):
            choices[o.name] = o.name
    return choices


def _ask(domain: Domain, q: Question, ask_user: AskUser) -> Value:
    choices = answer_choices(domain, q.entity, q.attribute)
    prompt = f"{q.agent}, what is {q.entity}.{q.attribute}?"
    while True:
        try:
            text = ask_user(prompt, list(choices)).strip()
        except EOFError:
            raise NoAnswer(f"end of input at the prompt: {q.agent}'s answer about "
                           f"{q.entity}.{q.attribute} was not given") from None
        if choices:
            if text in choices:
                return choices[text]
            prompt = f"'{text}' is not one of {', '.join(choices)}. {q.entity}.{q.attribute}?"
            continue
        parsed = _parse_free(domain, q, text)
        if parsed is not None:
            return parsed
        prompt = f"'{text}' is not a valid value. {q.entity}.{q.attribute}?"


def _parse_free(domain: Domain, q: Question, text: str) -> Optional[Value]:
    obj = domain.object(q.entity)
    attribute = domain.attribute(obj.type, q.attribute) if obj else None
    vtype = attribute.value_type if attribute else "string"
    if vtype == "string":
        return StrVal(text.strip('"'))
    try:
        from fractions import Fraction
        number = Fraction(text)
    except (ValueError, ZeroDivisionError):
        return None
    if vtype == "int":
        return int(number) if number.denominator == 1 else None
    return int(number) if number.denominator == 1 else number


def _click_prompt(prompt: str, choices: list[str]) -> str:
    """click's prompt, with end of input as EOFError. click turns both end of input and
    Ctrl-C into Abort; the exception it replaced tells which."""
    import click
    hint = f" [{' / '.join(choices)}]" if choices else ""
    try:
        return click.prompt(prompt + hint, type=str)
    except click.Abort as abort:
        if isinstance(abort.__context__, EOFError):
            raise EOFError from None
        if isinstance(abort.__context__, KeyboardInterrupt):
            raise KeyboardInterrupt from None
        raise


# --------------------------------------------------------------------------- sessions

class _ProceduralSession:
    """Plans again on a model whose initial values carry the answers given so far."""

    def __init__(self, domain: Domain, options: PlanOptions):
        self.domain = domain
        self.original = domain
        self.options = options

    def solve(self) -> PlanResult:
        from .procedural import solve
        return solve(self.domain, self.options)

    def answer(self, entity: str, attr: str, value: Value, agent: str) -> None:
        self.domain = with_answer(self.domain, entity, attr, value, agent)

    def forget_answers(self) -> None:
        """Take back every answer: the next solve plans on the original model."""
        self.domain = self.original


def with_answer(domain: Domain, entity: str, attr: str, value: Value, agent: str) -> Domain:
    """The model with myself's and `agent`'s initial value of E.a set to `value` (S12)."""
    added = tuple(InitialValue(entity, attr, who, "=", value)
                  for who in (domain.myself, agent) if who is not None)
    return dataclasses.replace(domain, initial=domain.initial + added)


def _session(domain: Domain, planner: str, options: PlanOptions):
    if planner == "asp":
        from .asp.solve import AspSession
        return AspSession(domain, options)
    return _ProceduralSession(domain, options)
