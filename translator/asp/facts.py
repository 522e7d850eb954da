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
        self.ns = self._number_scale()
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
    def _number_scale(self) -> int:
        """10 ** the most decimals of a number value of the domain (S23); every value, so
        scaled, must fit clingo's 32-bit integers (num(N) terms): else a positioned error."""
        d = 0
        seen: list[tuple[Any, Any]] = []      # (number, position)
        where = [self.d.pos]

        def visit(v):
            nonlocal d
            if isinstance(v, (int, Fraction)) and not isinstance(v, bool):
                seen.append((v, where[0]))
            if isinstance(v, Fraction) and not isinstance(v, bool):
                d = max(d, decimals(v))
        statements = []
        for dom in (self.d,) + self.variants:
            world = dom.problem.world if dom.problem else ()
            statements += list(dom.initial) + list(world)   # world values answer questions (S12)
        for iv in statements:
            where[0] = iv.pos
            if isinstance(iv.value, frozenset):
                for x in iv.value:
                    visit(x)
            else:
                visit(iv.value)

        def walk(x):
            if isinstance(x, Lit):
                where[0] = x.pos
                visit(x.value)
            elif isinstance(x, tuple):
                for y in x:
                    walk(y)
            elif hasattr(x, "__dataclass_fields__"):
                for f in x.__dataclass_fields__:
                    walk(getattr(x, f))
        walk(self.d.methods)
        walk(tuple(a.preconditions for a in self.d.actions))
        walk(tuple(a.effects for a in self.d.actions))
        walk(self.d.social_rules)
        walk(self.d.problem.goal if self.d.problem else None)
        ns = 10 ** d
        for v, pos in seen:
            if abs(v * ns) > MAX_NUMBER:
                scaled = (f" is {show_number(v * ns)} in the ASP planner's units (x {ns} for the "
                          f"values' {d} decimals), which is" if d else " is")
                raise HatpError(pos, f"{number_phrase(v)}{scaled} beyond clingo's "
                                     f"{MAX_NUMBER} (docs/language.md, \"Numbers and their range\")")
        return ns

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
    def social(self) -> None:
        self.step_rules = []
        self.kept_rules = []
        for r in self.d.social_rules:
            if r.name in self.o.disabled_rules:
                continue
            self.kept_rules.append(r)
        if any(isinstance(r, (WastedTime, IntricateLinks)) for r in self.kept_rules):
            self.emit("sched.")
        self.needlinks = any(isinstance(r, IntricateLinks) for r in self.kept_rules)
        if self.needlinks:
            self.emit("needlinks.")
        prios = sorted({r.priority for r in self.kept_rules} | {1})
        self.top = max(prios) + 1
        self.emit(f"top({self.top}).")
        for r in self.kept_rules:
            if isinstance(r, UndesirableState):
                self.emit(f"ustate({q(r.name)},{self.cond(r.cond, {})},{self.w(r.penalty)},{r.priority}).")
            elif isinstance(r, EffortBalancing):
                ags = list(r.agents)
                for a, b in itertools.combinations(ags, 2):
                    self.emit(f"effort({q(r.name)},{q(a)},{q(b)},{self.wc(r.weight)},{r.priority}).")
            elif isinstance(r, UndesirableSequence):
                self.sequence_rule(r)
            elif isinstance(r, WastedTime):
                for a in r.agents:
                    self.emit(f"wasted({q(r.name)},{q(a)},{self.wt(r.weight)},{r.priority}).")
            elif isinstance(r, IntricateLinks):
                self.emit(f"intricate({q(r.name)},{self.w(r.weight)},{r.priority}).")

    # ------------------------------------------------------------------ nested repeats
    NEST_DEPTH = 4     # expansions from a task to a repeat of it on its leftmost path
    NEST_WINDOW = 4    # entries at or above a repeat's height that encodings/nesting.lp follows

    def nests(self) -> None:
        """Facts for encodings/nesting.lp: the compound tasks that can repeat on their own
        leftmost path (nestable(G,D): within at most D expansions, with no action between).

        Why: a left recursion such as Transport's `get_to -> get_to, drive` with a free
        location lets a branch drive round a cycle (city_loc_0 -> 2 -> 0) inside one task, and
        the solver, which sees the waste only when the horizon runs out, spends its time on
        such branches. A task G done again, from the same state, inside G itself, ending in
        the state G ends in, adds nothing: giving the outer G the inner one's decomposition
        is a plan with fewer ticks and no more actions (docs/semantics.md, "Nested repeats").
        The cut keeps that plan and is sound only where no plan is better for doing more:
        without belief management (nothing else happens between the ticks, no question), no
        social rule (a sequence or a schedule could cost less with more actions) and no
        negative action cost.

        Only decompositions whose conditions hold in every state count as a way back to G:
        where a condition on the state picks the next task, the same pick again from the
        same state is rarely possible (Blocksworld's do_clear clears whatever is on the block:
        never), and following such tasks only cost atoms (21 % more at 60 ticks of
        Blocksworld p02, which then lost its first plan). Fewer tasks followed means fewer
        cuts, never a wrong one."""
        if self.bm or self.kept_rules or self.questions or any(Fraction(c) < 0 for c in self.costs.values()):
            return
        if self.o.first:
            # a first plan needs no proof, and within a horizon with slack a repeat is a plan
            # too: the cut only adds conflicts where the outer task ends. One solve of
            # Transport pfile02 at 64 ticks found its plan in 1.2-1.6 s without the cut and
            # in 27-31 s with it (three seeds); optimal mode proves pfile02-04 with it.
            return
        firsts: dict[str, set[str]] = {g: set() for g in self.dec_children}
        for g, decs in self.free_decs.items():
            out = firsts.setdefault(g, set())
            for subs, after in decs:
                if not subs:
                    continue
                if after is None:
                    cands = [subs[0]]
                else:
                    cands = [s for j, s in enumerate(subs) if not after[j]]
                out.update(c for c in cands if c in self.dec_children)
        for g, d in self.repeats(firsts).items():
            self.emit(f"nestable({g},{d}).")

    def repeats(self, firsts: dict[str, set[str]]) -> dict[str, int]:
        """Compound task -> the most expansions (at most NEST_DEPTH) after which it can be
        on its own leftmost path again. Only tasks on a cycle of the leftmost-subtask graph
        can, so the search runs within its strongly connected components."""
        comp = strongly_connected(firsts)
        found: dict[str, int] = {}
        for g in firsts:
            c = comp[g]
            layer = {g}
            for d in range(1, self.NEST_DEPTH + 1):
                layer = {h for x in layer for h in firsts.get(x, ()) if comp[h] == c}
                if not layer:
                    break
                if g in layer:
                    found[g] = d
        return found

    def sequence_rule(self, r: UndesirableSequence) -> None:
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
        with_comm = any(self.d.action(n) is not None and self.d.action(n).is_comm for n in names)
        rid = q(r.name)
        self.emit(f"useq({rid},{self.w(r.penalty)},{r.priority},{'all' if with_comm else 'plain'}).")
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
                    args.append(q(self.me))
                elif isinstance(t, Lit):
                    args.append(self.val(t.value))
                else:
                    args.append(f"W{i}_{j}")
            key = f"v({','.join(shared)})"
            # tasks are numbers in the facts: the step matches the term task/2 gives. The
            # match is a base rule, ground once (encodings/social.lp: seqat/4 at each tick);
            # as a step rule it scanned task/2 at every tick (9 ms a tick at 16 tapes)
            self.emit(f"seqstep({rid},{i},G,{key}) :- task(G,t({','.join([q(st.action)] + args)})).")
            if i > 0:
                body.append(f"seqnext({rid},{ticks[i-1]},{ticks[i]})")
            body.append(f"seqat({rid},{i},{ticks[i]},{key})")
        # the pattern's last action is at tick k: the rule belongs to part step(k)
        self.step_rules.append(f"seqmatch({rid},{ticks[0]},k) :- {', '.join(body)}.")

    def objective_unit(self) -> int:
        """The objective's unit (S23): the least integer that makes every weight of the weak
        constraints an integer: a cost, a penalty and an intricateLinks weight, an
        effortBalancing weight times a cost in units of 1/unit_cost (wc), a wastedTime weight
        times a time quantum (wt). The least one keeps the scaled numbers far from clingo's
        32-bit bound (check_ranges): a product of the powers of ten of every decimal place
        in use reached 10^7 in the random domains with costs like 2.125."""
        unit = self.unit_cost
        quantum = Fraction(self.tq, self.unit_time)
        for r in self.d.social_rules:
            if r.name in self.o.disabled_rules:
                continue
            if isinstance(r, (UndesirableState, UndesirableSequence)):
                unit = lcm(unit, Fraction(r.penalty).denominator)
            elif isinstance(r, IntricateLinks):
                unit = lcm(unit, Fraction(r.weight).denominator)
            elif isinstance(r, EffortBalancing):
                unit = lcm(unit, self.unit_cost * Fraction(r.weight).denominator)
            elif isinstance(r, WastedTime):
                unit = lcm(unit, (Fraction(r.weight) * quantum).denominator)
        return unit

    # weights in the objective's unit
    def w(self, x) -> int:
        return _exact(Fraction(x) * self.unit)

    def wc(self, x) -> int:      # weight x cost: cost already carries unit_cost
        return _exact(Fraction(x) * self.unit / self.unit_cost)

    def wt(self, x) -> int:      # weight x time: time in quanta of tq / unit_time
        return _exact(Fraction(x) * self.unit * self.tq / self.unit_time)

    def charge_bound(self) -> int:
        """The most the least costs charged along one branch can add up to, in the
        objective's unit (check_ranges): the costs paid in advance (prepaid_costs), or the
        work left of a cut branch (objective.lp), both sums of least costs of entries of the
        task list. V(G) bounds what entering G charges, whatever G expands into: its least
        cost, or for a decomposition its charge max(least(G), the least costs of the
        subtasks) plus what each subtask's own expansion adds beyond its least cost; the
        depth bound ends the expansion as it ends the branch (S17). Actions taken from the
        list add nothing more; inserted communication actions are counted apart."""
        val = self.least_cost_of
        if val is None:
            return 0
        inf = float("inf")

        def least(sym) -> int:
            c = val.get(sym, 0)
            return 0 if c == inf else int(c)

        depth = self.o.depth_bound
        memo: dict[tuple[str, int], int] = {}

        def V(sym, dd):
            key = (sym, dd)
            if key not in memo:
                r = least(sym)
                if not self.tasks[sym].primitive and dd <= depth:
                    for ch in self.task_children.get(sym, []):
                        r = max(r, max(least(sym), sum(least(c) for c in ch))
                                + sum(V(c, dd + 1) - least(c) for c in ch))
                memo[key] = r
            return memo[key]
        import sys
        old = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old, 20000))
        try:
            return sum(V(r, 1) for r in self.root_syms)
        finally:
            sys.setrecursionlimit(old)

    # ------------------------------------------------------------------ the range of numbers
    # the longest schedule, in time quanta, that the thresholds of schedule.lp may be ground
    # for (check_ranges): they are ground once per tick and quantum, so the program grows
    # with the durations' length, not only with the plan's
    SCHEDULE_LIMIT = 65536

    def check_ranges(self) -> None:
        """Every number the ASP planner turns into arithmetic fits clingo's 32-bit signed
        integers (gringo's terms and clasp's weights and sums wrap beyond), and the schedule's
        thresholds stay within SCHEDULE_LIMIT quanta; else a positioned error before grounding
        (docs/language.md, "Numbers and their range").

        Each level of the objective is bounded by the most its weak constraints can add up to
        in any assignment, the truncated branches of the optimality proof included: a branch
        holds at most M = --max-steps actions (decomposition.lp, S17), one decomposition is
        chosen per tick, and T = horizon + 2 ticks are ever ground (solve.py). The bound of a
        level is the sum, over what it holds, of (most occurrences) x (largest weight):
        actions M x the largest cost; costs paid in advance rootcost + T x the largest dextra;
        the work left of a cut branch maxlist x the largest leastcost; an undesirable state or
        sequence M x its penalty; effortBalancing, per pair of agents, M x weight x the largest
        cost; wastedTime, per agent, weight x 3 x S (the stream's first begin, its last end
        and its durations are each at most S = min(M, T) x the longest duration); intricateLinks
        M (M - 1) / 2 x its weight; a question's cost T x the largest cost, its mark T."""
        M = self.o.max_steps
        T = self.h + 2
        unit = self.unit
        top = self.top
        if not self.costs:
            return
        cu = {sym: Fraction(c) * unit for sym, c in self.costs.items()}
        cmax_sym = max(cu, key=cu.get)
        cmax = int(cu[cmax_sym])
        gt = self.tasks[cmax_sym]
        action = self.action_of(gt.name)
        cost_pos = action.cost.pos
        # the messages are made only for an error (they load the printer)
        def cost_what() -> str:
            return f"the cost of {ground_name(gt.name, gt.args)} ({num_text(self.costs[cmax_sym])})"
        scale = f" (x {unit}: the objective's unit, for the decimals of the costs, durations, penalties and weights)" if unit > 1 else ""
        if cmax > MAX_NUMBER:
            raise HatpError(cost_pos, f"{cost_what()} is {show_number(cmax)} in the ASP planner's "
                                      f"units{scale}, beyond clingo's {MAX_NUMBER}")
        # the schedule's longest stream in quanta (only with a rule that needs the schedule)
        tq_max_sym = max(self.durs, key=lambda s: Fraction(self.durs[s][1]))
        tq_max = int(Fraction(self.durs[tq_max_sym][1]) * self.unit_time) // self.tq
        span = min(M, T) * tq_max
        if any(isinstance(r, (WastedTime, IntricateLinks)) for r in self.kept_rules):
            if span > self.SCHEDULE_LIMIT:
                dgt = self.tasks[tq_max_sym]
                da = self.action_of(dgt.name)
                dpos = da.duration[1].pos if isinstance(da.duration, tuple) else da.duration.pos
                unit_text = (f" time quanta of {num_text(Fraction(self.tq, self.unit_time))}"
                             if Fraction(self.tq, self.unit_time) != 1 else "")
                raise HatpError(dpos, f"the duration of {ground_name(dgt.name, dgt.args)} "
                                      f"({num_text(self.durs[tq_max_sym][1])}) makes a schedule of up "
                                      f"to {span}{unit_text or ' time units'} ({min(M, T)} actions "
                                      f"x {tq_max}), beyond the {self.SCHEDULE_LIMIT} the ASP "
                                      f"planner's wastedTime and intricateLinks rules can ground "
                                      f"(docs/language.md, \"Numbers and their range\"); lower the "
                                      f"durations or --max-steps, or use --planner procedural")
        # contributions per priority level: (amount, position, what), `what` making the text
        levels: dict[int, list] = {}

        def add(level, amount, pos, what):
            levels.setdefault(level, []).append((int(amount), pos, what))

        def actions() -> str:
            return f"{cost_what()}, {M} action{'s' if M != 1 else ''} at most (--max-steps)"
        add(1, M * cmax, cost_pos, actions)
        if self.prepay or self.leastcost_max:
            add(1, self.charge_bound(), cost_pos, actions)
        qcosts = [cu[sym] for sym, t in self.tasks.items() if t.comm == "question" and sym in cu]
        if self.questions and qcosts:
            add(top, T * max(qcosts), cost_pos, actions)
            add(top + 1, T, cost_pos, actions)
        for r in self.kept_rules:
            rpos = r.pos
            if isinstance(r, (UndesirableState, UndesirableSequence)):
                w = self.w(r.penalty)
                add(r.priority, M * w, rpos,
                    lambda r=r: f"the penalty of {r.name} ({num_text(r.penalty)})")
            elif isinstance(r, EffortBalancing):
                pairs = len(r.agents) * (len(r.agents) - 1) // 2
                raw = int(Fraction(self.costs[cmax_sym]) * self.unit_cost)
                add(r.priority, pairs * M * self.wc(r.weight) * raw, rpos,
                    lambda r=r: f"the weight of {r.name} ({num_text(r.weight)}) with {cost_what()}")
            elif isinstance(r, WastedTime):
                add(r.priority, len(r.agents) * self.wt(r.weight) * 3 * span, rpos,
                    lambda r=r: f"the weight of {r.name} ({num_text(r.weight)}) with schedules "
                                f"of up to {span} time quanta")
            elif isinstance(r, IntricateLinks):
                add(r.priority, M * (M - 1) // 2 * self.w(r.weight), rpos,
                    lambda r=r: f"the weight of {r.name} ({num_text(r.weight)}) with up to "
                                f"{M * (M - 1) // 2} links")
        for level, parts in sorted(levels.items()):
            total = sum(a for a, _, _ in parts)
            if total > MAX_NUMBER:
                amount, pos, what = max(parts, key=lambda x: x[0])
                raise HatpError(pos, f"{what()}: the ASP planner's objective at priority {level} "
                                     f"could reach {show_number(total)}{scale}, beyond clingo's "
                                     f"{MAX_NUMBER} (docs/language.md, \"Numbers and their range\"); "
                                     f"lower the numbers or --max-steps, or use --planner procedural")

    # ------------------------------------------------------------------ bounds
    def horizon(self) -> int:
        depth = self.o.depth_bound
        memo: dict[tuple[str, int], int] = {}
        cap = 4 * self.o.max_steps + 64
        NEG = -1

        def B(sym, dd):
            key = (sym, dd)
            if key in memo:
                return memo[key]
            gt = self.tasks[sym]
            if gt.primitive:
                r = 1 + self.prim_comm_bound.get(sym, 0)
            elif dd > depth:
                r = 1
            else:
                # exact, not capped: dd grows along every path, so there is no cycle, and the
                # windows' late ends (sums of these) must not be cut short by the cap
                best = 1
                for ch in self.task_children.get(sym, []):
                    s = 1 + sum(B(c, dd + 1) for c in ch)
                    best = max(best, s)
                r = best
            memo[key] = r
            return r
        import sys
        old = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old, 20000))
        self.maxsize = lambda sym: B(sym, 1)
        try:
            total = sum(B(s, 1) for s in self.root_syms)
        finally:
            sys.setrecursionlimit(old)
        self.horizon_exact = total < cap       # else the horizon cuts branches: no proof
        return max(1, min(total, cap))

    def _least(self, node: int, goal_skip: int, prim=None, INF=10 ** 6) -> dict[str, int]:
        """sym -> the least total over its decompositions, a primitive task counting 1, a
        compound `node` plus its children, a goal skip `goal_skip` (10**6: none finishes). The
        least fixpoint over the task graph, because in a cycle a value read while the cycle is
        being explored is not yet final (A -> [B] | [], B -> [A, act]: B takes 3 ticks, not
        "A's unknown value + 2"); the bounds built on it must be sound lower bounds."""
        val: dict[str, int] = {}
        parents: dict[str, set[str]] = {}
        for sym, gt in self.tasks.items():
            val[sym] = (1 if prim is None else prim(sym)) if gt.primitive else INF
            for ch in self.task_children.get(sym, []):
                for c in ch:
                    parents.setdefault(c, set()).add(sym)
        work = [s for s, gt in self.tasks.items() if not gt.primitive]
        while work:
            sym = work.pop()
            gt = self.tasks[sym]
            opts = [goal_skip] if self.d.method(gt.name).goal is not None else []
            opts += [min(INF, node + sum(val.get(c, INF) for c in ch)) for ch in self.task_children.get(sym, [])]
            r = min(opts, default=INF)
            if r < val[sym]:
                val[sym] = r
                work.extend(parents.get(sym, ()))
        return val

    def fewest_ticks(self):
        """sym -> the fewest ticks a ground task takes in the depth-first order. Shared by the
        first horizon and the windows."""
        if self._fewest is None:
            self._fewest = self._least(node=1, goal_skip=1)
        return self._fewest.__getitem__

    def fewest_actions(self):
        """sym -> the fewest actions (S17's steps) a ground task's decomposition holds."""
        if self._fewacts is None:
            self._fewacts = self._least(node=0, goal_skip=0)
        return self._fewacts.__getitem__

    @functools.cached_property
    def least_cost_of(self) -> Optional[dict]:
        """sym -> the least cost, in the objective's unit, that the actions of any of its
        decompositions add up to (preconditions ignored; communication actions only add;
        inf: none finishes). None where a cost is negative. Shared by the cost floor and
        leastcost/2, once all costs are known."""
        w = {sym: int(Fraction(c) * self.unit) for sym, c in self.costs.items()}
        if any(v < 0 for v in w.values()):
            return None
        return self._least(node=0, goal_skip=0, prim=lambda sym: w.get(sym, 0), INF=float("inf"))

    def cost_floor(self) -> Optional[int]:
        """A lower bound on the objective of every plan, in the objective's unit: the least
        cost each root task's decompositions can hold. A complete plan that costs this much
        is optimal without a proof (solve.py stops there). None where the objective is more
        than the actions' costs (a social rule kept) or a cost is negative."""
        val = None if self.kept_rules else self.least_cost_of
        if val is None:
            return None
        total = sum(val[r] for r in self.root_syms)
        return None if total == float("inf") else int(total)

    def least_costs(self) -> None:
        """leastcost(G,C): every decomposition of ground task G holds actions costing at least
        C (least_cost_of). For the proof solve (objective.lp, "the work left"): the list of
        a branch cut at the horizon still costs at least the sum. Not for --first, which has
        no proof of cost, nor with a negative cost."""
        val = None if self.o.first else self.least_cost_of
        for sym in self.tasks if val is not None else ():
            c = val.get(sym, 0)
            if 0 < c < float("inf"):
                self.leastcost_max = max(self.leastcost_max, int(c))
                self.emit(f"leastcost({sym},{int(c)}).")

    def prepaid_costs(self) -> None:
        """prepay, rootcost/1, dextra/2 (not for --first or with a negative cost, as
        leastcost/2): the objective charges each entry of the task list its least cost when
        the entry is made, and a full decomposition P of G the least costs of its subtasks
        less G's (dextra(P,C), C >= 0 by the fixpoint), so an action taken from the list has
        been paid for already (objective.lp, "costs paid in advance"). Over a complete plan
        the charges add up to its actions' costs exactly; along a branch they are its cost so
        far plus the least cost of its list, which only grows, so clasp's optimization cuts a
        branch as soon as that bound (with the social penalties so far, where rules are kept)
        reaches the best plan's objective, as the procedural planner's branch and bound does.
        A question ends its branch with entries unpaid for: that changes only the lowest
        levels of a question branch, which break ties between questions of the same cost
        (any of which S11 allows); a complete plan is preferred at the level above, so a
        question's charges never decide between it and a plan. Where social rules are kept
        too: with them the unordered clean-table with 8 tapes is proven optimal in about half
        the time.
        docs/architecture.md, "Costs paid in advance"."""
        val = None if self.o.first else self.least_cost_of
        if val is None:
            return
        inf = float("inf")

        def least(sym) -> int:
            c = val.get(sym, 0)
            return 0 if c == inf else int(c)

        for sym, gt in self.tasks.items():
            if gt.primitive and sym in self.costs:
                # an action's least cost is its cost: taken from the list, it adds nothing
                assert least(sym) == int(Fraction(self.costs[sym]) * self.unit), sym
        self.emit("prepay.")
        self.prepay = True
        roots = sum(least(r) for r in self.root_syms)
        self.rootcost = roots
        if roots:
            self.emit(f"rootcost({roots}).")
        for p, (task, subs, _total, _conds) in self.full_decs.items():
            # a decomposition with a subtask that never finishes is in no plan: clipped at 0
            extra = max(0, sum(least(s) for s in subs) - least(task))
            if extra:
                self.dextra_max = max(self.dextra_max, extra)
                self.emit(f"dextra({p},{extra}).")

    def min_ticks(self) -> int:
        """The fewest ticks any complete branch takes (the first horizon tried)."""
        M = self.fewest_ticks()
        return max(1, min(self.h, sum(M(s) for s in self.root_syms)))

    def windows(self) -> None:
        """window(G,E,L): G can be the front of the task list only at ticks E..L. E adds the
        fewest ticks of everything that must come before G, L the most of everything that may;
        both are sound bounds of the depth-first order, so the grounder need not consider G
        outside its window (ordered tasks then occupy bands of ticks, not every tick)."""
        M = self.fewest_ticks()
        A = self.fewest_actions()
        maxs = self.maxsize
        H = self.h
        early: dict[str, int] = {}
        late: dict[str, int] = {}
        work = []

        # past the horizon (a capped one): every position at tick H+1 stays representable, so
        # that a branch still running after the cap is seen by trunc(H+1), not cut as overdue
        beyond = H + 1 + (0 if self.horizon_exact else self.list_bound())

        def offer(sym, e, l):
            changed = False
            if e < early.get(sym, 10 ** 9):
                early[sym] = e
                changed = True
            l = min(l, H + 1) if l <= H + 1 else beyond
            if l > late.get(sym, -1):
                late[sym] = l
                changed = True
            if changed:
                work.append(sym)

        def sibling_offsets(syms, after):
            """(fewest ticks that must precede, most ticks that may precede) per sibling;
            after None: the written order is forced (prefix sums)."""
            n = len(syms)
            if after is None:
                out, e, l = [], 0, 0
                for sym in syms:
                    out.append((e, l))
                    e += M(sym)
                    l += maxs(sym)
                return out
            succ = {i: set() for i in range(n)}
            for i, js in after.items():
                for j in js:
                    succ[j].add(i)          # j before i
            def closure(i, rel):
                return predecessors(rel, i)
            pred = {i: set(after.get(i, ())) for i in range(n)}
            out = []
            for i in range(n):
                before = closure(i, pred)
                later = closure(i, succ)
                e = sum(M(syms[j]) for j in before)
                l = sum(maxs(syms[j]) for j in range(n) if j != i and j not in later)
                out.append((e, l))
            return out

        root_after = self.root_after
        for i, (e, l) in enumerate(sibling_offsets(self.root_syms, root_after)):
            offer(self.root_syms[i], 1 + e, 1 + l)
        while work:
            sym = work.pop()
            gt = self.tasks[sym]
            if gt.primitive:
                continue
            e0, l0 = early[sym], late[sym]
            for (syms, after) in self.dec_children.get(sym, []):
                for i, (e, l) in enumerate(sibling_offsets(syms, after)):
                    offer(syms[i], e0 + 1 + e, l0 + 1 + l)
        last: dict[str, int] = {}
        for sym, gt in self.tasks.items():
            if sym in early:
                l = late[sym] + (self.prim_comm_bound.get(sym, 0) if gt.primitive else 0)
                last[sym] = min(l, beyond)
                self.emit(f"window({sym},{early[sym]},{min(l, beyond)}).")
                # the fewest ticks and actions G takes (decomposition.lp: the work left)
                self.emit(f"fewest({sym},{min(M(sym), H + 2)}).")
                self.emit(f"fewacts({sym},{min(A(sym), self.o.max_steps + 1)}).")

        if self.needlinks:
            self.read_ends(last)

    def read_ends(self, last: dict[str, int]) -> None:
        """rdend(V,L): no action reads variable V (in anyone's beliefs) after tick L, for the
        last writers of schedule.lp, which are kept only as long as a read can follow.
        - A list action occurs within its window (`last`: its latest tick).
        - A communication action that is not a list entry about entity E occurs at the tick
          of a list action that reads an attribute of E (beliefs.lp), so all it reads counts
          up to the latest such tick. A question counts up to the latest tick of all.
        - A read whose entity the translator cannot name (a chain E.a.b on a dynamic a, a
          quantified variable) counts for every entity of the type it can have; one whose
          attribute it cannot name, for every attribute.
        The 16-tape clean-table: lw/2 was 23 % of the atoms, because a tape's variables were
        carried on to the horizon long after their last reader."""
        bound: dict[tuple, int] = {}     # (entity or ("*", type or None), attribute or None)

        def note(keys, lt):
            for key in keys:
                if lt > bound.get(key, 0):
                    bound[key] = lt

        later = []
        for sym, gt, a, env in self._ground_actions():
            reads: set = set()
            self.rd.reads_of((a.preconditions, a.effects), env, {}, reads)
            if a.is_comm:
                pe, pt = a.params[2], a.params[3]
                t = env.get(pt.name)
                reads.add((env.get(pe.name), t.name if isinstance(t, AttrName) else None))
            if sym in last:
                note(reads, last[sym])
            else:
                later.append((reads, None if gt.comm == "question" or not a.is_comm
                              else self.object(env.get(a.params[2].name))))
        top = max(last.values(), default=0)
        of_entity: dict[str, int] = {}
        for o in self.d.objects:
            of_entity[o.name] = max([lt for (e, _), lt in bound.items() if self.rd.may_name(e, o.name)], default=0)
        for reads, about in later:
            note(reads, top if about is None else of_entity.get(about.name, 0))
        for o in self.d.objects:
            for at in self.attributes_of(o.type):
                lt = max([v for (e, an), v in bound.items()
                          if an in (None, at.name) and self.rd.may_name(e, o.name)], default=0)
                if lt:
                    self.emit(f"rdend({self.var(o.name, at.name)},{lt}).")

    def max_tree_depth(self) -> int:
        """The deepest compound task of any tree (10**6 if the task graph has a cycle)."""
        memo: dict[str, int] = {}
        onstack: set[str] = set()

        def D(sym):
            if sym in memo:
                return memo[sym]
            if sym in onstack:
                raise RecursionError
            gt = self.tasks[sym]
            if gt.primitive:
                return 0
            onstack.add(sym)
            r = 1 + max((D(c) for ch in self.task_children.get(sym, []) for c in ch), default=0)
            onstack.discard(sym)
            memo[sym] = r
            return r
        try:
            return max((D(s) for s in self.root_syms), default=0)
        except RecursionError:
            return 10 ** 6

    def depth_bound_redundant(self) -> bool:
        """Whether every branch that decomposes a compound task deeper than the depth bound is
        cut anyway by the actions bound (decomposition.lp: with no question action, a branch
        whose steps so far plus the fewest actions of its list exceed max_steps). Reaching a
        task at depth d means, at every level above it, executing the siblings before the
        chosen child and keeping those after it: at least the fewest actions of them all (and
        of the other root tasks). When no path to depth max_depth + 1 weighs at most
        max_steps, no depth needs to be ground (ldep/3), which was a third of the ground program
        of recursive domains (Blocksworld, Transport)."""
        if self.questions:
            return False
        fa = self.fewest_actions()
        cap = self.o.max_steps
        roots = list(self.root_syms)
        total_roots = sum(fa(r) for r in roots)
        level: dict[str, int] = {}
        for r in roots:
            if not self.tasks[r].primitive:
                w = total_roots - fa(r)
                if w <= cap and w < level.get(r, cap + 1):
                    level[r] = w
        for _ in range(self.o.depth_bound):       # level d holds the compound tasks at depth d+1
            nxt: dict[str, int] = {}
            for sym, w in level.items():
                for ch in self.task_children.get(sym, []):
                    tot = sum(fa(c) for c in ch)
                    for c in ch:
                        if self.tasks[c].primitive:
                            continue
                        w2 = w + tot - fa(c)
                        if w2 <= cap and w2 < nxt.get(c, cap + 1):
                            nxt[c] = w2
            if not nxt:
                return True
            level = nxt
        return False

    def list_bound(self) -> int:
        # the task list is at most the roots plus, per level of depth, the widest decomposition
        widest = max((len(ch) for v in self.task_children.values() for ch in v), default=1)
        roots = max(len(self.root_syms), 1)
        return roots + max(widest - 1, 0) * min(self.o.depth_bound, self.h)

    # ------------------------------------------------------------------ all
    def run(self) -> Facts:
        self.costs = {}
        self.durs = {}
        self.prepay = False       # the numbers of the objective's charges, for check_ranges
        self.rootcost = 0
        self.dextra_max = 0
        self.leastcost_max = 0
        self.state()
        # objective units (S23)
        self.roots()
        self.expand_all()
        self.communication()
        self.expand_all()
        self.dv = Divergence(self.network(), self.ix, self.st, self.rd, self.bm, self.variants)
        self.divergence = self.dv.divergence
        self.prim_comm_bound = self.dv.comm_bounds()
        if not self.questions:
            # no question action: a read of a variable myself does not know ends its branch
            # without a plan, so a branch ends well only by executing its whole list
            self.emit("noquestion.")
        dtime = max([0] + [decimals(x) for d in self.durs.values() for x in d])
        # costs are integers in units of 1/unit_cost (rawcost/2, for effortBalancing's sums)
        self.unit_cost = lcm(1, *(Fraction(c).denominator for c in self.costs.values()))
        self.unit_time = 10 ** dtime
        # the time quantum of the schedule's thresholds (schedule.lp): gcd of the durations
        import math
        scaled = [int(Fraction(hi) * self.unit_time) for (_, hi) in self.durs.values()]
        self.tq = max(1, math.gcd(*scaled)) if scaled else 1
        self.unit = self.objective_unit()
        for sym, (lo, hi) in self.durs.items():
            self.emit(f"tdur({sym},{int(Fraction(hi) * self.unit_time) // self.tq}).")
        for sym, c in self.costs.items():
            self.emit(f"cost({sym},{int(Fraction(c) * self.unit)}). rawcost({sym},{int(Fraction(c) * self.unit_cost)}).")
        self.least_costs()
        self.social()
        self.prepaid_costs()
        self.nests()
        self.out.extend(commute_facts(self))     # S25, encodings/reduction.lp
        for p, (e, a), x in projection.preferences(self):
            kind = "hprefm" if a in self.set_attrs else "hpref"
            self.emit(f"{kind}({p},{self.var(e, a)},{self.val(x)}).")
        self.h = self.horizon()
        import sys
        old = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old, 20000))
        try:
            self.windows()
        finally:
            sys.setrecursionlimit(old)
        self.check_ranges()
        self.emit(f"#const horizon={self.h}.")
        self.emit(f"#const maxlist={self.list_bound()}.")
        self.emit(f"#const maxsteps={self.o.max_steps}.")
        self.emit(f"#const nestwin={self.NEST_WINDOW}.")
        self.emit(f"#const maxdepth={self.o.depth_bound}.")
        if self.o.depth_bound < min(self.h, self.max_tree_depth()) and not self.depth_bound_redundant():
            self.emit("usedepth.")
        self.emit(f"#const nvars={self.nvars}.")
        self.emit(f"#const ns={self.ns}.")
        f = Facts(text="\n".join(self.out) + "\n", ns=self.ns, unit=self.unit, unit_cost=self.unit_cost,
                  unit_time=self.unit_time, horizon=self.h)
        f.horizon_exact = self.horizon_exact
        f.tasks = self.tasks
        f.dls = self.dls
        f.dec_task = self.dec_task
        f.roots = tuple(self.root_syms)
        f.cost_floor = self.cost_floor()
        f.step_rules = "\n".join(self.step_rules) + "\n"
        f.min_ticks = self.min_ticks()
        f.costs = self.costs
        f.static_reads = self.sread_terms
        f.durations = self.durs
        f.answerable = self.answerable
        f.ansvals = self.ansvals
        f.myself = self.me
        f.rules = self.kept_rules
        f.top = self.top
        f.variant_externals = self.variant_externals
        return f


def _exact(x: Fraction) -> int:
    """A weight in the objective's unit, which makes it an integer (objective_unit)."""
    assert x.denominator == 1, x
    return int(x)


def reify(domain: Domain, options: PlanOptions, variants: tuple = ()) -> Facts:
    """The domain as facts. With variants (domains that differ from it only in their initial
    statements and world block), one program for all of them: see AspSession.select."""
    return Reifier(domain, options, variants).run()


def domain_facts(domain: Domain, options: PlanOptions) -> str:
    """The domain reified as facts (the interface of architecture.md)."""
    return reify(domain, options).text
