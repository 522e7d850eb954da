"""The domain reified as clingo facts (potassco style), and the tables to read a model back.

Python does only what grounding needs and nothing that plans: it enumerates the ground tasks
reachable from the problem's tasks (every binding candidate of the right type, every argument
tuple that a subtask can receive), expands FORALL / EXIST over the objects (declaration order),
substitutes parameters, computes costs and durations (S24: functions of the arguments only,
translator/costs.py) and SELECTORDERED orders, and hash-conses every condition and term node so
that equal ground sub-conditions are evaluated once per tick. Which alternative, which candidate,
which linearization, which communication, which question, and every state and belief, are
decided by the encodings (encodings/*.lp).

Every user name is a clingo string ("JIDO"); values: "E" entity, s("text") string, num(N)
number scaled by the number scale NS (S23), true/false, null (NULL), unknown, known,
attr("a") an attribute name. A state variable is var("E","a").

Fact vocabulary (see encodings/*.lp for the rules that read them):
  myself(M). bm.                       myself's name; belief management on (S3)
  agent(A,I).                          agents in declaration order
  etype(T). subtype(T,S). attribute(T,A,atom|set,static|dynamic,VT). object(E). objtype(E,T).
  hasattr(E,A,atom|set). varord(V,O).  state variables and their canonical order (S9)
  init(Ag,V,X). initm(Ag,V,X).         initial value / set member per agent (S2)
  answerable(V). ansval(V,X).          variables myself does not know initially, candidate answers
  task(G,T). prim(G). comp(G).         ground tasks: G a number, T = t("Name",args...) what it stands for
  goal(G,R).                           method goal (condition root R)
  alt(G,P,I,R).                        alternative I of G: partial decomposition P, preconditions R
  bsel(P,Q,R). bonce(P,Q,Rank,R).      SELECT / SELECTONCE-SELECTORDERED candidate Q of P, filter R
  full(P). dlen(P,M). dsub(P,J,G). dafter(P,J,J2).  a full decomposition P: subtask J is G,
                                       J comes after J2 (the encoding chooses a linearization)
  dtotal(P).                           P's orderings admit only the written order (no dafter)
  bneed(Q,O). tobj(G,O).               interchangeable objects (symmetry.lp): candidate Q gives a
                                       subtask an object whose predecessor O must be named first;
                                       ground task G names predecessor O
  dsym(P,J,J2). rsym(J,J2).            subtasks (root tasks) J < J2 are interchangeable: the same
                                       ground task under the same orderings (symmetry)
  rtask(J,G). rafter(J,J2). rootlen(M). the problem's tasks (S13)
  rrange(J,Lo,Hi).                     the positions root task J can take under the orderings
  pre(G,R). participant(G,P,I). actor(G,P). cost(G,C). comm(G,Type).
  sreads(G). sread(G,V).               the variables G's preconditions read, when static
  commact(Type,P,E,T,G).               communication action G of Type to P about E.T (T null: all)
  qact(Q,V,G).                         the question action asking Q about V
  eff(G,I,Op,TB,TAg,A,VN). eguard(G,I,R,pos|neg).   leaf effects in written order, their guards
  swrite(G,V). satom(G,V,X). sset(G,V). sin(G,V,X). stouch(G,V,X).
                                                   or their net result, when it is static
  tconst(N,X). tattr(N,B,A). tbel(N,B,AgN,A). tsize(N,S).  terms
  ccmp(N,Op,L,R). cmem(N,X,S,pos|neg). cand(N). cor(N). cnot(N,C). cimp(N,F,B). edge(N,C).
  pgoal(R).                            the problem goal
  ustate(Name,R,Pen,Pri). useq(Name,Pri). effort(Name,A,B,W,Pri). ...   social rules
"""

from __future__ import annotations

import contextlib
import functools
import itertools
from dataclasses import dataclass, field
from fractions import Fraction
from math import lcm
from typing import Any, Optional

from ..costs import MAX_NUMBER, CostEvaluator, ground_name, number_phrase, show_number
from ..errors import HatpError
from ..model import (AGENT, KNOWN, UNKNOWN, And, AttrName, AttrRef, BeliefLit, Binding, Call,
                     Compare, Domain, EffortBalancing, ForallEff, IfEff, IntricateLinks, Lit,
                     Member, Myself, Not, ObjRef, Or, Quant, SetAdd, SetRemove, Assign, Size,
                     StrVal, Subtask, UndesirableSequence, UndesirableState, Var, WastedTime,
                     NOPOS)
from ..options import PlanOptions
from . import projection
from .commute import commute_facts
from .translate.values import NOMYSELF, Values, decimals, name_literal, num_text, q
from .translate.domain_index import DomainIndex
from .translate.static import UNDECIDED, StaticEvaluator
from .translate.conditions import ConditionWriter
from .translate.reads import Reads
from .translate.effects import EffectWriter
from .translate.divergence import Divergence, may_become_unknown
from .translate.network import GroundTask, Network
from .translate import costs as C, nesting, windows
from .translate.bounds import Bounds
from .translate.social import kept_rules, social_facts
from .translate.graphs import interchangeable, predecessors, same_orderings, strongly_connected, written_order_forced


@dataclass
class Facts:
    text: str
    ns: int                            # number scale of values (S23)
    unit: int                          # objective unit: weights are value * unit
    unit_cost: int                     # scale of costs
    unit_time: int                     # scale of durations
    horizon: int                       # ticks
    horizon_exact: bool = True         # the horizon bounds every branch (else a cap)
    tasks: dict[str, GroundTask] = field(default_factory=dict)      # sym -> task
    dls: dict[int, tuple[int, int, tuple[str, ...]]] = field(default_factory=dict)  # P -> (alt, P, subtask syms)
    dec_task: dict[int, str] = field(default_factory=dict)
    roots: tuple = ()
    step_rules: str = ""
    min_ticks: int = 1
    cost_floor: Optional[int] = None   # no plan costs less (None: no such bound)
    costs: dict[str, Any] = field(default_factory=dict)
    durations: dict[str, tuple] = field(default_factory=dict)
    # sym -> the variables its preconditions read, when static (sread facts): the decoder adds
    # them to the step's reads, so that stepread/2 need not be ground for them (show.lp)
    static_reads: dict[str, tuple[str, ...]] = field(default_factory=dict)
    answerable: dict[tuple[str, str], str] = field(default_factory=dict)   # (E,a) -> var symbol
    ansvals: dict[tuple[str, str], dict[str, Any]] = field(default_factory=dict)  # (E,a) -> {value sym: value}
    myself: str = NOMYSELF
    rules: list = field(default_factory=list)      # social rules kept (not disabled)
    top: int = 2                       # top/1: questions at levels top and top + 1 (objective.lp)
    variant_externals: list = field(default_factory=list)   # per variant: the init atoms it sets


class Reifier:
    def __init__(self, domain: Domain, options: PlanOptions, variants: tuple = ()):
        # variants: domains equal to `domain` but for their initial statements and world
        # block (a belief sweep); the initial values they disagree on become externals
        self.variants = tuple(variants)
        self.variant_externals: list[list[str]] = [[] for _ in self.variants]
        self.d = domain
        self.o = options
        self.ev = CostEvaluator(domain)
        self.me = domain.myself or NOMYSELF
        self.bm = domain.myself is not None
        self.out: list[str] = []
        self.ns = C.number_scale(domain, self.variants)
        self.ix = DomainIndex(domain, self.me)
        self.set_attrs = self.ix.set_attrs
        self.objects_of, self.object = self.ix.objects_of, self.ix.object
        self.action_of, self.attributes_of = self.ix.action_of, self.ix.attributes_of
        self.ground_args, self.term_value = self.ix.ground_args, self.ix.term_value
        self._orderings: dict[int, tuple] = {}    # id(decomposition) -> orderings()
        self.tasks: dict[str, GroundTask] = {}
        self.sread_terms: dict[str, tuple[str, ...]] = {}   # sym -> sread terms (decode)
        self.task_ids: dict[str, str] = {}      # term t(name, args...) -> its number
        self.task_terms: dict[str, str] = {}    # number -> term
        self.plain_tasks: dict[tuple, str] = {}  # (name, object names) -> number (use_task)
        self.pending: list[str] = []
        self.partial_id = 0
        self.dls = {}
        self.dec_task = {}
        self.full_decs: dict[int, tuple] = {}   # full partial -> (task, subtasks, total, conds)
        self.task_children: dict[str, list[list[str]]] = {}   # for the horizon bound
        self._fewest: Optional[dict[str, int]] = None             # fewest_ticks, once computed
        self._fewacts: Optional[dict[str, int]] = None            # fewest_actions, once computed
        self.questions = 0    # qact facts: question actions that can be inserted
        self.dec_children: dict[str, list] = {}
        self.free_decs: dict[str, list] = {}     # dec_children whose conditions are static truths
        self.st = StaticEvaluator(self.ix, self.me, self.bm, self.variants)
        self.static_values = self.st.values
        self.static_value, self.static_term, self.reified_value = self.st.value, self.st.term, self.st.reified
        self.dead_decomposition = self.st.dead_decomposition
        self.cw = ConditionWriter(Values(self.ns), self.st, self.ix, self.me, self.out)
        self.cond, self.term, self.in_stage = self.cw.cond, self.cw.term, self.cw.in_stage
        self.static_reads, self.attr_name = self.cw.static_reads, self.cw.attr_name
        self.rd = Reads(self.ix, self.st)
        self._reads_of, self._read_key = self.rd.reads_of, self.rd.read_key
        self.ew = EffectWriter(self.cw, self.st, self.ix, self.rd, Values(self.ns), self.bm, self.out)
        # interchangeable objects (symmetry.py): each class member -> the one before it
        self.pred = domain.predecessors() if options.symmetry else {}
        self.named_first = set(self.pred.values())
        self.class_index = {o: j for c in (domain.interchangeable if options.symmetry else ())
                            for j, o in enumerate(c)}
        self.class_type = {o.name: o.type for o in domain.objects if o.name in self.class_index}
        self._named_before: dict[tuple, float] = {}     # (ground task, type) -> bound
        self._gives: dict[str, dict[str, float]] = {}   # type -> gives()
        self._root_bounds: dict[str, list[tuple[float, float]]] = {}   # type -> root_bounds()
        self._root_order: Optional[tuple[dict, dict]] = None   # root_order()

    # ------------------------------------------------------------------ values
    def val(self, v) -> str:
        if type(v) is str:              # an object name, by far the most frequent
            return name_literal(v)
        if v is None:
            return "null"
        if v == UNKNOWN:
            return "unknown"
        if v == KNOWN:
            return "known"
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, Fraction)):
            n = Fraction(v) * self.ns
            if n.denominator != 1:
                raise HatpError(NOPOS, f"number {v} has more decimals than the domain allows")
            return f"num({int(n)})"
        if isinstance(v, StrVal):
            return f"s({q(v.text)})"
        if isinstance(v, AttrName):
            return f"attr({q(v.name)})"
        if isinstance(v, str):
            return q(v)
        raise HatpError(NOPOS, f"value {v!r} cannot be used here")

    def var(self, e: str, a: str) -> str:
        return f"var({q(e)},{q(a)})"

    def emit(self, s: str) -> None:
        self.out.append(s)

    # ------------------------------------------------------------------ state
    def state(self) -> None:
        d = self.d
        agents = d.agents if self.bm else ()
        self.emit(f"myself({q(self.me)}).")
        if self.bm:
            self.emit("bm.")
        for i, a in enumerate(d.agents):
            self.emit(f"agent({q(a)},{i}).")
        holders = [self.me] + [a for a in agents if a != self.me]
        order = 0
        self.vars = []
        for t in d.types:
            self.emit(f"etype({q(t.name)}).")
            if t.parent:
                self.emit(f"subtype({q(t.name)},{q(t.parent)}).")
        for a in d.attributes:
            self.emit(f"attribute({q(a.owner)},{q(a.name)},{'set' if a.is_set else 'atom'},"
                      f"{'static' if a.static else 'dynamic'},{q(a.value_type)}).")
        for o in d.objects:
            self.emit(f"object({q(o.name)}). objtype({q(o.name)},{q(o.type)}).")
            for a in d.attributes_of(o.type):
                self.emit(f"hasattr({q(o.name)},{q(a.name)},{'set' if a.is_set else 'atom'}).")
                self.emit(f"varord({self.var(o.name, a.name)},{order}).")
                order += 1
                self.vars.append((o.name, a))
        self.nvars = max(order, 1)
        obj = {o.name: o for o in d.objects}
        vals = self.initial_values(d.initial, holders, obj)
        self.init_vals = vals
        self.answerable = {}
        self.ansvals = {}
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
                self.emit(f"#external {atom}.")
                for i in ids:
                    self.variant_externals[i].append(atom)
        for values in [vals] + per:
            for (h, e, an), v in values.items():
                if self.bm and h == self.me and v == UNKNOWN:
                    self.answerable[(e, an)] = self.var(e, an)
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
        vs = self.var(e, an)
        if isinstance(v, frozenset):
            return [f"init({q(h)},{vs},elems)"] + [f"initm({q(h)},{vs},{self.val(x)})" for x in sorted(v, key=str)]
        return [f"init({q(h)},{vs},{self.val(v)})"]

    def emit_initial(self, key, v) -> None:
        for atom in self.initial_atoms(key, v):
            self.emit(f"{atom}.")

    def candidate_answers(self, obj) -> None:
        """S12: objects of the attribute's type, NULL, and the world block (of every variant)."""
        d = self.d
        for (e, an), vs in self.answerable.items():
            attr = d.attribute(obj[e].type, an)
            cands = {}
            if attr.is_set:
                # a set answer rebuilds the program (AspSession.answer): no externals
                self.ansvals[(e, an)] = cands
                self.emit(f"answerable({vs}).")
                continue
            if attr.value_type in ("bool",):
                cands = {self.val(True): True, self.val(False): False}
            elif attr.value_type not in ("string", "int", "number"):
                for o in d.objects_of(attr.value_type) if attr.value_type != "Entity" else d.objects:
                    cands[self.val(o.name)] = o.name
            cands["null"] = None
            for dom in (d,) + self.variants:
                for iv in (dom.problem.world if dom.problem else ()):
                    if iv.entity == e and iv.attr == an and iv.op == "=":
                        cands[self.val(iv.value)] = iv.value
            self.ansvals[(e, an)] = cands
            self.emit(f"answerable({vs}).")
            for s in cands:
                self.emit(f"ansval({vs},{s}).")

    # ------------------------------------------------------------------ tasks
    def task_sym(self, name: str, args: tuple) -> str:
        """A ground task's name in the facts: a number (task/2 gives the term it stands for).
        The term itself, repeated in every fact about the task, made the facts of large
        problems several times longer to write and for clingo to parse (Childsnack p04:
        22 MB, 4 s)."""
        term = "t(" + ",".join([q(name)] + [self.val(a) for a in args]) + ")"
        sym = self.task_ids.get(term)
        if sym is None:
            sym = self.task_ids[term] = str(len(self.task_ids) + 1)
            self.task_terms[sym] = term
        return sym

    def use_task(self, name: str, args: tuple, pos=NOPOS) -> str:
        # a ground task named by object names only (every HDDL subtask) is looked up by its
        # name and arguments before its term is written: Childsnack p04 asks for 230 k
        # subtasks of 2.5 k distinct tasks. Only plain str arguments, since equal values of
        # other types (StrVal "a" and object a, True and 1) are different arguments.
        plain = all(type(a) is str for a in args)
        if plain:
            known = self.plain_tasks.get((name, args))
            if known is not None:
                return known
        sym = self.task_sym(name, args)
        if plain:
            self.plain_tasks[(name, args)] = sym
        if sym not in self.tasks:
            m = self.d.method(name)
            a = self.d.action(name)
            if m is None and a is None:
                raise HatpError(pos, f"unknown task {name}")
            if m is not None and len(m.params) != len(args) or a is not None and len(a.params) != len(args):
                raise HatpError(pos, f"{name} takes {len((m or a).params)} arguments")
            comm = None
            if a is not None and a.is_comm:
                comm = next((k for k, v in self.d.belief_management if v == name), "information")
            self.tasks[sym] = GroundTask(name, args, sym, a is not None, comm if a is not None and a.is_comm else None)
            self.pending.append(sym)
        return sym

    def roots(self) -> None:
        p = self.d.problem
        tasks = p.tasks if p else ()
        self.root_syms = []
        ids = [s.id for s in tasks]
        self.root_after = {j: [ids.index(a) for a in s.after if a in ids] for j, s in enumerate(tasks)}
        for j, s in enumerate(tasks, 1):
            sym = self.use_task(s.task, self.ground_args(s, {}), s.pos)
            self.root_syms.append(sym)
            self.emit(f"rtask({j},{sym}).")
            for a in self.root_after[j - 1]:
                self.emit(f"rafter({j},{a + 1}).")
        before = {j: set(a) for j, a in self.root_after.items()}
        for j, j2 in interchangeable(self.root_after, self.root_syms):
            self.emit(f"rsym({j + 1},{j2 + 1}).")
            before[j2].add(j)
        # rrange(J,Lo,Hi): the positions root task J can take, after every task that must
        # precede it (orderings and the interchangeable tasks' order, transitively) and
        # before every one that must follow. Without it every root task's position was a
        # choice over all M, so each root, and every subtask under it, was ground at every
        # height of the list, though a total order leaves one (clean-table with 8 ordered
        # tapes: each PickObject at 8 heights).
        preds = {j: predecessors(before, j) for j in before}
        succs = {j: {i for i in before if j in preds[i]} for j in before}
        for j in before:
            self.emit(f"rrange({j + 1},{len(preds[j]) + 1},{len(tasks) - len(succs[j])}).")
        self.emit(f"rootlen({len(tasks)}).")
        if p and p.goal is not None:
            self.emit(f"pgoal({self.cond(p.goal, {})}).")

    def expand_all(self) -> None:
        while self.pending:
            sym = self.pending.pop()
            gt = self.tasks[sym]
            self.emit(f"task({sym},{self.task_terms[sym]}).")
            for o in dict.fromkeys(a for a in gt.args if type(a) is str and a in self.named_first):
                self.emit(f"tobj({sym},{self.val(o)}).")
            if gt.primitive:
                self.action(gt)
            else:
                self.method(gt)

    def method(self, gt: GroundTask) -> None:
        m = self.d.method(gt.name)
        env = {p.name: a for p, a in zip(m.params, gt.args)}
        self.emit(f"comp({gt.sym}).")
        if m.goal is not None:
            self.emit(f"goal({gt.sym},{self.cond(m.goal, env)}).")
        kids_all: list[list[str]] = []
        for ai, dec in enumerate(m.alternatives):
            static = self.static_value(dec.preconditions, env)
            if static is False or (not dec.bindings and self.dead_decomposition(dec, env)):
                continue        # never a branch: its preconditions or an action never hold
            p0 = self.new_partial()
            self.emit(f"alt({gt.sym},{p0},{ai},{self.cond(dec.preconditions, env)}).")
            self.bindings(gt, ai, dec, 0, p0, env, kids_all, static is True, ((dec.preconditions, env),))
        self.task_children[gt.sym] = kids_all

    # ------------------------------------------------------------------ static filters
    def new_partial(self) -> int:
        self.partial_id += 1
        return self.partial_id

    def orderings(self, dec) -> tuple[dict[int, list[int]], bool, list[tuple[int, int]]]:
        """A decomposition's orderings (subtask index -> the indexes it comes after), whether
        they force the written order, and the pairs of subtasks under the same orderings
        (same_orderings); the same for every binding of its variables."""
        r = self._orderings.get(id(dec))
        if r is None:
            ids = [s.id for s in dec.subtasks]
            after = {j: [ids.index(a) for a in st.after if a in ids] for j, st in enumerate(dec.subtasks)}
            total = written_order_forced(after)
            r = self._orderings[id(dec)] = (after, total, [] if total else same_orderings(after, len(ids)))
        return r

    def bindings(self, gt, ai, dec, bi, p, env, kids_all, free: bool = False, conds: tuple = ()) -> None:
        # free: every condition on the way to this decomposition holds in every state, so
        # whether it is a branch does not depend on the state (nests()); conds: those
        # conditions, each with its environment (projection.py)
        if bi == len(dec.bindings):
            self.emit(f"full({p}).")
            subs = [self.use_task(s.task, self.ground_args(s, env), s.pos) for s in dec.subtasks]
            self.dec_task[p] = gt.sym
            self.dls[p] = (ai, p, tuple(subs))
            self.emit(f"dlen({p},{len(subs)}).")
            after, total, same = self.orderings(dec)
            self.full_decs[p] = (gt.sym, tuple(subs), total, conds)
            if total:
                self.emit(f"dtotal({p}).")
            for j, sym in enumerate(subs, 1):
                self.emit(f"dsub({p},{j},{sym}).")
                if not total:
                    for a in after[j - 1]:
                        self.emit(f"dafter({p},{j},{a + 1}).")
            for j, j2 in same:
                if subs[j] == subs[j2]:
                    self.emit(f"dsym({p},{j + 1},{j2 + 1}).")
            kids_all.append(list(subs))
            self.dec_children.setdefault(gt.sym, []).append((tuple(subs), None if total else after))
            if free:
                self.free_decs.setdefault(gt.sym, []).append((tuple(subs), None if total else after))
            return
        b: Binding = dec.bindings[bi]
        cands = list(self.objects_of(b.type))
        if b.mode == "selectordered":
            keyed = []
            for o in cands:
                e2 = dict(env)
                e2[b.var] = o.name
                keyed.append((self.ev.order_key(b.order_fn, e2), o))
            keyed.sort(key=lambda t: t[0], reverse=(b.order_dir == ">"))
            cands = [o for _, o in keyed]
        for rank, o in enumerate(cands, 1):
            if b.mode == "select" and o.name in self.class_index and self.too_late(gt, dec, bi, o):
                continue        # never named in time (symmetry.lp): no candidate
            e2 = dict(env)
            e2[b.var] = o.name
            static = self.static_value(b.filter, e2)
            if b.mode == "select" and (static is False or (
                    bi + 1 == len(dec.bindings) and self.dead_decomposition(dec, e2))):
                continue        # never a branch (SELECT only: SELECTONCE's ranks stay contiguous)
            with self.in_stage(bi + 1):
                r = self.cond(b.filter, e2)
            qn = self.new_partial()
            if b.mode == "select":
                self.emit(f"bsel({p},{qn},{r}).")
                before = self.pred.get(o.name)
                if before is not None and self.names_first(gt, dec, bi, env, before):
                    self.emit(f"bneed({qn},{self.val(before)}).")
            else:
                self.emit(f"bonce({p},{qn},{rank},{r}).")
            self.bindings(gt, ai, dec, bi + 1, qn, e2, kids_all, free and static is True,
                          conds + ((b.filter, e2),))

    # ------------------------------------------------------------------ interchangeable objects
    # The j-th member of a class (from 0) can be given to a subtask only once the j before it
    # are named (symmetry.lp). How many objects of a type can be named before a ground task is
    # decomposed has a bound that needs no state: each binding that gives a subtask names at
    # most one object, a task's subtree has at most so many such bindings (gives), and the
    # root tasks that can come before it have theirs. A candidate past the bound is never
    # reachable, so its facts are not written (Childsnack p05: 59 k decompositions, 14 k kept).

    def gives(self, type_name: str) -> dict[str, float]:
        """Task name -> the most objects of the type its subtree can give subtasks (inf on a
        cycle through methods)."""
        g = self._gives.get(type_name)
        if g is not None:
            return g
        g = self._gives[type_name] = {}
        INF = float("inf")
        state: dict[str, int] = {}

        def of(name: str) -> float:
            if name in g:
                return g[name]
            m = self.d.method(name)
            if m is None:
                return 0
            if state.get(name) == 1:
                return INF
            state[name] = 1
            best = 0.0
            for alt in m.alternatives:
                svars = alt.subtask_vars
                n = sum(1 for b in alt.bindings
                        if b.var in svars and self.d.is_subtype(type_name, b.type))
                best = max(best, n + sum(of(st.task) for st in alt.subtasks))
            state[name] = 2
            g[name] = best
            return best

        for m in self.d.methods:
            of(m.name)
        return g

    def named_before(self, gt, type_name: str) -> float:
        """At most how many objects of the type are named before `gt` is decomposed."""
        key = (gt.sym, type_name)
        r = self._named_before.get(key)
        if r is not None:
            return r
        roots = self.d.problem.tasks if self.d.problem else ()
        reach, _ = self.root_order()
        r = 0.0
        for i, (rt, (as_root, inside)) in enumerate(zip(roots, self.root_bounds(type_name))):
            if self.root_syms[i] == gt.sym:
                r = max(r, as_root)
            if gt.name in reach.get(rt.task, ()):
                r = max(r, inside)
        self._named_before[key] = r
        return r

    def root_bounds(self, type_name: str) -> list[tuple[float, float]]:
        """Per root task: at most how many objects of the type are named before it is
        decomposed (by the roots that need not come after it), and before any task in its
        subtree is (those and its own subtree's)."""
        b = self._root_bounds.get(type_name)
        if b is None:
            g = self.gives(type_name)
            roots = self.d.problem.tasks if self.d.problem else ()
            _, after = self.root_order()
            b = []
            for i, rt in enumerate(roots):
                others = sum(g.get(x.task, 0) for j, x in enumerate(roots)
                             if j != i and i not in after.get(j, ()))
                b.append((others, others + g.get(rt.task, 0)))
            self._root_bounds[type_name] = b
        return b

    def root_order(self) -> tuple[dict, dict]:
        """(compound task name -> the task names strictly below it, root index j -> the roots
        j comes after, transitively)."""
        if self._root_order is None:
            below = {m.name: {st.task for alt in m.alternatives for st in alt.subtasks}
                     for m in self.d.methods}
            reach: dict[str, set] = {}
            for m in self.d.methods:
                seen, todo = set(), list(below[m.name])
                while todo:
                    x = todo.pop()
                    if x not in seen:
                        seen.add(x)
                        todo.extend(below.get(x, ()))
                reach[m.name] = seen
            after = {j: set(v) for j, v in self.root_after.items()}
            changed = True
            while changed:
                changed = False
                for j in after:
                    more = set().union(*(after[a] for a in after[j])) - after[j]
                    if more:
                        after[j] |= more
                        changed = True
            self._root_order = (reach, after)
        return self._root_order

    def too_late(self, gt, dec, bi, o) -> bool:
        """Binding bi of `dec` cannot give a subtask the class member o in time."""
        b = dec.bindings[bi]
        svars = dec.subtask_vars
        if b.var not in svars:
            return False
        t = self.class_type[o.name]
        earlier = sum(1 for x in dec.bindings[:bi] if x.var in svars and self.d.is_subtype(t, x.type))
        return self.class_index[o.name] > self.named_before(gt, t) + earlier

    def names_first(self, gt, dec, bi, env, before: str) -> bool:
        """Binding bi gives a subtask an object whose class predecessor `before` is neither an
        argument of the task nor given to a subtask by an earlier binding: then `before` must
        have been named by a task on the list first (symmetry.py, symmetry.lp)."""
        svars = dec.subtask_vars
        if dec.bindings[bi].var not in svars or before in gt.args:
            return False
        return not any(env.get(b.var) == before for b in dec.bindings[:bi] if b.var in svars)

    def action(self, gt: GroundTask) -> None:
        a = self.d.action(gt.name)
        env = {p.name: v for p, v in zip(a.params, gt.args)}
        sym = gt.sym
        self.emit(f"prim({sym}).")
        # with belief management an inserted communication action's preconditions are nodes
        # of their own: shared with the front action's, their evaluation (which the inserted
        # action's occurrence demands) supported the reads that decide the insertion
        # (occurs -> ctx -> need -> reads -> gread -> incons -> commneed -> occurs), a loop
        # of about 100 atoms per tick in clean_table_7 (4,318 atoms at 9 ticks)
        with self.in_stage("comm" if a.is_comm and self.bm else self.cw.stage):
            pre = self.cond(a.preconditions, env)
        self.emit(f"pre({sym},{pre}).")
        # without belief management the reads of the preconditions matter only to the plan's
        # links (stepread): when they are static, they are facts (conditions.lp, show.lp)
        sr = None if self.bm else self.static_reads(pre)
        if sr is not None:
            self.emit(f"sreads({sym}).")
            self.sread_terms[sym] = tuple(sorted(sr))
            for v in sorted(sr):
                self.emit(f"sread({sym},{v}).")
        seen = set()
        parts = []
        for i in a.participant_indexes:
            ag = gt.args[i]
            if ag in seen or not isinstance(ag, str):
                continue
            seen.add(ag)
            parts.append(ag)
            self.emit(f"participant({sym},{q(ag)},{i}).")
        if parts:
            self.emit(f"actor({sym},{q(parts[0])}).")
        if gt.comm:
            self.emit(f"comm({sym},{gt.comm}).")
        c = self.ev.cost(a, gt.args)
        lo, hi = self.ev.duration(a, gt.args)
        self.costs[sym] = c
        self.durs[sym] = (lo, hi)
        # effects, leaves in written order; a communication action first applies E(B).T = E(A).T
        effs = list(a.effects)
        if a.is_comm:
            pa, pb, pe, pt = a.params
            effs = [Assign(AttrRef(Var(pe.name), Var(pt.name), Var(pb.name)),
                           AttrRef(Var(pe.name), Var(pt.name), Var(pa.name)))] + effs
        copied = self.ew.write(sym, a, effs, env, parts)
        if copied is not None:
            self.sread_terms[sym] = copied

    def network(self) -> Network:
        return Network(self.d, self.tasks, self.task_terms, self.plain_tasks, tuple(self.root_syms),
                       self.root_after, self.dls, self.dec_task, self.full_decs, self.task_children,
                       self.dec_children, self.free_decs, self.costs, self.durs, self.sread_terms,
                       self.questions, frozenset(self.named_first))

    def _ground_actions(self):
        """(sym, ground task, action, parameter environment) of every ground primitive."""
        for sym, gt in self.tasks.items():
            if gt.primitive:
                a = self.d.action(gt.name)
                yield sym, gt, a, {p.name: v for p, v in zip(a.params, gt.args)}

    # ------------------------------------------------------------------ communication
    def communication(self) -> None:
        if not self.bm:
            return
        d = self.d
        read_attrs = set()
        def walk(x):
            if isinstance(x, AttrRef):
                if isinstance(x.attr, str):
                    read_attrs.add(x.attr)
                walk(x.base)
            elif isinstance(x, (tuple, list)):
                for y in x:
                    walk(y)
            elif hasattr(x, "__dataclass_fields__"):
                for f in x.__dataclass_fields__:
                    if f != "pos":
                        walk(getattr(x, f))
        for a in d.actions:
            if not a.is_comm:
                walk(a.preconditions)
        others = [a for a in d.agents if a != self.me]
        for kind in ("information", "contradiction"):
            name = d.comm_action(kind)
            if name is None or d.action(name) is None:
                continue
            for p in others:
                for o in d.objects:
                    attrs = [a.name for a in d.attributes_of(o.type) if a.name in read_attrs]
                    if not attrs:
                        continue
                    for an in attrs + ([None] if kind == "information" else []):
                        t = AttrName(an) if an is not None else None
                        sym = self.use_task(name, (self.me, p, o.name, t))
                        self.tasks[sym].comm = kind
                        self.emit(f"commact({kind},{q(p)},{q(o.name)},{self.val(t)},{sym}).")
        name = d.comm_action("question")
        if name is not None and d.action(name) is not None:
            # the variables a question can be about: those myself does not know initially
            # (answerable: the answer is an external) and those an effect may make unknown
            # to myself (an answer about one of these rebuilds the program)
            ground = [(a, gt.args, env) for _, gt, a, env in self.network().ground_actions()]
            variables = [(e, a.name) for e, a in self.vars]
            lost = may_become_unknown(self.me, ground, self.answerable, variables)
            askable = dict(self.answerable)
            for e, an in variables:
                if (e, an) in lost and (e, an) not in askable:
                    askable[(e, an)] = self.var(e, an)
            for (e, an), vs in askable.items():
                for p in others:
                    sym = self.use_task(name, (self.me, p, e, AttrName(an)))
                    self.tasks[sym].comm = "question"
                    self.emit(f"qact({q(p)},{vs},{sym}).")
                    self.questions += 1

    # ------------------------------------------------------------------ social rules
    # ------------------------------------------------------------------ all
    def run(self) -> Facts:
        self.costs = {}
        self.durs = {}
        self.state()
        self.roots()
        self.expand_all()
        self.communication()
        self.expand_all()
        net = self.network()
        self.dv = Divergence(net, self.ix, self.st, self.rd, self.bm, self.variants)
        self.divergence = self.dv.divergence
        self.prim_comm_bound = self.dv.comm_bounds()
        bounds = Bounds(net, self.o, self.prim_comm_bound)
        self.fewest_ticks = bounds.fewest_ticks
        if not self.questions:
            # no question action: a read of a variable myself does not know ends its branch
            # without a plan, so a branch ends well only by executing its whole list
            self.emit("noquestion.")
        sc = C.scale(net, self.o)
        self.out.extend(C.cost_facts(net, sc))
        least = None if self.o.first else bounds.least_cost_of(sc.unit)
        lines, leastcost_max = C.least_cost_facts(net, least)
        self.out.extend(lines)
        self.kept_rules = list(kept_rules(self.d, self.o))
        soc = social_facts(tuple(self.kept_rules), self.d, self.cw, sc, Values(self.ns), self.out)
        lines, rootcost, dextra_max = C.prepaid_facts(net, least, sc.unit)
        self.out.extend(lines)
        charges = C.Charges(least is not None, rootcost, dextra_max, leastcost_max)
        self.out.extend(nesting.nests(net, self.o, self.bm, soc.rules))
        self.out.extend(commute_facts(self))     # S25, encodings/reduction.lp
        for p, (e, a), x in projection.preferences(self):
            kind = "hprefm" if a in self.set_attrs else "hpref"
            self.emit(f"{kind}({p},{self.var(e, a)},{self.val(x)}).")
        h = bounds.h
        import sys
        old = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old, 20000))
        try:
            lines, last = windows.windows(bounds, net, self.root_after, self.dec_children, self.o.max_steps)
        finally:
            sys.setrecursionlimit(old)
        self.out.extend(lines)
        if soc.needlinks:
            self.out.extend(windows.read_ends(net, self.rd, self.ix, last))
        C.check_ranges(net, self.o, h, sc, soc.top, soc.rules, charges,
                       None if self.o.first else bounds.least_cost_of(sc.unit))
        self.emit(f"#const horizon={h}.")
        self.emit(f"#const maxlist={bounds.list_bound()}.")
        self.emit(f"#const maxsteps={self.o.max_steps}.")
        self.emit(f"#const nestwin={nesting.NEST_WINDOW}.")
        self.emit(f"#const maxdepth={self.o.depth_bound}.")
        if self.o.depth_bound < min(h, bounds.max_tree_depth()) and not bounds.depth_bound_redundant():
            self.emit("usedepth.")
        self.emit(f"#const nvars={self.nvars}.")
        self.emit(f"#const ns={self.ns}.")
        f = Facts(text="\n".join(self.out) + "\n", ns=self.ns, unit=sc.unit, unit_cost=sc.unit_cost,
                  unit_time=sc.unit_time, horizon=h)
        f.horizon_exact = bounds.exact
        f.tasks = self.tasks
        f.dls = self.dls
        f.dec_task = self.dec_task
        f.roots = tuple(self.root_syms)
        f.cost_floor = bounds.cost_floor(bounds.least_cost_of(sc.unit), soc.rules)
        f.step_rules = "\n".join(soc.step_rules) + "\n"
        f.min_ticks = bounds.min_ticks()
        f.costs = self.costs
        f.static_reads = self.sread_terms
        f.durations = self.durs
        f.answerable = self.answerable
        f.ansvals = self.ansvals
        f.myself = self.me
        f.rules = list(soc.rules)
        f.top = soc.top
        f.variant_externals = self.variant_externals
        return f


def reify(domain: Domain, options: PlanOptions, variants: tuple = ()) -> Facts:
    """The domain as facts. With variants (domains that differ from it only in their initial
    statements and world block), one program for all of them: see AspSession.select."""
    return Reifier(domain, options, variants).run()


def domain_facts(domain: Domain, options: PlanOptions) -> str:
    """The domain reified as facts (the interface of architecture.md)."""
    return reify(domain, options).text
