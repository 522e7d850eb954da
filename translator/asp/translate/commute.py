"""Which sibling subtasks commute (docs/semantics.md, S25): facts for encodings/reduction.lp.

Why: N unordered subtasks that touch disjoint variables have N! linearizations that lead to
plans of the same objective; the solver proves optimality by visiting each of them. Two
siblings a and b commute when swapping their (contiguous, S14.3) blocks changes neither the
states the rest of the plan sees nor any term of the objective; of the linearizations equal
up to swaps of adjacent commuting siblings, encodings/reduction.lp keeps the least in written
order. This module decides commutation on the ground task network the translator built
(Reifieself.net.task_children: every alternative and SELECT candidate of every ground task), with
over-approximations only, so that a "no" is always the safe answer:

- a variable is an (entity, attribute) pair whoever's belief it is (myself's state and every
  agent's belief of it count as one), a read or target the translator cannot name counts for
  every entity of its type and, without an attribute name, for every attribute;
- R(t): what the conditions beneath t read (method goals, alternatives' preconditions, SELECT
  filters, actions' preconditions, IF conditions, FORALL filters, right-hand sides, targets'
  chains) and what the communication actions that may be inserted for those actions read;
- W(t): the targets of the actions' effects (every IF branch, FORALL over its type) and of
  the communication actions that may be inserted (their implicit E(B).T = E(A).T included);
- a communication action may be inserted before an action for a participant P and a
  variable its preconditions read when divergence.Divergence.divergence() says P's belief of it may
  differ from myself's (always when divergence() cannot tell).

Emitted: commute(P,J,J2) for the subtasks J < J2 of full decomposition P that no ordering
relates (P not dtotal), rcommute(J,J2) for root tasks J < J2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from ...model import (Assign, ForallEff, IfEff, SetAdd, SetRemove, UndesirableSequence,
                     UndesirableState, WastedTime, AttrName)

from ...options import PlanOptions
from .graphs import orderings, predecessors, strongly_connected
from .network import Network, Orderings
from .reads import Reads

# an (entity, attribute) key as reads.Reads.read_key gives it, expanded to names
Var2 = tuple[str, str]


@dataclass(frozen=True)
class Reduction:
    facts: list[str]
    root_after: dict[int, list[int]]                       # the root tasks' orderings, for windows
    dec_children: dict[str, list[tuple[tuple[str, ...], Orderings]]]   # ... the decompositions'


class Summary:
    """What one ground task's subtree may do (all of its decompositions together)."""
    __slots__ = ("reads", "writes", "agents", "names", "asks", "gated", "named")

    def __init__(self):
        self.reads: set[Var2] = set()
        self.writes: set[Var2] = set()
        self.agents: set[str] = set()     # participants of the actions, both parties of a communication
        self.names: set[str] = set()      # action names (undesirableSequence)
        self.asks = False                 # a condition beneath may end the branch with a question
        self.gated = False                # a SELECT candidate beneath waits for an object (symmetry.lp)
        self.named: set[str] = set()      # objects named by tasks beneath (tobj, symmetry.lp)

    def absorb(self, o: "Summary") -> None:
        self.reads |= o.reads
        self.writes |= o.writes
        self.agents |= o.agents
        self.names |= o.names
        self.asks = self.asks or o.asks
        self.gated = self.gated or o.gated
        self.named |= o.named


class Commute:
    def __init__(self, net: Network, reads: Reads, div: Optional[dict], kept_rules,
                 options: PlanOptions, bm: bool):
        self.net = net
        self.ix = reads.ix
        self.rd = reads
        self.bm = bm
        d = net.domain
        self.all_objects = tuple(o.name for o in d.objects)
        self._expand_memo: dict = {}
        self._local: dict[str, Summary] = {}
        self._tree: dict[str, Summary] = {}
        self._effect_writes: dict[str, set] = {}
        self._action_writes: dict[str, set] = {}
        # the variables a question may be about (the question actions' arguments)
        self.askable: set[Var2] = set()
        self.comm_of: dict[tuple[str, str], list[str]] = {}     # (P, E) -> inserted comm tasks
        for sym, gt in net.tasks.items():
            if not gt.primitive or gt.comm is None or len(gt.args) != 4:
                continue
            _, p, e, t = gt.args
            if gt.comm == "question":
                if isinstance(t, AttrName):
                    self.askable.add((e, t.name))
                else:
                    self.askable.update(self.expand((e, None)))
            elif bm:
                self.comm_of.setdefault((p, e), []).append(sym)
        self.div = div
        self.div_by_entity: dict = {}
        if self.div:
            for (e, a, p) in self.div:
                self.div_by_entity.setdefault(e, []).append((a, p))
        rules = kept_rules
        self.ustate_reads: set[Var2] = set()
        for rule in rules:
            if isinstance(rule, UndesirableState):
                self.ustate_reads |= self.reads_of(rule.cond, {})
        self.seq_names = {st.action for rule in rules if isinstance(rule, UndesirableSequence)
                          for st in rule.pattern}
        self.wasted = any(isinstance(rule, WastedTime) for rule in rules)
        # encodings/nesting.lp cuts repeats of a task inside itself where nesting.nests()
        # emits nestable facts; how that cut and this reduction combine is not worked out,
        # so there a subtree holding a recursive task commutes with nothing
        self.nesting = not (bm or kept_rules or net.questions or options.first
                            or any(c < 0 for c in net.costs.values()))
        self._recursive: Optional[set[str]] = None

    # ------------------------------------------------------------------ variables
    def expand(self, key) -> frozenset:
        """The (entity, attribute) names of a Reads.read_key key: a wildcard entity is every
        object of its type (every object), a missing attribute every attribute of the
        entity's type."""
        hit = self._expand_memo.get(key)
        if hit is not None:
            return hit
        ent, an = key
        if isinstance(ent, str):
            ents = (ent,)
        elif ent is None or ent[1] is None:
            ents = self.all_objects
        else:
            ents = tuple(o.name for o in self.ix.objects_of(ent[1]))
        out = set()
        for e in ents:
            if an is not None:
                out.add((e, an))
            else:
                o = self.ix.object(e)
                if o is None:
                    out.add((e, "*"))
                else:
                    out.update((e, a.name) for a in self.ix.attributes_of(o.type))
        res = self._expand_memo[key] = frozenset(out)
        return res

    def reads_of(self, x, env, typed: Optional[dict] = None) -> set[Var2]:
        keys: set = set()
        self.rd.reads_of(x, env, dict(typed or {}), keys)
        out: set[Var2] = set()
        for k in keys:
            out |= self.expand(k)
        return out

    def writes_of(self, effs, env, typed: Optional[dict] = None) -> set[Var2]:
        out: set[Var2] = set()
        typed = dict(typed or {})

        def walk(items, env, typed):
            for e in items:
                if isinstance(e, (Assign, SetAdd, SetRemove)):
                    out.update(self.expand(self.rd.read_key(e.target, env, typed)))
                elif isinstance(e, IfEff):
                    walk(e.then, env, typed)
                    walk(e.otherwise, env, typed)
                elif isinstance(e, ForallEff):
                    inner = {k: v for k, v in env.items() if k != e.var}
                    walk(e.body, inner, dict(typed, **{e.var: e.type}))
        walk(effs, env, typed)
        return out

    def may_diverge(self, e: str, a: str, p: str) -> bool:
        if self.div is None:
            return True
        for ent in (e, None):
            for (an, ag) in self.div_by_entity.get(ent, ()):
                if an in (a, None) and ag in (p, None):
                    return True
        return False

    # ------------------------------------------------------------------ one task
    def local(self, sym: str) -> Summary:
        s = self._local.get(sym)
        if s is not None:
            return s
        gt = self.net.tasks[sym]
        s = Summary()
        s.named = {a for a in gt.args if type(a) is str and a in self.net.named_first}
        if gt.primitive:
            self.action(gt, s)
        else:
            m = self.net.domain.method(gt.name)
            env = {p.name: a for p, a in zip(m.params, gt.args)}
            conds = set()
            if m.goal is not None:
                conds |= self.reads_of(m.goal, env)
            for dec in m.alternatives:
                conds |= self.reads_of(dec.preconditions, env)
                typed = {}
                for b in dec.bindings:
                    typed[b.var] = b.type
                    conds |= self.reads_of(b.filter, {k: v for k, v in env.items() if k not in typed}, typed)
                    if b.mode == "select" and self.net.pred and any(o.name in self.net.pred for o in self.ix.objects_of(b.type)):
                        s.gated = True
            s.reads |= conds
            s.asks = bool(conds & self.askable)
        self._local[sym] = s
        return s

    def action(self, gt, s: Summary) -> None:
        a = self.ix.action_of(gt.name)
        env = {p.name: v for p, v in zip(a.params, gt.args)}
        s.names.add(gt.name)
        parts = [gt.args[i] for i in a.participant_indexes if isinstance(gt.args[i], str)]
        s.agents.update(parts)
        reads = self.reads_of((a.preconditions, a.effects), env)
        s.reads |= reads
        s.writes |= self.writes_of(a.effects, env)
        if a.is_comm:
            e, t = gt.args[2], gt.args[3]
            v = self.expand((e, t.name if isinstance(t, AttrName) else None))
            s.reads |= v
            s.writes |= v
            if gt.comm == "question":
                s.asks = True
            return
        s.asks = bool(reads & self.askable)
        if not self.bm:
            return
        # the communication actions the consistency check (S15) may insert for a participant
        pre = self.reads_of(a.preconditions, env)
        s.reads |= pre
        for p in parts:
            if p == self.ix.me:
                continue
            for (e, an) in pre:
                if not self.may_diverge(e, an, p):
                    continue
                for c in self.comm_of.get((p, e), ()):
                    t = self.net.tasks[c].args[3]
                    if isinstance(t, AttrName) and t.name != an:
                        continue
                    cs = self.local(c)
                    s.reads |= cs.reads
                    s.writes |= cs.writes
                    s.agents |= cs.agents
                    s.names |= cs.names

    # ------------------------------------------------------------------ a subtree
    def tree(self, sym: str) -> Summary:
        """The union of local() over every task reachable from sym (sym included)."""
        s = self._tree.get(sym)
        if s is not None:
            return s
        s = Summary()
        seen = {sym}
        stack = [sym]
        while stack:
            t = stack.pop()
            s.absorb(self.local(t))
            for kids in self.net.task_children.get(t, ()):
                for c in kids:
                    if c not in seen:
                        seen.add(c)
                        stack.append(c)
        if self.nesting and seen & self.recursive():
            s.asks = True       # commutes with nothing (see __init__)
        self._tree[sym] = s
        return s

    def recursive(self) -> set[str]:
        if self._recursive is None:
            graph = {t: {c for kids in self.net.task_children.get(t, ()) for c in kids}
                     for t in self.net.tasks}
            comp = strongly_connected(graph)
            size: dict[int, int] = {}
            for t, c in comp.items():
                size[c] = size.get(c, 0) + 1
            self._recursive = {t for t, c in comp.items()
                               if size[c] > 1 or t in graph.get(t, ())}
        return self._recursive

    # ------------------------------------------------------------------ two siblings
    def effect_writes(self, sym: str) -> set[Var2]:
        """What the actions' own effects beneath sym write: part of W (tree()), cheaper to
        find, and enough to tell most siblings that do not commute (the clean-table's tapes
        all write the agents' hands)."""
        got = self._effect_writes.get(sym)
        if got is not None:
            return got
        out: set[Var2] = set()
        seen = {sym}
        stack = [sym]
        while stack:
            t = stack.pop()
            gt = self.net.tasks[t]
            if gt.primitive:
                w = self._action_writes.get(t)
                if w is None:
                    a = self.ix.action_of(gt.name)
                    w = self._action_writes[t] = self.writes_of(
                        a.effects, {p.name: v for p, v in zip(a.params, gt.args)})
                out |= w
            for kids in self.net.task_children.get(t, ()):
                for c in kids:
                    if c not in seen:
                        seen.add(c)
                        stack.append(c)
        self._effect_writes[sym] = out
        return out

    def commute(self, x: str, y: str) -> bool:
        """Whether sibling tasks x and y (no ordering between them) commute (S25)."""
        if self.effect_writes(x) & self.effect_writes(y):
            return False
        a, b = self.tree(x), self.tree(y)
        if a.asks or b.asks:
            return False
        if a.writes & (b.reads | b.writes) or b.writes & a.reads:
            return False
        if self.ustate_reads & (a.writes | b.writes):
            return False
        if self.seq_names & (a.names | b.names):
            return False
        if self.wasted and a.agents & b.agents:
            return False
        # symmetry.lp: a gated candidate beneath one waits for an object a task beneath
        # the other may name; the order of the two then decides whether it is evaluated
        if (a.gated and b.named) or (b.gated and a.named):
            return False
        return True

    def unordered_pairs(self, n: int, after: dict[int, list[int]]):
        """Pairs i < j (0-based) of n siblings that no ordering relates, even transitively."""
        before = {i: predecessors(after, i) for i in range(n)}
        for i in range(n):
            for j in range(i + 1, n):
                if i not in before[j] and j not in before[i]:
                    yield i, j

    def facts(self) -> Reduction:
        """The commute facts; where they leave only the written order (forced()), also the
        facts that fix it, and the orderings made total for windows.windows()."""
        out: list[str] = []
        net = self.net
        roots = net.root_syms
        root_after = net.root_after
        dec_children = net.dec_children
        copied: set[str] = set()        # the tasks whose dec_children list is a copy
        if len(roots) > 1:
            pairs = list(self.unordered_pairs(len(roots), net.root_after))
            good = [(i, j) for i, j in pairs if self.commute(roots[i], roots[j])]
            out += [f"rcommute({i + 1},{j + 1})." for i, j in good]
            if good and forced(net.root_after, pairs, good):
                # rlin(J,J): one position each (decomposition.lp); the ranges of rrange/3
                # already emitted hold it
                out += [f"rrange({j + 1},{j + 1},{j + 1})." for j in range(len(roots))]
                root_after = {j: ([j - 1] if j else []) for j in range(len(roots))}
        index: dict[str, int] = {}
        for p, (g, subs, total, _conds) in net.full_decs.items():
            k = index[g] = index.get(g, -1) + 1     # its place in dec_children[g]
            if total or len(subs) < 2:
                continue
            # the orderings of the alternative P decomposes (graphs.orderings)
            m = net.domain.method(net.tasks[g].name)
            after = orderings(m.alternatives[net.dls[p][0]])[0]
            pairs = list(self.unordered_pairs(len(subs), after))
            good = [(i, j) for i, j in pairs if self.commute(subs[i], subs[j])]
            out += [f"commute({p},{i + 1},{j + 1})." for i, j in good]
            if good and forced(after, pairs, good):
                out.append(f"dtotal({p}).")
                decs = dec_children.get(g)
                if decs is not None and k < len(decs) and decs[k][0] == tuple(subs):
                    if g not in copied:
                        if not copied:
                            dec_children = dict(dec_children)
                        decs = dec_children[g] = list(decs)
                        copied.add(g)
                    decs[k] = (decs[k][0], None)
        return Reduction(out, root_after, dec_children)


def forced(after: dict[int, list[int]], pairs: list, good: list) -> bool:
    """Whether the reduction leaves only the written order: every ordering points forward
    (each sibling comes after earlier ones only) and every unordered pair commutes. Then a
    linearization other than the written one has an adjacent pair out of written order (a
    descent), which is either unordered, so commuting and cut by reduction.lp, or ordered
    against its ordering (docs/semantics.md, S25)."""
    return len(pairs) == len(good) and all(i < j for j, js in after.items() for i in js)


def reduce(net: Network, reads: Reads, div: Optional[dict], kept_rules, options: PlanOptions,
           bm: bool) -> Reduction:
    """commute/3 and rcommute/2 facts (module docstring) and the orderings they leave; none
    and the network's own orderings when the reduction is off. div: divergence.Divergence's
    divergence() with belief management, else {}."""
    if not options.reduction:
        return Reduction([], net.root_after, net.dec_children)
    return Commute(net, reads, div, kept_rules, options, bm).facts()
