"""The social rules kept (not disabled by --no-rule) as facts for encodings/social.lp and
objective.lp: ustate/4, useq/4 with the generated rules that match a sequence, effort/5,
wasted/4, intricate/3, and the objective's levels (top/1). Guarantees: weights are exact in
the objective's unit (costs.Scale)."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from ...model import (Domain, EffortBalancing, IntricateLinks, Lit, Myself, ObjRef,
                      UndesirableSequence, UndesirableState, Var, WastedTime)
from ...options import PlanOptions
from .conditions import ConditionWriter
from .costs import Scale
from .values import Values, q


def kept_rules(domain: Domain, options: PlanOptions) -> tuple:
    """The social rules not disabled, in declaration order."""
    return tuple(r for r in domain.social_rules if r.name not in options.disabled_rules)


@dataclass(frozen=True)
class Social:
    rules: tuple              # the rules kept
    step_rules: tuple         # rules of program part step(k) (seqmatch)
    needlinks: bool           # an intricateLinks rule: the read ends are needed
    top: int                  # questions at levels top and top + 1 (objective.lp)


def social_facts(rules: tuple, domain: Domain, conds: ConditionWriter, sc: Scale, values: Values,
                 out: list[str]) -> Social:
    """Writes the rules' facts into out (their conditions' nodes with them)."""
    step_rules: list[str] = []
    if any(isinstance(r, (WastedTime, IntricateLinks)) for r in rules):
        out.append("sched.")
    needlinks = any(isinstance(r, IntricateLinks) for r in rules)
    if needlinks:
        out.append("needlinks.")
    prios = sorted({r.priority for r in rules} | {1})
    top = max(prios) + 1
    out.append(f"top({top}).")
    for r in rules:
        if isinstance(r, UndesirableState):
            out.append(f"ustate({q(r.name)},{conds.cond(r.cond, {})},{sc.w(r.penalty)},{r.priority}).")
        elif isinstance(r, EffortBalancing):
            ags = list(r.agents)
            for a, b in itertools.combinations(ags, 2):
                out.append(f"effort({q(r.name)},{q(a)},{q(b)},{sc.wc(r.weight)},{r.priority}).")
        elif isinstance(r, UndesirableSequence):
            sequence_rule(r, domain, sc, values, conds.me, out, step_rules)
        elif isinstance(r, WastedTime):
            for a in r.agents:
                out.append(f"wasted({q(r.name)},{q(a)},{sc.wt(r.weight)},{r.priority}).")
        elif isinstance(r, IntricateLinks):
            out.append(f"intricate({q(r.name)},{sc.w(r.weight)},{r.priority}).")
    return Social(rules, tuple(step_rules), needlinks, top)


def sequence_rule(r: UndesirableSequence, domain: Domain, sc: Scale, values: Values, me: str,
                  out: list[str], step_rules: list[str]) -> None:
    # Generated per rule (grounding demands it): the pattern's variables must bind
    # consistently across its steps, which a fixed rule over reified patterns cannot
    # express without enumerating every ground match in Python.
    # One rule per step, seqat(Rule,I,k,v(...)): the action at tick k matches step I,
    # with the values of the variables that other steps share (the rest are only
    # matched); seqmatch/3 joins the steps on those over consecutive visible actions.
    # Joining the actions themselves grounded a match for every pair of actions at every
    # pair of ticks: the clean-table giveBack pattern (the objects are its own to each
    # step) grew as N^4 with the tapes (10.6 k rules at 8 tapes).
    names = {s.action for s in r.pattern}
    with_comm = any(domain.action(n) is not None and domain.action(n).is_comm for n in names)
    rid = q(r.name)
    out.append(f"useq({rid},{sc.w(r.penalty)},{r.priority},{'all' if with_comm else 'plain'}).")
    steps_of: dict[str, set[int]] = {}
    for i, st in enumerate(r.pattern):
        for t in st.args:
            if isinstance(t, Var):
                steps_of.setdefault(t.name, set()).add(i)
    vars_: dict[str, str] = {}
    m = len(r.pattern)
    ticks = [f"K{i}" for i in range(m - 1)] + ["k"]
    body = []
    for i, st in enumerate(r.pattern):
        args, shared = [], []
        for j, t in enumerate(st.args):
            if isinstance(t, Var):
                v = vars_.setdefault(t.name, f"V{len(vars_)}")
                args.append(v)
                if len(steps_of[t.name]) > 1 and v not in shared:
                    shared.append(v)
            elif isinstance(t, ObjRef):
                args.append(q(t.name))
            elif isinstance(t, Myself):
                args.append(q(me))
            elif isinstance(t, Lit):
                args.append(values.val(t.value))
            else:
                args.append(f"W{i}_{j}")
        key = f"v({','.join(shared)})"
        # tasks are numbers in the facts: the step matches the term task/2 gives. The
        # match is a base rule, ground once (encodings/social.lp: seqat/4 at each tick);
        # as a step rule it scanned task/2 at every tick (9 ms a tick at 16 tapes)
        out.append(f"seqstep({rid},{i},G,{key}) :- task(G,t({','.join([q(st.action)] + args)})).")
        if i > 0:
            body.append(f"seqnext({rid},{ticks[i-1]},{ticks[i]})")
        body.append(f"seqat({rid},{i},{ticks[i]},{key})")
    # the pattern's last action is at tick k: the rule belongs to part step(k)
    step_rules.append(f"seqmatch({rid},{ticks[0]},k) :- {', '.join(body)}.")
