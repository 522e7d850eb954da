"""The ASP translator: the domain reified as clingo facts (potassco style), and the tables to
read a model back. A pipeline of stages, each a module with one job, the data passed
explicitly from one to the next:

 1. values, domain_index, static: the number scale (costs.number_scale) and the value
    encoder; the model's lookups; static evaluation (what holds in every state).
 2. state.state_facts(domain, variants, ...) -> State: the agents, types, objects, state
    variables and initial values, the variables myself does not know with their answers.
 3. grounding.Grounder(...).build() -> network.Network: the ground tasks reachable from the
    problem's tasks, their decompositions and candidates, the root tasks, the communication
    and question actions; it writes their facts as it goes, with the condition nodes
    (conditions.py, hash-consed) and effects (effects.py), since node numbers follow the
    order in which trees are met. Interchangeable objects bound its candidates
    (symmetry.py).
 4. Analyses, functions of the network: divergence.Divergence (who may believe otherwise
    about what, and the communication actions before each action), bounds.Bounds (horizon,
    fewest ticks and actions, least costs, list and depth bounds), costs (the scales, costs
    paid in advance, the range check), social.social_facts (the social rules),
    nesting.nests (nested repeats), commute.reduce (commuting siblings, and the orderings
    they leave), projection.preferences (preferred decompositions), windows (the ticks a
    task can be the front at, and the last reads).
 5. emit.constants and emit.Facts: the #const lines and the result solve.py reads.

Python does only what grounding needs and nothing that plans: which alternative, which
candidate, which linearization, which communication, which question, and every state and
belief, are decided by the encodings (encodings/*.lp). No stage changes what an earlier one
returned; translate() returns every stage's result (Translation), reify() the facts.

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
  tundef(N).                           a term undefined in every state (E.T with T bound to NULL)
  bwrite(G,Ag,V). batom(G,Ag,V,X).     with belief management: an action's static net writes per agent
  scopy(G,Ag,V).                       a communication action copies myself's belief of V to Ag
  ifcond(G,I,R). ifguard(G,I,R,pos|neg).  the IF conditions myself evaluates executing G (S10)
  pgoal(R).                            the problem goal
  noquestion.                          no question action can be inserted
  tdur(G,D). rawcost(G,C).             duration in time quanta, cost in 1/unit_cost (costs.py)
  leastcost(G,C). prepay. rootcost(C). dextra(P,C).   least costs; costs paid in advance
  sched. needlinks. top(L).            the schedule is ground; intricateLinks; the questions' level
  ustate(Name,R,Pen,Pri). useq(Name,Pen,Pri,all|plain). effort(Name,A,B,W,Pri).
  wasted(Name,A,W,Pri). intricate(Name,W,Pri).   social rules (social.py; useq with the rules
                                       seqstep/4 and, in step(k), seqmatch/3)
  nestable(G,D).                       nested repeats (nesting.py)
  commute(P,J,J2). rcommute(J,J2).     commuting siblings (commute.py)
  hpref(P,V,X). hprefm(P,V,X).         preferred decompositions (projection.py)
  window(G,E,L). fewest(G,N). fewacts(G,N). rdend(V,L).   windows and bounds (windows.py)
  #const horizon, maxlist, maxsteps, nestwin, maxdepth, nvars, ns. usedepth.   (emit.py)
"""

from __future__ import annotations

import contextlib
import sys
from dataclasses import dataclass

from ...model import Domain
from ...options import PlanOptions
from . import commute, costs, nesting, projection, social, windows
from .bounds import Bounds
from .conditions import ConditionWriter
from .divergence import Divergence
from .domain_index import DomainIndex
from .effects import EffectWriter
from .emit import Facts, constants
from .graphs import interchangeable, strongly_connected, written_order_forced
from .grounding import Grounder
from .network import GroundTask, Network
from .reads import Reads
from .state import State, state_facts
from .static import StaticEvaluator
from .values import NOMYSELF, Values, q

__all__ = ["reify", "domain_facts", "translate", "Facts", "Translation", "GroundTask", "Network",
           "Values", "NOMYSELF", "q", "interchangeable", "strongly_connected", "written_order_forced"]


@dataclass(frozen=True)
class Translation:
    """Every stage's result for one domain (tests and measurements read them)."""
    facts: Facts
    network: Network
    state: State
    static: StaticEvaluator
    reads: Reads
    divergence: Divergence
    comm_bound: dict[str, int]
    bounds: Bounds
    reduction: commute.Reduction      # the commuting siblings and the orderings they leave
    lines: list[str]                  # the facts text's lines, in order


@contextlib.contextmanager
def _deep_recursion():
    """Room for the recursive bounds over deep task graphs (windows' maxsize)."""
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 20000))
    try:
        yield
    finally:
        sys.setrecursionlimit(old)


def translate(domain: Domain, options: PlanOptions, variants: tuple = ()) -> Translation:
    """The pipeline (module docstring). variants: domains equal to `domain` but for their
    initial statements and world block (a belief sweep); the initial values they disagree on
    become externals."""
    variants = tuple(variants)
    me = domain.myself or NOMYSELF
    bm = domain.myself is not None
    values = Values(costs.number_scale(domain, variants))
    index = DomainIndex(domain, me)
    static = StaticEvaluator(index, me, bm, variants)
    reads = Reads(index, static)
    state = state_facts(domain, variants, me, bm, values)
    out = list(state.lines)
    conds = ConditionWriter(values, static, index, me, out)
    effects = EffectWriter(conds, static, index, reads, values, bm, out)
    net = Grounder(domain, options, index, static, conds, effects, values, state, bm, out).build()

    div = Divergence(net, index, static, reads, bm, variants)
    comm_bound = div.comm_bounds()
    bounds = Bounds(net, options, comm_bound)
    if not net.questions:
        # no question action: a read of a variable myself does not know ends its branch
        # without a plan, so a branch ends well only by executing its whole list
        out.append("noquestion.")
    sc = costs.scale(net, options)
    out.extend(costs.cost_facts(net, sc))
    least = None if options.first else bounds.least_cost_of(sc.unit)
    lines, leastcost_max = costs.least_cost_facts(net, least)
    out.extend(lines)
    soc = social.social_facts(social.kept_rules(domain, options), domain, conds, sc, values, out)
    lines, rootcost, dextra_max = costs.prepaid_facts(net, least, sc.unit)
    out.extend(lines)
    charges = costs.Charges(least is not None, rootcost, dextra_max, leastcost_max)
    out.extend(nesting.nests(net, options, bm, soc.rules))
    reduction = commute.reduce(net, reads, div.divergence() if bm else {}, soc.rules, options, bm)
    out.extend(reduction.facts)     # S25, encodings/reduction.lp
    if not (bm or net.questions or variants or soc.rules):
        prefs = projection.preferences(net, static, bounds.fewest_ticks())
        out.extend(projection.preference_facts(prefs, index, values))
    with _deep_recursion():
        lines, last = windows.windows(bounds, net, reduction.root_after, reduction.dec_children,
                                      options.max_steps)
    out.extend(lines)
    if soc.needlinks:
        out.extend(windows.read_ends(net, reads, index, last))
    h = bounds.h
    costs.check_ranges(net, options, h, sc, soc.top, soc.rules, charges, least)
    usedepth = options.depth_bound < min(h, bounds.max_tree_depth()) and not bounds.depth_bound_redundant()
    out.extend(constants(h, bounds.list_bound(), options.max_steps, nesting.NEST_WINDOW,
                         options.depth_bound, usedepth, state.nvars, values.ns))
    facts = Facts(text="\n".join(out) + "\n", ns=values.ns, unit=sc.unit, unit_cost=sc.unit_cost,
                  unit_time=sc.unit_time, horizon=h, horizon_exact=bounds.exact, tasks=net.tasks,
                  dls=net.dls, dec_task=net.dec_task, roots=net.root_syms,
                  step_rules="\n".join(soc.step_rules) + "\n", min_ticks=bounds.min_ticks(),
                  cost_floor=bounds.cost_floor(bounds.least_cost_of(sc.unit), soc.rules),
                  costs=net.costs, durations=net.durations, static_reads=net.sread_terms,
                  answerable=state.answerable, ansvals=state.ansvals, myself=me,
                  rules=list(soc.rules), top=soc.top, variant_externals=state.variant_externals)
    return Translation(facts, net, state, static, reads, div, comm_bound, bounds, reduction, out)


def reify(domain: Domain, options: PlanOptions, variants: tuple = ()) -> Facts:
    """The domain as facts. With variants (domains that differ from it only in their initial
    statements and world block), one program for all of them: see AspSession.select."""
    return translate(domain, options, variants).facts


def domain_facts(domain: Domain, options: PlanOptions) -> str:
    """The domain reified as facts (the interface of docs/architecture.md)."""
    return reify(domain, options).text
