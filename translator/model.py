"""The typed model of a HATP scenario: what the parsers produce and what every planner reads.

This module is the contract between the front ends (HATP text, HDDL), the two planners, the
validator and the output. It holds plain frozen dataclasses and no behaviour beyond small,
obvious helpers: a planner derives everything it needs from these values itself, so that the
two planners share no planning logic.

Runtime values (initial state, world, literals) are represented as:
  entity name        -> str                 ("JIDO", "PINK_TRASHBIN")
  string literal     -> StrVal("robot")
  int / decimal      -> int / fractions.Fraction (exact; decimals are written with at most 3 places)
  bool               -> bool
  NULL               -> None
  unknown / known    -> UNKNOWN / KNOWN      (belief values, see docs/language.md sections 3 and 7)
  set value          -> frozenset of the above
  attribute name     -> AttrName("isIn")    (the 4th parameter of a communication action)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from fractions import Fraction
from typing import Optional, Union


# --------------------------------------------------------------------------- positions

@dataclass(frozen=True)
class Pos:
    """A place in a source file, 1-based line and column."""
    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


NOPOS = Pos("<none>", 0, 0)


# --------------------------------------------------------------------------- runtime values

@dataclass(frozen=True)
class StrVal:
    """A string literal value ("robot"), kept apart from entity names."""
    text: str

    def __str__(self) -> str:
        return '"' + self.text + '"'


@dataclass(frozen=True)
class AttrName:
    """An attribute used as a value: the subject of a communication action."""
    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class _Special:
    name: str

    def __str__(self) -> str:
        return self.name

    def __repr__(self) -> str:
        return self.name.upper()

    def __reduce__(self) -> str:
        # the two values are singletons (compared with `is`): a pickle names them
        # (translator/frontend/parse_cache.py keeps models as pickles)
        return self.name.upper()


UNKNOWN = _Special("unknown")
KNOWN = _Special("known")

Value = Union[str, StrVal, AttrName, int, Fraction, bool, None, _Special, frozenset]

# The name of the predefined agent type, of the "any entity" type and of the attribute type.
AGENT = "Agent"
ENTITY = "Entity"
ATTRIBUTE = "Attribute"
# Primitive value types of attributes.
PRIMITIVE_TYPES = ("string", "bool", "int", "number")


# --------------------------------------------------------------------------- terms

@dataclass(frozen=True)
class Lit:
    """A literal: int, Fraction, StrVal, bool or None (NULL)."""
    value: Value
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class BeliefLit:
    """`unknown` or `known` used as a term (compared with a belief read, or assigned)."""
    value: _Special
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class ObjRef:
    """A declared object or agent by name."""
    name: str
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Myself:
    """The keyword `myself` as a term: the agent the system plans for."""
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Var:
    """A variable: a parameter, a binding, a FORALL/EXIST variable or a pattern variable."""
    name: str
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class AttrRef:
    """`base.attr` or, with `agent`, `base(agent).attr` (agent's belief).

    `attr` is an attribute name, or a Var of type Attribute (inside communication actions,
    `E(X).T`). Chains are nested: `A.holding.isAt` is AttrRef(AttrRef(Var A, holding), isAt).
    """
    base: "Term"
    attr: Union[str, Var]
    agent: Optional["Term"] = None
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Size:
    """`size(E.a)`: the number of values of a set attribute."""
    ref: AttrRef
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class BinOp:
    """Arithmetic in cost and duration expressions: op in + - * /."""
    op: str
    left: "Term"
    right: "Term"
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Call:
    """A call of a function from the costs module: `costFn(2)`, `durationFn(1, 3)`."""
    name: str
    args: tuple["Term", ...]
    pos: Pos = field(default=NOPOS, compare=False)


Term = Union[Lit, BeliefLit, ObjRef, Myself, Var, AttrRef, Size, BinOp, Call]


# --------------------------------------------------------------------------- conditions

@dataclass(frozen=True)
class Compare:
    """`left op right` with op in == != < <= > >=."""
    op: str
    left: Term
    right: Term
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Member:
    """`elem in set_ref` (negated: `elem not in set_ref`)."""
    elem: Term
    set_ref: AttrRef
    negated: bool = False
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class And:
    """A list of conditions: all must hold. And(()) is true."""
    items: tuple["Cond", ...] = ()
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Or:
    """`OR { conds } { conds } ...`: any block holds."""
    items: tuple[And, ...]
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Not:
    """`NOT { conds }`."""
    item: And
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Quant:
    """`FORALL(Type V, {filter}, {body})` (kind "forall") or `EXIST(...)` (kind "exist").

    Ranges over the objects of Type (entity types include their subtypes; `Entity` is every
    object) in declaration order; the object must satisfy `filter` and then `body`.
    """
    kind: str
    type: str
    var: str
    filter: And
    body: And
    pos: Pos = field(default=NOPOS, compare=False)


Cond = Union[Compare, Member, And, Or, Not, Quant]
TRUE = And(())


# --------------------------------------------------------------------------- effects

@dataclass(frozen=True)
class Assign:
    """`target = value;` (target may be a belief write `E(X).a`)."""
    target: AttrRef
    value: Term
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class SetAdd:
    """`target <<= value;` add a value to a set attribute."""
    target: AttrRef
    value: Term
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class SetRemove:
    """`target =>> value;` remove a value from a set attribute."""
    target: AttrRef
    value: Term
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class IfEff:
    """`IF { cond } { then } ELSE { otherwise }`."""
    cond: And
    then: tuple["Effect", ...]
    otherwise: tuple["Effect", ...] = ()
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class ForallEff:
    """`FORALL(Type V, {filter}, { effects })`."""
    type: str
    var: str
    filter: And
    body: tuple["Effect", ...]
    pos: Pos = field(default=NOPOS, compare=False)


Effect = Union[Assign, SetAdd, SetRemove, IfEff, ForallEff]


# --------------------------------------------------------------------------- fact database

@dataclass(frozen=True)
class EntityType:
    """A declared entity type. `parent` is a supertype (HDDL `a - b`); HATP types have none."""
    name: str
    parent: Optional[str] = None
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Attribute:
    """An attribute of an entity type: static or dynamic, atom or set, with a value type.

    value_type: one of PRIMITIVE_TYPES, an entity type name, AGENT or ENTITY.
    """
    owner: str
    name: str
    static: bool
    is_set: bool
    value_type: str
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Obj:
    """A declared object (`X = new Type;`) or agent (`type == AGENT`)."""
    name: str
    type: str
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class InitialValue:
    """One initialisation statement, in file order.

    agent None: the value for myself and every agent; otherwise for that agent only.
    attr None: a whole-entity statement `E(A) = unknown` (every attribute of E unknown to A).
    op: "=" (assign; value may be UNKNOWN or KNOWN; for a set attribute a frozenset value
    assigns the whole set, as the driver does when a question about a set is answered) or
    "<<=" (add value to a set).
    """
    entity: str
    attr: Optional[str]
    agent: Optional[str]
    op: str
    value: Value
    pos: Pos = field(default=NOPOS, compare=False)


# --------------------------------------------------------------------------- HTN

@dataclass(frozen=True)
class Param:
    """A typed parameter `Type Name`."""
    name: str
    type: str
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Binding:
    """`V = SELECT(Type, {filter});` and its variants.

    mode: "select" (every candidate is an alternative), "selectonce" (the first candidate in
    declaration order), "selectordered" (the first after sorting by `order_fn`, `order_dir`
    "<" ascending or ">" descending; ties keep declaration order).
    """
    var: str
    mode: str
    type: str
    filter: And
    order_fn: Optional[Call] = None
    order_dir: str = "<"
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Subtask:
    """`n: Task(args) > k, j;` subtask n comes after k and j."""
    id: int
    task: str
    args: tuple[Term, ...]
    after: tuple[int, ...] = ()
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Decomposition:
    """One `{ preconditions; subtasks }` alternative of a method.

    Evaluation order: preconditions (over the method's parameters), then the bindings in order
    (each filter may read parameters and earlier bindings), then the subtasks.
    `name` is the HDDL method name (None for HATP, whose alternatives are numbered from 0).
    """
    preconditions: And
    bindings: tuple[Binding, ...]
    subtasks: tuple[Subtask, ...]
    name: Optional[str] = None
    pos: Pos = field(default=NOPOS, compare=False)

    @cached_property
    def subtask_vars(self) -> frozenset[str]:
        """The variables some subtask takes as an argument (a binding outside them is only a
        witness of the preconditions)."""
        return frozenset(t.name for st in self.subtasks for t in st.args if isinstance(t, Var))


@dataclass(frozen=True)
class Method:
    """A compound task: an optional goal and its alternatives."""
    name: str
    params: tuple[Param, ...]
    goal: Optional[And]
    alternatives: tuple[Decomposition, ...]
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class Action:
    """A primitive task (`action`) or a communication action (`commAction`).

    cost: a Term (default Lit(1)). duration: one Term, or a (lo, hi) pair of Terms (default
    Lit(1)). A communication action has parameters (Agent A, Agent B, Entity E, Attribute T).
    """
    name: str
    params: tuple[Param, ...]
    preconditions: And
    effects: tuple[Effect, ...]
    cost: Term
    duration: Union[Term, tuple[Term, Term]]
    is_comm: bool = False
    pos: Pos = field(default=NOPOS, compare=False)

    @property
    def participant_indexes(self) -> tuple[int, ...]:
        """Indexes of the parameters of type Agent; the first is the actor."""
        return tuple(i for i, p in enumerate(self.params) if p.type == AGENT)


# --------------------------------------------------------------------------- social rules

@dataclass(frozen=True)
class UndesirableState:
    name: str
    cond: And
    penalty: Fraction
    priority: int = 1
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class PatternStep:
    """One action of an undesirable-sequence pattern; args are Var (pattern variables,
    bound consistently across the pattern) or ObjRef/Lit constants."""
    action: str
    args: tuple[Term, ...]
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class UndesirableSequence:
    name: str
    pattern: tuple[PatternStep, ...]
    penalty: Fraction
    priority: int = 1
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class EffortBalancing:
    agents: tuple[str, ...]
    weight: Fraction
    priority: int = 1
    name: str = "effortBalancing"
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class WastedTime:
    agents: tuple[str, ...]
    weight: Fraction
    priority: int = 1
    name: str = "wastedTime"
    pos: Pos = field(default=NOPOS, compare=False)


@dataclass(frozen=True)
class IntricateLinks:
    weight: Fraction
    priority: int = 1
    name: str = "intricateLinks"
    pos: Pos = field(default=NOPOS, compare=False)


SocialRule = Union[UndesirableState, UndesirableSequence, EffortBalancing, WastedTime, IntricateLinks]


# --------------------------------------------------------------------------- the scenario

@dataclass(frozen=True)
class Problem:
    """The problem: root tasks (with orderings), the true world (answers to questions), and an
    optional goal that the final state must satisfy (HDDL `:goal`; HATP problems have none)."""
    tasks: tuple[Subtask, ...]
    world: tuple[InitialValue, ...] = ()
    goal: Optional[And] = None
    pos: Pos = field(default=NOPOS, compare=False)


class BmEntry(tuple):
    """A `(kind, commAction name)` pair of Domain.belief_management that also remembers where
    it was written (`.pos`), so that checks can point at it. It compares as a plain tuple."""

    pos: Pos

    def __new__(cls, kind: str, name: str, pos: Pos):
        obj = super().__new__(cls, (kind, name))
        obj.pos = pos
        return obj

    def __reduce__(self):
        return (BmEntry, (self[0], self[1], self.pos))


@dataclass(frozen=True)
class Domain:
    """Everything a scenario file declares, in declaration order.

    `myself` is the name of the agent declared `X = myself;` (None: belief management off).
    `belief_management` maps "information" / "contradiction" / "question" to commAction names.
    `costs_module` is the path of the `--costs` file, if any (functions are called by the
    planners through translator.costs, with the values of their arguments).
    `interchangeable`: classes of objects that every permutation maps to the same problem
    (symmetry.py, HDDL only); a planner may keep only plans whose objects of a class first
    appear in declaration order.
    """
    types: tuple[EntityType, ...]
    attributes: tuple[Attribute, ...]
    objects: tuple[Obj, ...]
    myself: Optional[str]
    initial: tuple[InitialValue, ...]
    methods: tuple[Method, ...]
    actions: tuple[Action, ...]
    belief_management: tuple[tuple[str, str], ...] = ()
    social_rules: tuple[SocialRule, ...] = ()
    problem: Optional[Problem] = None
    costs_module: Optional[str] = None
    interchangeable: tuple[tuple[str, ...], ...] = ()   # symmetry.py: classes of objects
    source: str = "<none>"
    pos: Pos = field(default=NOPOS, compare=False)

    # Small lookups every consumer needs; they derive, they do not plan.
    def method(self, name: str) -> Optional[Method]:
        return next((m for m in self.methods if m.name == name), None)

    def action(self, name: str) -> Optional[Action]:
        return next((a for a in self.actions if a.name == name), None)

    def attribute(self, owner: str, name: str) -> Optional[Attribute]:
        """The attribute `name` of type `owner` or of one of its supertypes."""
        for t in self.type_ancestry(owner):
            for a in self.attributes:
                if a.owner == t and a.name == name:
                    return a
        return None

    def attributes_of(self, type_name: str) -> tuple[Attribute, ...]:
        """Every attribute an object of this type has, supertypes' first, declaration order."""
        chain = list(reversed(self.type_ancestry(type_name)))
        return tuple(a for t in chain for a in self.attributes if a.owner == t)

    def type_ancestry(self, type_name: str) -> list[str]:
        """The type and its supertypes, nearest first."""
        parents = {t.name: t.parent for t in self.types}
        out: list[str] = []
        t: Optional[str] = type_name
        while t is not None and t not in out:
            out.append(t)
            t = parents.get(t)
        return out

    def is_subtype(self, sub: str, sup: str) -> bool:
        return sup == ENTITY or sup in self.type_ancestry(sub)

    def objects_of(self, type_name: str) -> tuple[Obj, ...]:
        """Objects of the type or its subtypes (every object for `Entity`), declaration order."""
        return tuple(o for o in self.objects if self.is_subtype(o.type, type_name))

    def object(self, name: str) -> Optional[Obj]:
        return next((o for o in self.objects if o.name == name), None)

    @property
    def agents(self) -> tuple[str, ...]:
        """Agent names in declaration order (myself included)."""
        return tuple(o.name for o in self.objects if o.type == AGENT)

    def predecessors(self) -> dict[str, str]:
        """Each member of an interchangeable class but the first -> the member before it."""
        return {c[i]: c[i - 1] for c in self.interchangeable for i in range(1, len(c))}

    def comm_action(self, kind: str) -> Optional[str]:
        """The commAction name mapped to "information", "contradiction" or "question"."""
        return dict(self.belief_management).get(kind)
