"""The model back to HATP text: `print_hatp(domain)` parses back to an equal model.

Used by the round-trip tests (tests/frontend/test_roundtrip.py) and handy to see what the parser
understood. Positions are not printed (they are excluded from model equality). Things the HATP
language cannot express (HDDL supertypes, a problem goal, HDDL method names) are left out.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Iterable, Union

from ..model import (KNOWN, UNKNOWN, Action, And, Assign, AttrRef, Attribute, BeliefLit, BinOp,
                    Call, Compare, Decomposition, Domain, EffortBalancing, ForallEff, IfEff,
                    InitialValue, IntricateLinks, Lit, Member, Method, Myself, Not, ObjRef, Or,
                    Param, Quant, SetAdd, SetRemove, Size, StrVal, Subtask, UndesirableSequence,
                    UndesirableState, Var, WastedTime)

TAB = "\t"


def print_hatp(domain: Domain) -> str:
    """HATP text for the whole scenario: factdatabase, HTN, socialrules, problem."""
    parts = [_block("factdatabase", _factdatabase(domain)), _block("HTN", _htn(domain))]
    if domain.social_rules:
        parts.append(_block("socialrules", [_rule(r) for r in domain.social_rules]))
    if domain.problem is not None:
        parts.append(_block("problem", _problem(domain)))
    return "\n\n".join(parts) + "\n"


# --------------------------------------------------------------------------- layout helpers

def _block(head: str, lines: Iterable[str]) -> str:
    body = [_indent(line) for line in lines]
    return "\n".join([head + " {"] + body + ["}"])


def _indent(text: str) -> str:
    return "\n".join(TAB + line if line else line for line in text.split("\n"))


def _braces(items: Iterable[str], inline: bool = False) -> str:
    items = list(items)
    if not items:
        return "{ }"
    if inline:
        return "{ " + " ".join(items) + " }"
    return "{\n" + "\n".join(_indent(i) for i in items) + "\n}"


# --------------------------------------------------------------------------- values and terms

def number(v: Union[int, Fraction]) -> str:
    """An exact decimal: 2, -3, 2.5, 0.125 (non-terminating fractions are rounded)."""
    if isinstance(v, int) or v.denominator == 1:
        return str(int(v))
    sign = "-" if v < 0 else ""
    v = abs(v)
    den, places = v.denominator, 0
    while den % 10 == 0 or den % 2 == 0 or den % 5 == 0:
        if den % 10 == 0:
            den //= 10
        elif den % 2 == 0:
            den //= 2
        else:
            den //= 5
        places += 1
    if den != 1:
        places = 6
    scaled = round(v * 10 ** places)
    digits = str(scaled).rjust(places + 1, "0")
    text = digits[:-places] + "." + digits[-places:]
    return sign + text.rstrip("0").rstrip(".")


def value(v: object) -> str:
    """A runtime value (initial values, world, literals)."""
    if v is None:
        return "NULL"
    if v is True:
        return "true"
    if v is False:
        return "false"
    if v is UNKNOWN:
        return "unknown"
    if v is KNOWN:
        return "known"
    if isinstance(v, StrVal):
        return '"' + v.text + '"'
    if isinstance(v, (int, Fraction)):
        return number(v)
    return str(v)


def term(t) -> str:
    if isinstance(t, Lit):
        return value(t.value)
    if isinstance(t, BeliefLit):
        return value(t.value)
    if isinstance(t, (ObjRef, Var)):
        return t.name
    if isinstance(t, Myself):
        return "myself"
    if isinstance(t, AttrRef):
        agent = f"({term(t.agent)})" if t.agent is not None else ""
        attr = t.attr.name if isinstance(t.attr, Var) else t.attr
        return f"{term(t.base)}{agent}.{attr}"
    if isinstance(t, Size):
        return f"size({term(t.ref)})"
    if isinstance(t, BinOp):
        return f"({term(t.left)} {t.op} {term(t.right)})"
    if isinstance(t, Call):
        return f"{t.name}({_args(t.args)})"
    raise TypeError(f"not a term: {t!r}")


def _args(args: Iterable) -> str:
    return ", ".join(term(a) for a in args)


# --------------------------------------------------------------------------- conditions, effects

def cond(c) -> list[str]:
    """A condition as statements (a nested And is spliced into the list)."""
    if isinstance(c, And):
        return [s for item in c.items for s in cond(item)]
    if isinstance(c, Compare):
        return [f"{term(c.left)} {c.op} {term(c.right)};"]
    if isinstance(c, Member):
        op = "not in" if c.negated else "in"
        return [f"{term(c.elem)} {op} {term(c.set_ref)};"]
    if isinstance(c, Or):
        return ["OR " + " ".join(_cond_block(b, inline=True) for b in c.items) + ";"]
    if isinstance(c, Not):
        return [f"NOT {_cond_block(c.item, inline=True)};"]
    if isinstance(c, Quant):
        kw = "FORALL" if c.kind == "forall" else "EXIST"
        return [f"{kw}({c.type} {c.var}, {_cond_block(c.filter, True)}, "
                f"{_cond_block(c.body, True)});"]
    raise TypeError(f"not a condition: {c!r}")


def _cond_block(c: And, inline: bool = False) -> str:
    return _braces(cond(c), inline)


def effect(e) -> list[str]:
    if isinstance(e, Assign):
        return [f"{term(e.target)} = {term(e.value)};"]
    if isinstance(e, SetAdd):
        return [f"{term(e.target)} <<= {term(e.value)};"]
    if isinstance(e, SetRemove):
        return [f"{term(e.target)} =>> {term(e.value)};"]
    if isinstance(e, IfEff):
        text = f"IF {_cond_block(e.cond, True)} {_eff_block(e.then)}"
        if e.otherwise:
            text += f" ELSE {_eff_block(e.otherwise)}"
        return [text + ";"]
    if isinstance(e, ForallEff):
        return [f"FORALL({e.type} {e.var}, {_cond_block(e.filter, True)}, {_eff_block(e.body)});"]
    raise TypeError(f"not an effect: {e!r}")


def _eff_block(effects: Iterable) -> str:
    return _braces([s for e in effects for s in effect(e)], inline=True)


# --------------------------------------------------------------------------- factdatabase

def _factdatabase(d: Domain) -> list[str]:
    lines = [f"define entityType {t.name};" for t in d.types]
    lines += _attribute_blocks(d.attributes)
    for o in d.objects:
        lines.append(f"{o.name} = myself;" if o.name == d.myself else f"{o.name} = new {o.type};")
    lines += [initial(iv) for iv in d.initial]
    return lines


def _attribute_blocks(attributes: Iterable[Attribute]) -> list[str]:
    """One `define entityAttributes` block per run of attributes of the same owner (keeps
    the declaration order)."""
    runs: list[tuple[str, list[Attribute]]] = []
    for a in attributes:
        if runs and runs[-1][0] == a.owner:
            runs[-1][1].append(a)
        else:
            runs.append((a.owner, [a]))
    out = []
    for owner, attrs in runs:
        decls = [f"{'static' if a.static else 'dynamic'} {'set' if a.is_set else 'atom'} "
                 f"{a.value_type} {a.name};" for a in attrs]
        out.append(f"define entityAttributes {owner} " + _braces(decls))
    return out


def initial(iv: InitialValue) -> str:
    target = iv.entity if iv.agent is None else f"{iv.entity}({iv.agent})"
    if iv.attr is not None:
        target += "." + iv.attr
    return f"{target} {iv.op} {value(iv.value)};"


# --------------------------------------------------------------------------- HTN

def _htn(d: Domain) -> list[str]:
    lines = [_method(m) for m in d.methods] + [_action(a) for a in d.actions]
    if d.belief_management:
        entries = [f"{kind} {{ {name}; }};" for kind, name in d.belief_management]
        lines.append("beliefManagement " + _braces(entries))
    return lines


def _params(params: Iterable[Param]) -> str:
    return ", ".join(f"{p.type} {p.name}" for p in params)


def _method(m: Method) -> str:
    parts = []
    if m.goal is not None:
        parts.append(f"goal {_cond_block(m.goal)};")
    parts += [_decomposition(alt) for alt in m.alternatives]
    return f"method {m.name}({_params(m.params)}) " + _braces(parts)


def _decomposition(alt: Decomposition) -> str:
    items = [_binding(b) for b in alt.bindings] + [subtask(s) for s in alt.subtasks]
    return _braces([f"preconditions {_cond_block(alt.preconditions)};",
                    f"subtasks {_braces(items)};"])


def _binding(b) -> str:
    kw = {"select": "SELECT", "selectonce": "SELECTONCE", "selectordered": "SELECTORDERED"}[b.mode]
    extra = f", {term(b.order_fn)}, {b.order_dir}" if b.mode == "selectordered" else ""
    return f"{b.var} = {kw}({b.type}, {_cond_block(b.filter, True)}{extra});"


def subtask(s: Subtask) -> str:
    after = (" > " + ", ".join(str(k) for k in s.after)) if s.after else ""
    return f"{s.id}: {s.task}({_args(s.args)}){after};"


def _action(a: Action) -> str:
    kw = "commAction" if a.is_comm else "action"
    if isinstance(a.duration, tuple):
        duration = f"{term(a.duration[0])}, {term(a.duration[1])}"
    else:
        duration = term(a.duration)
    parts = [f"preconditions {_cond_block(a.preconditions)};",
             f"effects {_braces([s for e in a.effects for s in effect(e)])};",
             f"cost {{ {term(a.cost)} }};",
             f"duration {{ {duration} }};"]
    return f"{kw} {a.name}({_params(a.params)}) " + _braces(parts)


# --------------------------------------------------------------------------- rules, problem

def _rule(r) -> str:
    if isinstance(r, UndesirableState):
        return (f"undesirableState {r.name} {_cond_block(r.cond)} penalty {number(r.penalty)} "
                f"priority {r.priority};")
    if isinstance(r, UndesirableSequence):
        steps = [f"{s.action}({_args(s.args)});" for s in r.pattern]
        return (f"undesirableSequence {r.name} {_braces(steps)} penalty {number(r.penalty)} "
                f"priority {r.priority};")
    kind = {EffortBalancing: "effortBalancing", WastedTime: "wastedTime",
            IntricateLinks: "intricateLinks"}[type(r)]
    items = []
    if not isinstance(r, IntricateLinks):
        items.append(f"agents {', '.join(r.agents)};")
    items += [f"weight {number(r.weight)};", f"priority {r.priority};"]
    name = "" if r.name == kind else f" {r.name}"
    return f"{kind}{name} " + _braces(items)


def _problem(d: Domain) -> list[str]:
    p = d.problem
    lines = [f"tasks {_braces(subtask(s) for s in p.tasks)};"]
    if p.world:
        lines.append(f"world {_braces(initial(iv) for iv in p.world)};")
    return lines
