"""Which state variables myself may come not to know (S10, S16): the variables a question
can be about.

A question is asked when a condition myself evaluates reads a variable whose myself-value is
UNKNOWN. The ASP program can ask only about variables it has a question action for (qact/3),
so the translator must foresee every such variable: those myself does not know initially,
and those an effect can make UNKNOWN to myself. S16 copies UNKNOWN as it is, so an
assignment whose right-hand side is the literal `unknown`, another agent's belief, or a
variable myself may not know, written to myself, makes it unknown to myself.

The analysis is over the ground actions the decomposition can reach, flow-insensitive and
coarse (IF conditions and FORALL filters are taken to hold; a target or a read whose entity,
attribute or agent is not a name stands for all of them), so it over-approximates: a
variable it misses would be a question the ASP planner cannot ask, one too many only costs
a few facts.
"""
from __future__ import annotations

from typing import Iterable, Optional

from ..model import (Action, AttrName, AttrRef, Assign, BeliefLit, Compare, ForallEff, IfEff,
                     Myself, ObjRef, Var)

ANY = None        # a target or read that is not a name: every entity, attribute or agent
NOT_ME = object()  # an agent variable that is never myself (a FORALL filter says so)
_UNBOUND = object()


def may_become_unknown(me: str, actions: Iterable[tuple[Action, tuple, dict]],
                       initially: Iterable[tuple[str, str]],
                       variables: Iterable[tuple[str, str]]) -> set[tuple[str, str]]:
    """The variables (E, a) among `variables` whose myself-value may be UNKNOWN at some tick,
    given those UNKNOWN initially and the ground actions (action, arguments, parameter
    environment) that may run."""
    actions = list(actions)
    unknown: set[tuple[Optional[str], Optional[str]]] = set(initially)
    while True:
        found = set(unknown)
        for action, args, env in actions:
            for target in _writes_of_unknown(action, args, env, me, unknown):
                found.add(target)
        if found == unknown:
            break
        unknown = found
    return {(e, a) for e, a in variables if _overlaps(unknown, e, a)}


def _same(x, y) -> bool:
    """Whether two names (either may be ANY) may stand for the same thing."""
    return x is ANY or y is ANY or x == y


def _overlaps(pairs, entity, attr) -> bool:
    """Whether (entity, attribute), either part ANY, may be one of the pairs."""
    return any(_same(pe, entity) and _same(pa, attr) for pe, pa in pairs)


def _writes_of_unknown(action: Action, args: tuple, env: dict, me: str, unknown):
    """The (entity, attribute) targets, ANY where not a name, that an effect of the action
    may set to a value myself does not know, in myself's own state."""
    if action.is_comm and len(args) >= 4:
        # the implicit effect E(B).T = E(A).T (docs/language.md section 7)
        speaker, hearer, entity, attr = args[:4]
        if hearer == me and speaker != me:
            yield entity, _attr_name(attr)
    yield from _leaves(action.effects, env, me, unknown)


def _leaves(effects, env, me, unknown):
    for eff in effects:
        if isinstance(eff, IfEff):
            yield from _leaves(eff.then, env, me, unknown)
            yield from _leaves(eff.otherwise, env, me, unknown)
        elif isinstance(eff, ForallEff):
            bound = NOT_ME if _excludes_me(eff, env, me) else _UNBOUND
            yield from _leaves(eff.body, {**env, eff.var: bound}, me, unknown)
        elif isinstance(eff, Assign):
            tgt = eff.target
            agent = ANY if tgt.agent is None else _name(tgt.agent, env, me)
            if tgt.agent is not None and agent not in (ANY, me):
                continue            # another agent's belief only
            entity = _entity(tgt.base, env, me)
            value = eff.value
            if _copies_every_attribute(tgt, value, env, me):
                # E(X).T = E(Y).T with T NULL: once per attribute (S16), each from its own
                entity_read = _entity(value.base, env, me)
                for pe, pa in list(unknown):
                    if _same(pe, entity_read):
                        yield entity, pa
            elif _may_be_unknown(value, env, me, unknown):
                yield entity, _attr(tgt.attr, env)


def _excludes_me(eff: ForallEff, env, me) -> bool:
    """Whether the FORALL's filter says `X != A` (or `A != X`) with A myself: its variable
    is then never myself."""
    for c in eff.filter.items:
        if isinstance(c, Compare) and c.op == "!=":
            for a, b in ((c.left, c.right), (c.right, c.left)):
                if isinstance(a, Var) and a.name == eff.var and _name(b, env, me) == me:
                    return True
    return False


def _copies_every_attribute(tgt: AttrRef, value, env, me) -> bool:
    return (isinstance(value, AttrRef) and isinstance(tgt.attr, Var) and
            isinstance(value.attr, Var) and tgt.attr.name == value.attr.name and
            _attr(tgt.attr, env) is ANY and
            (value.agent is None or _name(value.agent, env, me) == me))


def _may_be_unknown(term, env, me, unknown) -> bool:
    """Whether the value of `term`, read by myself, may be UNKNOWN (or KNOWN)."""
    if isinstance(term, BeliefLit):
        return True
    if not isinstance(term, AttrRef):
        return False
    if term.agent is not None:
        agent = _name(term.agent, env, me)
        if agent != me:
            return True      # another agent's belief (or an agent not known here)
    return _overlaps(unknown, _entity(term.base, env, me), _attr(term.attr, env))


def _name(term, env, me) -> Optional[str]:
    if isinstance(term, ObjRef):
        return term.name
    if isinstance(term, Myself):
        return me
    if isinstance(term, Var):
        v = env.get(term.name, _UNBOUND)
        if v is NOT_ME:
            return NOT_ME
        return v if isinstance(v, str) else ANY
    return ANY        # a chain: any entity


def _entity(term, env, me) -> Optional[str]:
    e = _name(term, env, me)
    return ANY if e is NOT_ME else e


def _attr(attr, env) -> Optional[str]:
    if isinstance(attr, str):
        return attr
    return _attr_name(env.get(attr.name, _UNBOUND))


def _attr_name(value) -> Optional[str]:
    if isinstance(value, AttrName):
        return value.name
    return ANY        # NULL (every attribute) or not bound
