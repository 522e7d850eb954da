"""The state's facts: myself and the agents, the types, attributes and objects with their
state variables in canonical order (S9), every agent's initial values (S2), and the
variables myself does not know initially with their candidate answers (S12). With belief
sweep variants, one program for all: a value they all agree on is a fact, the others are
externals (variant_externals, switched by AspSession.select)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ...model import UNKNOWN, Domain
from .values import Values, q, var


@dataclass(frozen=True)
class State:
    lines: list[str]                                   # the facts
    vars: list                                         # (entity, attribute) in canonical order
    nvars: int
    answerable: dict[tuple[str, str], str]             # (E, a) -> var term: myself does not know it
    ansvals: dict[tuple[str, str], dict[str, Any]]     # (E, a) -> {value term: value}
    variant_externals: list[list[str]]                 # per variant: the init atoms it sets


def state_facts(domain: Domain, variants: tuple, me: str, bm: bool, values: Values) -> State:
    w = _StateWriter(domain, variants, me, bm, values)
    w.run()
    return State(w.out, w.vars, w.nvars, w.answerable, w.ansvals, w.variant_externals)


class _StateWriter:
    def __init__(self, domain: Domain, variants: tuple, me: str, bm: bool, values: Values):
        self.d = domain
        self.variants = variants
        self.me = me
        self.bm = bm
        self.values = values
        self.set_attrs = {a.name for a in domain.attributes if a.is_set}
        self.out: list[str] = []
        self.vars: list = []
        self.nvars = 1
        self.answerable: dict = {}
        self.ansvals: dict = {}
        self.variant_externals: list[list[str]] = [[] for _ in variants]

    def run(self) -> None:
        d = self.d
        agents = d.agents if self.bm else ()
        self.out.append(f"myself({q(self.me)}).")
        if self.bm:
            self.out.append("bm.")
        for i, a in enumerate(d.agents):
            self.out.append(f"agent({q(a)},{i}).")
        holders = [self.me] + [a for a in agents if a != self.me]
        order = 0
        for t in d.types:
            self.out.append(f"etype({q(t.name)}).")
            if t.parent:
                self.out.append(f"subtype({q(t.name)},{q(t.parent)}).")
        for a in d.attributes:
            self.out.append(f"attribute({q(a.owner)},{q(a.name)},{'set' if a.is_set else 'atom'},"
                      f"{'static' if a.static else 'dynamic'},{q(a.value_type)}).")
        for o in d.objects:
            self.out.append(f"object({q(o.name)}). objtype({q(o.name)},{q(o.type)}).")
            for a in d.attributes_of(o.type):
                self.out.append(f"hasattr({q(o.name)},{q(a.name)},{'set' if a.is_set else 'atom'}).")
                self.out.append(f"varord({var(o.name, a.name)},{order}).")
                order += 1
                self.vars.append((o.name, a))
        self.nvars = max(order, 1)
        obj = {o.name: o for o in d.objects}
        vals = self.initial_values(d.initial, holders, obj)
        # a belief sweep (variants): one ground program for every variant. A value they all
        # agree on is a fact; the others are externals init/initm, one per value some variant
        # gives, switched per variant by AspSession.select (variant_externals).
        per = [self.initial_values(v.initial, holders, obj) for v in self.variants]
        for key, v in vals.items():
            if all(p[key] == v for p in per):
                self.emit_initial(key, v)
                continue
            users: dict[str, list[int]] = {}
            for i, p in enumerate(per):
                for atom in self.initial_atoms(key, p[key]):
                    users.setdefault(atom, []).append(i)
            for atom, ids in users.items():
                self.out.append(f"#external {atom}.")
                for i in ids:
                    self.variant_externals[i].append(atom)
        for values in [vals] + per:
            for (h, e, an), v in values.items():
                if self.bm and h == self.me and v == UNKNOWN:
                    self.answerable[(e, an)] = var(e, an)
        self.candidate_answers(obj)

    def initial_values(self, initial, holders, obj) -> dict:
        """S2: the initial statements applied in file order, per agent: (holder, E, a) -> value."""
        d = self.d
        vals: dict[tuple[str, str, str], Any] = {}
        for (e, a) in self.vars:
            for h in holders:
                vals[(h, e, a.name)] = frozenset() if a.is_set else None
        for iv in initial:
            targets = holders if iv.agent is None else [iv.agent if self.bm else self.me]
            if iv.entity not in obj:
                continue
            attrs = [a.name for a in d.attributes_of(obj[iv.entity].type)] if iv.attr is None else [iv.attr]
            for h in targets:
                if h not in holders:
                    continue
                for an in attrs:
                    key = (h, iv.entity, an)
                    if key not in vals:
                        continue
                    if iv.attr is None:
                        vals[key] = UNKNOWN
                    elif iv.op == "<<=":
                        old = vals[key]
                        if not isinstance(old, frozenset):
                            old = frozenset()
                        vals[key] = old | {iv.value}
                    else:
                        v = iv.value
                        if an in self.set_attrs and v is None:
                            v = frozenset()
                        vals[key] = v
        return vals

    def initial_atoms(self, key, v) -> list[str]:
        h, e, an = key
        vs = var(e, an)
        if isinstance(v, frozenset):
            return [f"init({q(h)},{vs},elems)"] + [f"initm({q(h)},{vs},{self.values.val(x)})" for x in sorted(v, key=str)]
        return [f"init({q(h)},{vs},{self.values.val(v)})"]

    def emit_initial(self, key, v) -> None:
        for atom in self.initial_atoms(key, v):
            self.out.append(f"{atom}.")

    def candidate_answers(self, obj) -> None:
        """S12: objects of the attribute's type, NULL, and the world block (of every variant)."""
        d = self.d
        for (e, an), vs in self.answerable.items():
            attr = d.attribute(obj[e].type, an)
            cands = {}
            if attr.is_set:
                # a set answer rebuilds the program (AspSession.answer): no externals
                self.ansvals[(e, an)] = cands
                self.out.append(f"answerable({vs}).")
                continue
            if attr.value_type in ("bool",):
                cands = {self.values.val(True): True, self.values.val(False): False}
            elif attr.value_type not in ("string", "int", "number"):
                for o in d.objects_of(attr.value_type) if attr.value_type != "Entity" else d.objects:
                    cands[self.values.val(o.name)] = o.name
            cands["null"] = None
            for dom in (d,) + self.variants:
                for iv in (dom.problem.world if dom.problem else ()):
                    if iv.entity == e and iv.attr == an and iv.op == "=":
                        cands[self.values.val(iv.value)] = iv.value
            self.ansvals[(e, an)] = cands
            self.out.append(f"answerable({vs}).")
            for s in cands:
                self.out.append(f"ansval({vs},{s}).")
