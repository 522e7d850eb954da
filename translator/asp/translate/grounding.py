"""Grounding: the ground network from the problem's tasks, and the facts that describe it.

Enumerates the ground tasks reachable from the root tasks (every binding candidate of the
right type, every argument tuple a subtask can receive), substitutes parameters, computes
costs and durations (S24: functions of the arguments only, translator/costs.py) and
SELECTORDERED orders, and writes, as it goes, the facts of tasks, alternatives, candidates,
full decompositions, actions (with their conditions' nodes, conditions.py, and effects,
effects.py), the root tasks and, with belief management, the communication and question
actions that can be inserted. What never holds in any state (static.py) is left out. Nodes
are numbered in the order trees are met, which is why grounding and writing go together.

Guarantees: every ground task a branch can reach is in the network, with every alternative
and candidate that can hold; it decides nothing that plans."""

from __future__ import annotations

import dataclasses
from typing import Optional

from ...costs import CostEvaluator
from ...errors import HatpError
from ...model import NOPOS, AttrName, AttrRef, Assign, Binding, Domain, Var
from ...options import PlanOptions
from . import graphs
from .conditions import ConditionWriter
from .divergence import may_become_unknown
from .domain_index import DomainIndex
from .effects import EffectWriter
from .graphs import interchangeable, predecessors
from .network import GroundTask, Network
from .state import State
from .static import StaticEvaluator
from .symmetry import ClassBounds
from .values import Values, q, var


class Grounder:
    """Builds one ground network (build()), writing its facts into `out`."""

    def __init__(self, domain: Domain, options: PlanOptions, index: DomainIndex,
                 static: StaticEvaluator, conds: ConditionWriter, effects: EffectWriter,
                 values: Values, state: State, bm: bool, out: list[str]):
        self.d = domain
        self.o = options
        self.ix = index
        self.st = static
        self.cw = conds
        self.ew = effects
        self.val = values.val
        self.state = state
        self.me = index.me
        self.bm = bm
        self.out = out
        self.emit = out.append
        self.ev = CostEvaluator(domain)
        self._orderings: dict[int, tuple] = {}    # id(decomposition) -> orderings()
        self.tasks: dict[str, GroundTask] = {}
        self.sread_terms: dict[str, tuple[str, ...]] = {}   # sym -> sread terms (decode)
        self.task_ids: dict[str, str] = {}      # term t(name, args...) -> its number
        self.task_terms: dict[str, str] = {}    # number -> term
        self.plain_tasks: dict[tuple, str] = {}  # (name, object names) -> number (use_task)
        self.pending: list[str] = []
        self.partial_id = 0
        self.dls: dict[int, tuple] = {}
        self.dec_task: dict[int, str] = {}
        self.full_decs: dict[int, tuple] = {}   # full partial -> (task, subtasks, total, conds)
        self.task_children: dict[str, list[list[str]]] = {}   # for the horizon bound
        self.dec_children: dict[str, list] = {}
        self.free_decs: dict[str, list] = {}     # dec_children whose conditions are static truths
        self.costs: dict = {}
        self.durs: dict = {}
        self.questions = 0    # qact facts: question actions that can be inserted
        self.root_syms: list[str] = []
        self.root_after: dict[int, list[int]] = {}
        # interchangeable objects (symmetry.py): each class member -> the one before it
        self.pred = domain.predecessors() if options.symmetry else {}
        self.named_first = set(self.pred.values())
        self.class_index = {o: j for c in (domain.interchangeable if options.symmetry else ())
                            for j, o in enumerate(c)}
        self.sym: Optional[ClassBounds] = None   # once the root tasks are known (roots())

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
        ids = [s.id for s in tasks]
        self.root_after = {j: [ids.index(a) for a in s.after if a in ids] for j, s in enumerate(tasks)}
        for j, s in enumerate(tasks, 1):
            sym = self.use_task(s.task, self.ix.ground_args(s, {}), s.pos)
            self.root_syms.append(sym)
            self.emit(f"rtask({j},{sym}).")
            for a in self.root_after[j - 1]:
                self.emit(f"rafter({j},{a + 1}).")
        self.sym = ClassBounds(self.d, self.o, self.root_syms, self.root_after)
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
            self.emit(f"pgoal({self.cw.cond(p.goal, {})}).")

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
            self.emit(f"goal({gt.sym},{self.cw.cond(m.goal, env)}).")
        kids_all: list[list[str]] = []
        for ai, dec in enumerate(m.alternatives):
            static = self.st.value(dec.preconditions, env)
            if static is False or (not dec.bindings and self.st.dead_decomposition(dec, env)):
                continue        # never a branch: its preconditions or an action never hold
            p0 = self.new_partial()
            self.emit(f"alt({gt.sym},{p0},{ai},{self.cw.cond(dec.preconditions, env)}).")
            self.bindings(gt, ai, dec, 0, p0, env, kids_all, static is True, ((dec.preconditions, env),))
        self.task_children[gt.sym] = kids_all

    # ------------------------------------------------------------------ static filters
    def new_partial(self) -> int:
        self.partial_id += 1
        return self.partial_id

    def orderings(self, dec) -> tuple[dict[int, list[int]], bool, list[tuple[int, int]]]:
        """graphs.orderings(dec), memoised per decomposition."""
        r = self._orderings.get(id(dec))
        if r is None:
            r = self._orderings[id(dec)] = graphs.orderings(dec)
        return r

    def bindings(self, gt, ai, dec, bi, p, env, kids_all, free: bool = False, conds: tuple = ()) -> None:
        # free: every condition on the way to this decomposition holds in every state, so
        # whether it is a branch does not depend on the state (nests()); conds: those
        # conditions, each with its environment (projection.py)
        if bi == len(dec.bindings):
            self.emit(f"full({p}).")
            subs = [self.use_task(s.task, self.ix.ground_args(s, env), s.pos) for s in dec.subtasks]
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
        cands = list(self.ix.objects_of(b.type))
        if b.mode == "selectordered":
            keyed = []
            for o in cands:
                e2 = dict(env)
                e2[b.var] = o.name
                keyed.append((self.ev.order_key(b.order_fn, e2), o))
            keyed.sort(key=lambda t: t[0], reverse=(b.order_dir == ">"))
            cands = [o for _, o in keyed]
        for rank, o in enumerate(cands, 1):
            if b.mode == "select" and o.name in self.class_index and self.sym.too_late(gt, dec, bi, o):
                continue        # never named in time (symmetry.lp): no candidate
            e2 = dict(env)
            e2[b.var] = o.name
            static = self.st.value(b.filter, e2)
            if b.mode == "select" and (static is False or (
                    bi + 1 == len(dec.bindings) and self.st.dead_decomposition(dec, e2))):
                continue        # never a branch (SELECT only: SELECTONCE's ranks stay contiguous)
            with self.cw.in_stage(bi + 1):
                r = self.cw.cond(b.filter, e2)
            qn = self.new_partial()
            if b.mode == "select":
                self.emit(f"bsel({p},{qn},{r}).")
                before = self.pred.get(o.name)
                if before is not None and self.sym.names_first(gt, dec, bi, env, before):
                    self.emit(f"bneed({qn},{self.val(before)}).")
            else:
                self.emit(f"bonce({p},{qn},{rank},{r}).")
            self.bindings(gt, ai, dec, bi + 1, qn, e2, kids_all, free and static is True,
                          conds + ((b.filter, e2),))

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
        with self.cw.in_stage("comm" if a.is_comm and self.bm else self.cw.stage):
            pre = self.cw.cond(a.preconditions, env)
        self.emit(f"pre({sym},{pre}).")
        # without belief management the reads of the preconditions matter only to the plan's
        # links (stepread): when they are static, they are facts (conditions.lp, show.lp)
        sr = None if self.bm else self.cw.static_reads(pre)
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

    def build(self) -> Network:
        """The ground network: the root tasks, everything reachable from them, and the
        communication actions that can be inserted (belief management)."""
        self.roots()
        self.expand_all()
        self.communication()
        self.expand_all()
        return Network(self.d, self.tasks, self.task_terms, self.plain_tasks, tuple(self.root_syms),
                       self.root_after, self.dls, self.dec_task, self.full_decs, self.task_children,
                       self.dec_children, self.free_decs, self.costs, self.durs, self.sread_terms,
                       self.questions, frozenset(self.named_first), dict(self.pred))

    def _ground_actions(self):
        """(sym, ground task, action, parameter environment) of every ground primitive so far."""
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
                        self.tasks[sym] = dataclasses.replace(self.tasks[sym], comm=kind)
                        self.emit(f"commact({kind},{q(p)},{q(o.name)},{self.val(t)},{sym}).")
        name = d.comm_action("question")
        if name is not None and d.action(name) is not None:
            # the variables a question can be about: those myself does not know initially
            # (answerable: the answer is an external) and those an effect may make unknown
            # to myself (an answer about one of these rebuilds the program)
            ground = [(a, gt.args, env) for _, gt, a, env in self._ground_actions()]
            variables = [(e, a.name) for e, a in self.state.vars]
            lost = may_become_unknown(self.me, ground, self.state.answerable, variables)
            askable = dict(self.state.answerable)
            for e, an in variables:
                if (e, an) in lost and (e, an) not in askable:
                    askable[(e, an)] = var(e, an)
            for (e, an), vs in askable.items():
                for p in others:
                    sym = self.use_task(name, (self.me, p, e, AttrName(an)))
                    self.tasks[sym] = dataclasses.replace(self.tasks[sym], comm="question")
                    self.emit(f"qact({q(p)},{vs},{sym}).")
                    self.questions += 1

    # ------------------------------------------------------------------ social rules
