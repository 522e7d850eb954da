"""Contingent plans (`hatp solve --contingent`, docs/semantics.md S26, docs/output.md): where
the optimal result is a QUESTION, a plan for every answer the asked agent can give.

`plan_tree(domain, planner, options, max_questions)` plans once; a result other than a
QUESTION is returned as it is. Otherwise each possible answer (`answers`) is given to the same
planning session the driver uses (translator/driver.py `_session`: for the ASP planner one
ground program, the answer an external; `forget_answers` takes the answers back between
branches) and planned; a branch that asks again nests, up to `max_questions` questions on the
way from the root. Each branch is what `hatp run` with that answer in the world block gives
(S12: the answers on the way are initial values, and each branch plans from the initial
state). The shared prefix and the worst and best leaves are computed here, from the plans.

`tree_to_json(tree)` is the JSON of docs/output.md ("The contingent tree"), the same for the
command line and the service.
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any, Optional, Union

from .errors import HatpError
from .model import AGENT, Domain, Value
from .options import PlanOptions
from .plan import Branch, Contingent, PlanResult, Question, number_to_json, to_json, value_to_json

# --max-questions: the default and the range
MAX_QUESTIONS_DEFAULT = 3
MAX_QUESTIONS_RANGE = (1, 10)

# A set-valued answer is any subset of its type's objects: with more objects than this the
# 2^n branches are refused (an error at the attribute's declaration) rather than planned.
MAX_SET_OBJECTS = 6

Tree = Union[PlanResult, Contingent]
# a variable and its answer on the way from the root: (entity, attribute, value)
Told = tuple[str, str, Value]


# --------------------------------------------------------------------------- answers

def answers(domain: Domain, q: Question) -> list[Value]:
    """Every value the asked agent can give for q's variable (S26): the asked agent's belief
    is KNOWN (S10 asks only such an agent), so it may be any value of the attribute's type.
    An atom of an entity type: NULL and the type's objects (as `run --interactive` accepts
    them, driver.answer_choices); a bool: NULL, true and false; a set: every subset of the
    type's objects (the empty set is NULL's value, S2). Numbers and strings have no finite
    set of values: an error at the attribute's declaration."""
    from .driver import answer_choices
    obj = domain.object(q.entity)
    attribute = domain.attribute(obj.type, q.attribute) if obj is not None else None
    if attribute is None:           # a question about every attribute of an entity
        from .model import Pos
        raise HatpError(obj.pos if obj is not None else Pos(domain.source, 1, 1),
                        f"--contingent cannot plan every answer about {q.entity}: the "
                        f"question is about every attribute of it")
    what = f"{q.entity}.{q.attribute}"
    if attribute.is_set:
        members = [o.name for o in domain.objects_of(AGENT if attribute.value_type == AGENT
                                                     else attribute.value_type)]
        if attribute.value_type in ("bool", "int", "number", "string") or len(members) > MAX_SET_OBJECTS:
            raise HatpError(attribute.pos, f"--contingent cannot plan every answer about "
                                           f"{what}: a set of {attribute.value_type} has "
                                           f"{'infinitely' if attribute.value_type in ('int', 'number', 'string') else 'too'} "
                                           f"many values (at most {MAX_SET_OBJECTS} objects: "
                                           f"2^{MAX_SET_OBJECTS} subsets)")
        return [frozenset(c) for r in range(len(members) + 1)
                for c in itertools.combinations(members, r)]
    if attribute.value_type in ("int", "number", "string"):
        raise HatpError(attribute.pos, f"--contingent cannot plan every answer about {what}: "
                                       f"a {attribute.value_type} has infinitely many values")
    return list(answer_choices(domain, q.entity, q.attribute).values())


# --------------------------------------------------------------------------- the tree

class _Builder:
    def __init__(self, domain: Domain, planner: str, options: PlanOptions, session,
                 max_questions: int):
        self.domain = domain
        self.planner = planner
        self.options = options
        self.session = session
        self.max_questions = max_questions
        self.solves = 0

    def solve(self, told: list[tuple[str, str, Value, str]]) -> PlanResult:
        """The result after the answers `told` (S12). Atom answers are given to the one
        session (for the ASP planner: externals of its ground program, taken back by
        forget_answers); a set answer cannot be an external (the driver rebuilds the program
        for one), so a branch with one is planned by a session of its own, on the model with
        the answers as initial values, and the shared session is left as it is."""
        self.solves += 1
        if any(isinstance(v, frozenset) for _, _, v, _ in told):
            from .driver import _session, with_answer
            domain = self.domain
            for e, a, v, agent in told:
                domain = with_answer(domain, e, a, v, agent)
            return _session(domain, self.planner, self.options).solve()
        self.session.forget_answers()
        for e, a, v, agent in told:
            self.session.answer(e, a, v, agent)
        return self.session.solve()

    def node(self, question: PlanResult, told: list[tuple[str, str, Value, str]]) -> Contingent:
        q = question.question
        tree = Contingent(question=question)
        asked = {(e, a) for e, a, _, _ in told} | {(q.entity, q.attribute)}
        for value in answers(self.domain, q):
            way = told + [(q.entity, q.attribute, value, q.agent)]
            result = self.solve(way)
            branch = Branch(answer=value, result=result)
            if result.report == "QUESTION":
                nq = result.question
                if (nq.entity, nq.attribute) in asked:
                    branch.stopped = "asked_again"
                elif len(way) >= self.max_questions:
                    branch.stopped = "max_questions"
                else:
                    branch.result = self.node(result, way)
            tree.branches.append(branch)
        tree.prefix = shared_prefix(self.domain, told, tree)
        tree.worst, tree.best = extremes(tree)
        return tree


def plan_tree(domain: Domain, planner: str, options: PlanOptions,
              max_questions: int = MAX_QUESTIONS_DEFAULT, session=None) -> Tree:
    """The result, or where it is a QUESTION the contingent tree (module docstring).
    `session`: a planning session to use (translator/driver.py `_session`), made here if None."""
    from .driver import _session
    if session is None:
        session = _session(domain, planner, options)
    first = session.solve()
    if first.report != "QUESTION":
        return first
    return _Builder(domain, planner, options, session, max_questions).node(first, [])


def way_values(told) -> list[Told]:
    return [(e, a, v) for e, a, v, _ in told]


def leaves(tree: Tree, way: tuple = ()):
    """(answers on the way, result) of every leaf below `tree`, in branch order."""
    if isinstance(tree, PlanResult):
        yield way, tree
        return
    q = tree.question.question
    for b in tree.branches:
        yield from leaves(b.result, way + ((q.entity, q.attribute, b.answer),))


def questions(tree: Tree) -> int:
    """The number of question nodes in the tree."""
    if isinstance(tree, PlanResult):
        return 0
    return 1 + sum(questions(b.result) for b in tree.branches)


# --------------------------------------------------------------------------- worst and best

# S26: leaves are ranked OK (by objective) < QUESTION (a cut leaf, its outcome unknown) <
# NO_PLAN
_REPORT_RANK = {"OK": 0, "QUESTION": 1, "NO_PLAN": 2}


def objective_key(objective) -> tuple:
    """A lexicographic key of an objective vector [(priority, value), ...]: values by
    descending priority; a priority one vector lacks counts 0 there."""
    levels = dict(objective)
    return tuple((-p, Fraction(levels[p])) for p in sorted(levels, reverse=True))


def _rank(result: PlanResult, priorities: list[int]) -> tuple:
    levels = dict(result.objective)
    vector = tuple(Fraction(levels.get(p, 0)) for p in priorities) if result.report == "OK" else ()
    return (_REPORT_RANK[result.report], vector)


def extremes(tree: Contingent):
    """The worst and the best leaf below `tree` (S26), each (answers on the way, result); the
    first in branch order of equal ones."""
    found = list(leaves(tree))
    priorities = sorted({p for _, r in found if r.report == "OK" for p, _ in r.objective},
                        reverse=True)
    ranked = [(_rank(r, priorities), i) for i, (_, r) in enumerate(found)]
    worst = max(ranked, key=lambda x: (x[0], -x[1]))[1]
    best = min(ranked)[1]
    return found[worst], found[best]


# --------------------------------------------------------------------------- the shared prefix

def shared_prefix(domain: Domain, told: list[tuple[str, str, Value, str]], tree: Contingent
                  ) -> list[tuple[str, tuple]]:
    """S26: the longest common prefix, by name and parameters, of the plans of the OK leaves
    below `tree`, cut where it could not come before the question: replayed from the initial
    state with the answers above `tree` (`told`: entity, attribute, value, asked agent) but
    not this one, each action must be applicable without asking (S10: no precondition read of
    a variable myself does not know) and must not write the asked variable, a communication
    action must not be about it, and the question action's preconditions must hold after the
    prefix."""
    plans = [r.steps() for _, r in leaves(tree) if r.report == "OK"]
    if not plans:
        return []
    common = 0
    while all(len(p) > common for p in plans) and all(p[common] == plans[0][common] for p in plans):
        common += 1
    if common == 0:
        return []
    return plans[0][:_executable(domain, told, tree.question, plans[0][:common])]


def _executable(domain: Domain, told, question: PlanResult, steps) -> int:
    """How many of `steps` can be executed before the question (shared_prefix)."""
    from .driver import with_answer
    from .procedural.effects import Executor
    from .procedural.evaluation import Evaluation, question_for
    from .procedural.world import World, initial_state
    q = question.question
    d = domain
    for e, a, v, agent in told:
        d = with_answer(d, e, a, v, agent)
    w = World(d)
    exe = Executor(w)
    state = initial_state(w)
    ask = question.primitives[0]
    ask_action = w.actions.get(ask.name)

    def question_holds(state) -> bool:
        if ask_action is None:
            return False
        env = {p.name: v for p, v in zip(ask_action.params, ask.parameters)}
        return Evaluation(w, state).cond(ask_action.preconditions, env)

    good = 0
    for i, (name, args) in enumerate(steps):
        action = w.actions.get(name)
        if action is None:
            break
        if action.is_comm and len(args) >= 4 and args[2] == q.entity and (
                args[3] is None or getattr(args[3], "name", args[3]) == q.attribute):
            break           # told or asked about the variable: only after the answer
        env = {p.name: v for p, v in zip(action.params, args)}
        pre = Evaluation(w, state)
        if not pre.cond(action.preconditions, env):
            break
        participants = w.participants(action, args)
        if not action.is_comm and question_for(w, state, pre.reads, participants) is not None:
            break
        r = exe.run(action, args, state, asking=not action.is_comm, pre=pre)
        if not isinstance(r, tuple):
            break
        state, _reads, writes = r
        if any(e == q.entity and a == q.attribute for _x, e, a in writes):
            break
        if question_holds(state):
            good = i + 1
    return good


# --------------------------------------------------------------------------- JSON

def _answer_path(way) -> list[dict[str, Any]]:
    return [{"entity": e, "attribute": a, "value": value_to_json(v)} for e, a, v in way]


def _leaf_json(way, result: PlanResult) -> dict[str, Any]:
    return {"answers": _answer_path(way), "report": result.report,
            "objective": ([[p, number_to_json(v)] for p, v in result.objective]
                          if result.report == "OK" else None)}


def tree_to_json(tree: Contingent) -> dict[str, Any]:
    """The contingent tree as docs/output.md describes it."""
    q = tree.question
    prefix_len = len(tree.prefix)
    branches = []
    for b in tree.branches:
        entry: dict[str, Any] = {"answer": value_to_json(b.answer)}
        if isinstance(b.result, Contingent):
            entry.update({"report": "QUESTION", "stopped": None, "objective": None,
                          "follows": None, "plan": None, "tree": tree_to_json(b.result)})
        else:
            r = b.result
            entry.update({
                "report": r.report, "stopped": b.stopped,
                "objective": ([[p, number_to_json(v)] for p, v in r.objective]
                              if r.report == "OK" else None),
                "follows": ([p.id for p in r.primitives if p.step > prefix_len]
                            if r.report == "OK" else None),
                "plan": to_json(r), "tree": None})
        branches.append(entry)
    return {
        "contingent": True,
        "planner": q.planner,
        "optimal": all_optimal(tree),
        "question": {"agent": q.question.agent, "entity": q.question.entity,
                     "attribute": q.question.attribute,
                     "action": {"name": q.primitives[0].name,
                                "parameters": [value_to_json(v) for v in q.primitives[0].parameters]},
                     "plan": to_json(q)},
        "prefix": [{"step": i + 1, "name": n, "parameters": [value_to_json(v) for v in ps]}
                   for i, (n, ps) in enumerate(tree.prefix)],
        "branches": branches,
        "worst": _leaf_json(*tree.worst),
        "best": _leaf_json(*tree.best),
    }


def all_optimal(tree: Tree) -> bool:
    """Whether the question and every result below are proven optimal."""
    if isinstance(tree, PlanResult):
        return tree.optimal
    return tree.question.optimal and all(all_optimal(b.result) for b in tree.branches)


def tree_json(tree: Tree) -> dict[str, Any]:
    """The JSON of a `--contingent` answer: the tree, or the plain plan where there was no
    question."""
    return to_json(tree) if isinstance(tree, PlanResult) else tree_to_json(tree)


def has_plan(tree: Tree) -> bool:
    """Whether some leaf is a plan or a question (the exit code 0, as `solve`'s), not every
    one NO_PLAN (exit 1)."""
    return any(r.report in ("OK", "QUESTION") for _, r in leaves(tree))
