"""The replay of a plan's tree against the model, and the checks of each report.

`validate(domain, result, options) -> list[str]`: [] for a valid result, else one message per
problem, saying where ("step 3 Pick(HERAKLES, BLACK_TAPE): ..."). Not checked: optimality.
OK: ids canonical (primitives 1..n in step order, compounds n+1.. in pre-order), each task
used once, the leaves in tree order the sequential plan, the roots the problem's tasks in an
order respecting `>` (S13); each compound (S14): a goal that holds forces the skip and a
skip needs one, the method's preconditions hold, bindings legal (SELECT: the filter holds;
SELECTONCE / SELECTORDERED: the first candidate), the children the subtasks respecting `>`,
the depth bound (S17); each primitive (S15): the communication before it exactly what S15
inserts, of the Table 1 type, with the recomputed reason, its preconditions holding, then
the participants agreeing with myself and the preconditions holding; cost, duration, agents,
step the model's; no evaluation needed a question (S10); the goal holds at the end (S18);
the steps bound (S17); the objective (objective.py) the reported one field by field.
QUESTION: one task, beliefManagement's question action (myself, Q, E, a) matching `question`,
its cost, duration, schedule, streams, no penalties, objective [[1, cost]] (S11); the branch
search (SEARCH_BUDGET nodes) finds no plan, no cheaper question, and a branch ending with
this one, or, out of budget, the initial state has myself's E.a unknown and Q's known.
NO_PLAN: no tasks; when `optimal`, the branch search finds no plan and no question."""

from __future__ import annotations

from typing import Optional

from ..errors import HatpError
from ..model import ATTRIBUTE, KNOWN, PRIMITIVE_TYPES, UNKNOWN, Action, AttrName, Domain
from ..options import PlanOptions
from ..plan import Primitive, PlanResult, Reason
from .actions import execute, participants, required_communication
from .branch_search import BranchSearch
from .evaluate import Reads, eval_term, holds, question_problem
from .objective import derive
from .reasons import REASON_FIELDS, expected_reason, reason_difference
from .state import Model
from .values import BOT, num_eq, same, show_call, show_value, show_var

SEARCH_BUDGET = 50000   # nodes of the branch search that checks QUESTION and NO_PLAN results


class _Fatal(Exception):
    pass


class _Replay:
    def __init__(self, domain: Domain, result: PlanResult, options: PlanOptions):
        self.d = domain
        self.r = result
        self.o = options
        self.m = Model(domain)
        self.errors: list[str] = []
        self.st = self.m.initial_state()
        self.steps: list = []            # (action, args, Executed, cost, duration)
        self.next_step = 0
        self.prims = {p.id: p for p in result.primitives}
        self.comps = {c.id: c for c in result.compounds}

    # ---- helpers
    def err(self, msg: str) -> None:
        self.errors.append(msg)

    def fatal(self, msg: str) -> None:
        raise _Fatal(msg)

    def node_text(self, nid: int) -> str:
        if nid in self.prims:
            p = self.prims[nid]
            label = f"[{p.communication}] " if p.communication else ""
            return f"step {p.step} {label}{show_call(p.name, p.parameters)}"
        if nid in self.comps:
            c = self.comps[nid]
            return f"task {nid} {show_call(c.name, c.parameters)}"
        return f"task {nid} (no such task)"

    def eval_args(self, terms, env) -> tuple:
        out = []
        for t in terms:
            v = eval_term(self.m, t, env, self.st, Reads())
            out.append(None if v is BOT else v)
        return tuple(out)

    def is_comm_node(self, nid: int) -> bool:
        p = self.prims.get(nid)
        if p is None:
            return False
        a = self.d.action(p.name)
        return bool(p.communication) or (a is not None and a.is_comm)

    # ---- structure
    def check_structure(self) -> None:
        n = len(self.r.primitives)
        for k, p in enumerate(self.r.primitives, 1):
            if p.step != k:
                self.err(f"step {k} {show_call(p.name, p.parameters)}: its step field is {p.step}")
            if p.id != k:
                self.err(f"step {k} {show_call(p.name, p.parameters)}: id {p.id}, canonical id is {k}")
        if n > self.o.max_steps:
            self.err(f"the plan has {n} steps, more than max_steps = {self.o.max_steps} (S17)")
        seen: set = set()
        order: list = []
        leaves: list = []

        def walk(nid: int):
            if nid in seen:
                self.fatal(f"{self.node_text(nid)} is used more than once in the tree")
            seen.add(nid)
            if nid in self.prims:
                leaves.append(nid)
                return
            if nid not in self.comps:
                self.fatal(f"task {nid} is referenced but not in the result")
            order.append(nid)
            for ch in self.comps[nid].children:
                walk(ch)

        for rid in self.r.root:
            walk(rid)
        unused = [t for t in list(self.prims) + list(self.comps) if t not in seen]
        if unused:
            self.fatal("tasks not in the tree: " + ", ".join(self.node_text(t) for t in unused))
        if leaves != [p.id for p in self.r.primitives]:
            self.fatal("the primitive leaves in tree order are not the sequential plan: tree order "
                       + " ".join(map(str, leaves)) + ", steps " + " ".join(str(p.id) for p in self.r.primitives))
        canon = list(range(n + 1, n + 1 + len(order)))
        if order != canon:
            self.err(f"compound ids are not canonical (pre-order {order}, expected {canon})")

    # ---- task lists
    def units(self, ids: list, where: str) -> list:
        """[(comm ids before, node id)]; trailing communication is extra."""
        out, pending = [], []
        for nid in ids:
            if self.is_comm_node(nid):
                pending.append(nid)
            else:
                out.append((pending, nid))
                pending = []
        if pending:
            self.fatal(f"{self.node_text(pending[0])}: extra communication in {where}: "
                       "it is not followed by the action it would be inserted for")
        for comms, nid in out:
            if comms and nid not in self.prims:
                self.fatal(f"{self.node_text(comms[0])}: extra communication in {where}: it comes "
                           f"before {self.node_text(nid)}, a compound task")
        return out

    def match(self, units: list, specs: list, where: str) -> None:
        """specs: [(Subtask, name, args)]. The non-communication nodes must be the subtasks, in an
        order respecting `>`."""
        nodes = [nid for _, nid in units]

        def name_args(nid):
            t = self.prims.get(nid) or self.comps.get(nid)
            return t.name, tuple(t.parameters)

        def fits(nid, spec):
            name, args = name_args(nid)
            return name == spec[1] and len(args) == len(spec[2]) and all(same(x, y) for x, y in zip(args, spec[2]))

        ids = {s[0].id: i for i, s in enumerate(specs)}

        def search(i, used, ordered):
            if i == len(nodes):
                return True
            for j, spec in enumerate(specs):
                if used[j] or not fits(nodes[i], spec):
                    continue
                if ordered and any(k in ids and not used[ids[k]] for k in spec[0].after):
                    continue
                used[j] = True
                if search(i + 1, used, ordered):
                    return True
                used[j] = False
            return False

        if len(nodes) == len(specs) and search(0, [False] * len(specs), True):
            return
        want = ", ".join(show_call(s[1], s[2]) for s in specs)
        got = ", ".join(show_call(*name_args(n)) for n in nodes)
        if len(nodes) == len(specs) and search(0, [False] * len(specs), False):
            self.fatal(f"{where}: violated ordering: the children {got} do not respect the `>` "
                       f"orderings of the subtasks {want}")
        self.fatal(f"{where}: the children [{got}] are not the subtasks [{want}]")

    def run_list(self, ids: list, specs: list, depth: int, where: str) -> None:
        us = self.units(ids, where)
        self.match(us, specs, where)
        for comms, nid in us:
            if nid in self.prims:
                self.primitive(comms, nid)
            else:
                self.compound(nid, depth)

    # ---- compound tasks (S14)
    def ask(self, cond, env, what) -> bool:
        rd = Reads()
        ok = holds(self.m, cond, env, self.st, rd)
        q = question_problem(self.m, self.st, rd, what)
        if q:
            self.fatal(q)
        return ok

    def compound(self, nid: int, depth: int) -> None:
        c = self.comps[nid]
        where = self.node_text(nid)
        meth = self.d.method(c.name)
        if meth is None:
            self.fatal(f"{where}: no method {c.name} in the domain")
        if len(c.parameters) != len(meth.params):
            self.fatal(f"{where}: {len(c.parameters)} parameters, method {c.name} has {len(meth.params)}")
        if depth > self.o.depth_bound:      # S17: before the goal too (S14 step 1 is decomposing)
            self.fatal(f"{where}: decomposed at depth {depth} > max_depth {self.o.depth_bound} (S17)")
        env = {p.name: v for p, v in zip(meth.params, c.parameters)}
        if meth.goal is not None:
            g = self.ask(meth.goal, env, f"{where}: the goal")
            if g:
                if c.method is not None or c.children:
                    self.fatal(f"{where}: its goal holds, so the task must be skipped (no method, no children)")
                return
        if c.method is None:
            self.fatal(f"{where}: goal-skipped, but " + ("its goal does not hold" if meth.goal is not None
                                                          else "the method has no goal"))
        idx = c.method
        if not isinstance(idx, int) or not (0 <= idx < len(meth.alternatives)):
            self.fatal(f"{where}: method index {idx} out of range ({len(meth.alternatives)} alternatives)")
        alt = meth.alternatives[idx]
        if alt.name is not None and c.method_name is not None and alt.name != c.method_name:
            self.err(f"{where}: method_name {c.method_name} but alternative {idx} is {alt.name}")
        where = f"{where} (alternative {idx})"
        if not self.ask(alt.preconditions, env, f"{where}: the preconditions"):
            self.fatal(f"{where}: wrong method: the alternative's preconditions do not hold")
        # bindings: every legal choice is tried until the children match
        errors: list = []

        def bind(i, env):
            if i == len(alt.bindings):
                specs = [(s, s.task, self.eval_args(s.args, env)) for s in alt.subtasks]
                try:
                    self.match(self.units(list(c.children), where), specs, where)
                except _Fatal as exc:
                    errors.append(str(exc))
                    return None
                return specs
            b = alt.bindings[i]
            cands = list(self.d.objects_of(b.type))
            if b.mode == "selectordered" and b.order_fn is not None:
                keyed = []
                for o in cands:
                    e2 = dict(env)
                    e2[b.var] = o.name
                    try:
                        keyed.append((self.m.costs.order_key(b.order_fn, e2), o))
                    except HatpError as exc:
                        self.fatal(f"{where}: order function: {exc.message}")
                keyed.sort(key=lambda x: x[0], reverse=(b.order_dir == ">"))
                cands = [o for _, o in keyed]
            tried = False
            held: list = []
            for o in cands:
                e2 = dict(env)
                e2[b.var] = o.name
                rd = Reads()
                ok = holds(self.m, b.filter, e2, self.st, rd)
                q = question_problem(self.m, self.st, rd, f"{where}: the filter of {b.var} = {o.name}")
                if b.mode == "select":
                    if q or not ok:
                        if q:
                            errors.append(q)
                        continue
                    tried = True
                    held.append(o.name)
                    res = bind(i + 1, e2)
                    if res is not None:
                        return res
                    continue
                if q:
                    self.fatal(q)
                if ok:
                    tried = True
                    res = bind(i + 1, e2)
                    if res is None and errors:
                        errors.append(f"{where}: {b.mode.upper()} must take the first candidate "
                                      f"{b.var} = {o.name}")
                    return res
            if not tried:
                errors.append(f"{where}: binding {b.var}: no candidate satisfies the filter")
            elif b.mode == "select":
                errors.append(f"{where}: no SELECT candidate for {b.var} (of {', '.join(held)}) "
                              "gives these children")
            return None

        specs = bind(0, env)
        if specs is None:
            firsts = [e for e in errors if "first candidate" in e]
            selects = [e for e in errors if "no SELECT candidate" in e]
            if firsts:
                self.fatal(firsts[-1] + "; " + errors[0])
            if selects:
                self.fatal(selects[-1] + "; " + errors[0])
            self.fatal(errors[-1] if errors else f"{where}: no binding gives these children")
        self.run_list(list(c.children), specs, depth + 1, where)

    # ---- primitive tasks (S15)
    def check_prim_fields(self, p: Primitive, a: Action, args: tuple):
        where = self.node_text(p.id)
        cost = self.m.costs.cost(a, args)
        dur = self.m.costs.duration(a, args)
        if not num_eq(p.cost, cost):
            self.err(f"{where}: wrong cost {show_value(p.cost)}, the model gives {show_value(cost)}")
        if not (num_eq(p.duration[0], dur[0]) and num_eq(p.duration[1], dur[1])):
            self.err(f"{where}: wrong duration {list(map(show_value, p.duration))}, "
                     f"the model gives {list(map(show_value, dur))}")
        parts = participants(a, args)
        got = []
        for x in p.agents:
            if x not in got:
                got.append(x)
        if got != parts:
            self.err(f"{where}: agents {list(p.agents)}, the participants are {parts}")
        for prm, v in zip(a.params, args):
            if prm.type == ATTRIBUTE:
                if not (v is None or isinstance(v, AttrName)):
                    self.err(f"{where}: parameter {prm.name} is not an attribute name")
            elif prm.type in PRIMITIVE_TYPES:
                continue
            elif not isinstance(v, str) or v not in self.m.objects or \
                    not self.d.is_subtype(self.m.objects[v].type, prm.type):
                self.err(f"{where}: parameter {prm.name} = {show_value(v)} is not a {prm.type}")
        return cost, dur

    def check_reason(self, p: Primitive, want: Optional[Reason], fields=REASON_FIELDS) -> None:
        """A communication action's reason must be the one recomputed (docs/output.md)."""
        if want is None:
            return
        diff = reason_difference(want, p.reason, fields)
        if diff:
            self.err(f"{self.node_text(p.id)}: wrong reason: {diff}")

    def question_reason(self, p: Primitive, q: str, e: str, attr: str,
                        askers: Optional[set] = None) -> None:
        """The question's reason: myself does not know e.attr, q knows it, and the task named
        is one whose condition asks it on some branch (`askers`, from the branch search when it
        was exhaustive; else a task of the domain). Which one, of the branches that end with
        this question, is the planner's choice."""
        r = p.reason
        want = Reason("question", None, "", (), q, e, attr, UNKNOWN, KNOWN)
        self.check_reason(p, want, tuple(f for f in REASON_FIELDS
                                         if f not in ("action_name", "action_parameters")))
        if r is None:
            return
        named = show_call(r.action_name, r.action_parameters)
        task = self.d.action(r.action_name) or self.d.method(r.action_name)
        if task is None or len(task.params) != len(r.action_parameters):
            self.err(f"{self.node_text(p.id)}: wrong reason: no task {named} in the domain")
        elif askers is not None and not any(
                n == r.action_name and len(a) == len(r.action_parameters)
                and all(same(x, y) for x, y in zip(a, r.action_parameters)) for n, a in askers):
            self.err(f"{self.node_text(p.id)}: wrong reason: no branch asks this question at "
                     f"{named} (it is asked at "
                     + ", ".join(sorted(show_call(n, a) for n, a in askers)) + ")")

    def take_step(self, nid: int) -> Primitive:
        p = self.prims[nid]
        if self.next_step >= len(self.r.primitives) or self.r.primitives[self.next_step].id != nid:
            self.fatal(f"{self.node_text(nid)}: reached out of step order")
        self.next_step += 1
        return p

    def primitive(self, comms: list, nid: int) -> None:
        p = self.prims[nid]
        where = self.node_text(nid)
        a = self.d.action(p.name)
        if a is None:
            self.fatal(f"{where}: no action {p.name} in the domain")
        if a.is_comm:
            self.fatal(f"{where}: a communication action used as a subtask")
        if p.communication:
            self.err(f"{where}: labelled {p.communication} but it is not a communication action")
        if p.reason is not None:
            self.err(f"{where}: a reason, but it is not a communication action")
        args = tuple(p.parameters)
        if len(args) != len(a.params):
            self.fatal(f"{where}: {len(args)} parameters, {a.name} has {len(a.params)}")
        env = {q.name: v for q, v in zip(a.params, args)}
        pending = list(comms)
        while True:
            rd = Reads()
            holds(self.m, a.preconditions, env, self.st, rd)
            q = question_problem(self.m, self.st, rd, f"{where}: the preconditions")
            if q:
                self.fatal(q)
            need = required_communication(self.m, self.st, a, args, rd)
            if need is None:
                break
            kind, who, ent, attr, reason = need
            name = self.d.comm_action(kind)
            want = (self.m.me, who, ent, attr)
            want_text = f"[{kind}] {show_call(name or '<unmapped ' + kind + '>', want)} ({reason})"
            if name is None:
                self.fatal(f"{where}: needs {want_text} but no {kind} action is mapped in beliefManagement")
            if not pending:
                self.fatal(f"{where}: missing communication: it needs {want_text} first")
            cid = pending.pop(0)
            cp = self.take_step(cid)
            cwhere = self.node_text(cid)
            if cp.name != name or cp.communication != kind:
                self.fatal(f"{cwhere}: wrong type: expected {want_text}")
            cargs = tuple(cp.parameters)
            if len(cargs) != 4 or not all(same(x, y) for x, y in zip(cargs, want)):
                self.fatal(f"{cwhere}: wrong parameters: expected {want_text}")
            ca = self.d.action(name)
            if ca is None:
                self.fatal(f"{cwhere}: no action {name} in the domain")
            cenv = {q.name: v for q, v in zip(ca.params, cargs)}
            if not holds(self.m, ca.preconditions, cenv, self.st, Reads()):
                self.fatal(f"{cwhere}: precondition fails")
            cost, dur = self.check_prim_fields(cp, ca, cargs)
            self.check_reason(cp, expected_reason(self.m, self.st, a, args, rd, nid))
            ex = execute(self.m, self.st, ca, cargs)
            self.steps.append((ca, cargs, ex, cost, dur))
            self.st = ex.after
        if pending:
            self.fatal(f"{self.node_text(pending[0])}: extra communication: {where} needs no "
                       "(further) communication (participants already agree)")
        self.take_step(nid)
        if not holds(self.m, a.preconditions, env, self.st, Reads()):
            self.fatal(f"{where}: precondition fails")
        cost, dur = self.check_prim_fields(p, a, args)
        ex = execute(self.m, self.st, a, args, asking=True)
        if ex.if_question:
            self.fatal(f"{where}: {ex.if_question}")
        self.steps.append((a, args, ex, cost, dur))
        self.st = ex.after

    # ---- the whole plan
    def run_ok(self) -> None:
        self.check_structure()
        prob = self.d.problem
        if prob is None:
            self.fatal("the domain has no problem (no root tasks) to check the plan against")
        specs = [(s, s.task, self.eval_args(s.args, {})) for s in prob.tasks]
        self.run_list(list(self.r.root), specs, 1, "the root tasks")
        if self.next_step != len(self.r.primitives):
            self.fatal(f"only {self.next_step} of {len(self.r.primitives)} steps were reached")
        if prob.goal is not None and not holds(self.m, prob.goal, {}, self.st, Reads()):
            self.err("the problem goal does not hold in the final state (S18)")
        self.check_objective()

    def check_objective(self) -> None:
        r = self.r
        dv = derive(self.m, self.steps, self.o)
        if not num_eq(r.cost, dv.cost):
            self.err(f"objective: wrong cost {show_value(r.cost)}, recomputed {show_value(dv.cost)}")
        for name in sorted(set(r.penalties) | set(dv.penalties)):
            if name not in dv.penalties:
                self.err(f"objective: penalty {name} reported but no such active rule")
            elif name not in r.penalties:
                self.err(f"objective: penalty {name} = {show_value(dv.penalties[name])} missing")
            elif not num_eq(r.penalties[name], dv.penalties[name]):
                self.err(f"objective: wrong penalty {name} = {show_value(r.penalties[name])}, "
                         f"recomputed {show_value(dv.penalties[name])}")
        got = [(p, v) for p, v in r.objective]
        if len(got) != len(dv.objective) or any(p1 != p2 or not num_eq(v1, v2)
                                                for (p1, v1), (p2, v2) in zip(got, dv.objective)):
            self.err(f"objective: wrong objective {[[p, show_value(v)] for p, v in got]}, "
                     f"recomputed {[[p, show_value(v)] for p, v in dv.objective]}")
        for k, p in enumerate(r.primitives):
            if k >= len(dv.begin):
                break
            if not (num_eq(p.begin, dv.begin[k]) and num_eq(p.end, dv.end[k])):
                self.err(f"{self.node_text(p.id)}: scheduled {show_value(p.begin)}-{show_value(p.end)}, "
                         f"recomputed {show_value(dv.begin[k])}-{show_value(dv.end[k])} (S21)")
        if not num_eq(r.makespan, dv.makespan):
            self.err(f"objective: wrong makespan {show_value(r.makespan)}, recomputed {show_value(dv.makespan)}")
        ids = [p.id for p in r.primitives]
        for ag in sorted(set(r.streams) | set(dv.streams)):
            want = [ids[j - 1] for j in dv.streams.get(ag, [])]
            if list(r.streams.get(ag, [])) != want:
                self.err(f"streams: {ag} is {list(r.streams.get(ag, []))}, recomputed {want}")
        want_links = {(ids[i], ids[j]): {show_var(v) for v in vs} for (i, j), vs in dv.links.items()}
        got_links: dict = {}
        for l in r.links:
            if l.kind != "causal":
                continue
            if (l.source, l.target) in got_links:
                self.err(f"links: {l.source} -> {l.target} listed twice")
            got_links[(l.source, l.target)] = set(l.variables)
        for key in sorted(set(want_links) | set(got_links)):
            if key not in want_links:
                self.err(f"links: {key[0]} -> {key[1]} is not a causal link (S20)")
            elif key not in got_links:
                self.err(f"links: causal link {key[0]} -> {key[1]} missing "
                         f"({', '.join(sorted(want_links[key]))})")
            elif got_links[key] != want_links[key]:
                self.err(f"links: {key[0]} -> {key[1]} carries {sorted(got_links[key])}, "
                         f"recomputed {sorted(want_links[key])}")

    def run_question(self) -> None:
        r = self.r
        if len(r.primitives) != 1 or r.compounds:
            self.fatal(f"a QUESTION result must hold exactly one task, the question action "
                       f"(it has {len(r.primitives)} primitive and {len(r.compounds)} compound tasks)")
        p = r.primitives[0]
        where = self.node_text(p.id)
        name = self.d.comm_action("question")
        if self.m.me is None:
            self.fatal("a QUESTION result but no agent is myself (S3: no question is ever asked)")
        if name is None:
            self.fatal("a QUESTION result but no question action is mapped in beliefManagement")
        if p.name != name or p.communication != "question":
            self.fatal(f"{where}: the question must be [question] {name}(...)")
        if r.root != [p.id]:
            self.err(f"root is {r.root}, the question action {p.id} must be the only root")
        if p.id != 1 or p.step != 1:
            self.err(f"{where}: id {p.id} / step {p.step}, expected 1 / 1")
        args = tuple(p.parameters)
        a = self.d.action(name)
        if a is None:
            self.fatal(f"{where}: no action {name} in the domain")
        if len(args) != 4:
            self.fatal(f"{where}: a question has 4 parameters (myself, Q, E, attribute)")
        me, q, e, t = args
        if me != self.m.me:
            self.err(f"{where}: the first parameter must be myself ({self.m.me})")
        attr = t.name if isinstance(t, AttrName) else None
        if attr is None or not self.m.has_attr(e, attr):
            self.fatal(f"{where}: {show_value(e)}.{show_value(t)} is not a state variable")
        if q not in self.m.others:
            self.fatal(f"{where}: {show_value(q)} is not another agent")
        if r.question is None or (r.question.agent, r.question.entity, r.question.attribute) != (q, e, attr):
            self.err(f"question field {r.question} does not match the action ({q}, {e}, {attr})")
        search = BranchSearch(self.d, self.o, SEARCH_BUDGET, self.m).run()
        if search.plan is not None:
            self.err("a complete plan exists, and a complete plan is always preferred to a question "
                     "(S11): " + "; ".join(search.plan))
        cost_q = self.m.costs.cost(a, args)
        cheaper = sorted((c, k) for k, c in search.questions.items() if c < cost_q)
        if cheaper:
            c, (kq, ke, ka) = cheaper[0]
            self.err(f"{where}: a cheaper question ends another branch: ask {kq} about {ke}.{ka} "
                     f"(cost {show_value(c)}) (S11)")
        if (q, e, attr) in search.questions:
            pass                            # reached by a branch: right by construction
        elif search.exhausted:
            self.err(f"{where}: no branch ends with this question (S10: the branches ask "
                     + (", ".join(f"{k[0]} about {k[1]}.{k[2]}" for k in search.questions) or "nothing")
                     + ")")
        else:                               # search budget spent: the initial state only
            if self.st.get(None, e, attr) is not UNKNOWN:
                self.err(f"{where}: {self.m.me} knows {e}.{attr} initially "
                         f"({show_value(self.st.get(None, e, attr))}): no question about it")
            if self.st.get(q, e, attr) is not KNOWN:
                self.err(f"{where}: {q} is not known to know {e}.{attr} initially "
                         f"({show_value(self.st.get(q, e, attr))})")
        cost, dur = self.check_prim_fields(p, a, args)
        self.question_reason(p, q, e, attr, search.askers.get((q, e, attr)) if search.exhausted else None)
        if not num_eq(r.cost, cost):
            self.err(f"objective: wrong cost {show_value(r.cost)}, the question costs {show_value(cost)}")
        if r.penalties:
            self.err(f"objective: a QUESTION result has no penalties, got {r.penalties} (S11)")
        if len(r.objective) != 1 or r.objective[0][0] != 1 or not num_eq(r.objective[0][1], cost):
            self.err(f"objective: wrong objective {r.objective}, expected [[1, {show_value(cost)}]] (S11)")
        if not (num_eq(p.begin, 0) and num_eq(p.end, dur[1])):
            self.err(f"{where}: scheduled {show_value(p.begin)}-{show_value(p.end)}, expected 0-{show_value(dur[1])}")
        if not num_eq(r.makespan, dur[1]):
            self.err(f"objective: wrong makespan {show_value(r.makespan)}, expected {show_value(dur[1])}")
        for ag in participants(a, args):
            if r.streams.get(ag) != [p.id]:
                self.err(f"streams: {ag} is {r.streams.get(ag)}, expected [{p.id}]")


def validate(domain: Domain, result: PlanResult, options: PlanOptions = PlanOptions()) -> list[str]:
    """Replay `result` on `domain`; [] when valid, else one message per problem found.

    The replay stops at the first structural problem (a wrong decision makes the rest
    meaningless); field mismatches (cost, schedule, ...) are all collected."""
    rp = _Replay(domain, result, options)
    try:
        if result.report == "OK":
            rp.run_ok()
        elif result.report == "QUESTION":
            rp.run_question()
        elif result.report == "NO_PLAN":
            if result.primitives or result.compounds or result.root:
                rp.err("a NO_PLAN result must hold no tasks")
            if result.optimal and domain.problem is not None:
                search = BranchSearch(domain, options, SEARCH_BUDGET, rp.m).run()
                if search.plan is not None:
                    rp.err("NO_PLAN, but a complete plan exists within the bounds: "
                           + "; ".join(search.plan))
                elif search.questions:
                    k = next(iter(search.questions))
                    rp.err(f"NO_PLAN, but a branch ends with a question (ask {k[0]} about "
                           f"{k[1]}.{k[2]}): the result must be QUESTION (S11)")
        else:
            rp.err(f"unknown report {result.report!r}")
    except _Fatal as exc:
        rp.err(str(exc))
    except HatpError as exc:
        rp.err(f"evaluating a cost or duration: {exc.message}")
    return rp.errors
