"""The HATP parse tree (lark's, translator/frontend/grammar.lark) -> the typed model
(translator/model.py).

`Builder(filename, text)` walks one parse tree top-down, carrying the names in scope, so that
every identifier in a term becomes a `Var` (a parameter, a binding, a FORALL/EXIST variable, a
pattern variable) or an `ObjRef` (a declared object), and anything else is a positioned
"unknown name" error. `domain(tree)` builds a whole scenario; `task_call`, `init_stmt` and
`load_names` serve parser.py's `--task` and initial statements and the sweep's --vary file.

The builder only does what needs the parse tree: scoping, the shape of terms (which postfix
forms are attribute reads, belief reads or calls), and the things the model cannot even hold
(two `myself`, two cost blocks in one action). Everything that can be checked on the model is
left to translator/frontend/checks.py, which also serves the HDDL front end. Every error is a
HatpError at the position of the tree node concerned.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Optional, Union

from ..errors import HatpError
from .lark_import import Token, Tree
from ..model import (AGENT, ATTRIBUTE, ENTITY, KNOWN, PRIMITIVE_TYPES, UNKNOWN, Action, And,
                    Assign, BmEntry, AttrRef, Attribute, BeliefLit, BinOp, Binding, Call, Compare,
                    Decomposition, Domain, EffortBalancing, EntityType, ForallEff, IfEff,
                    InitialValue, IntricateLinks, Lit, Member, Method, Myself, Not, Obj, ObjRef,
                    Or, Param, PatternStep, Pos, Problem, Quant, SetAdd, SetRemove, Size, StrVal,
                    Subtask, Term, UndesirableSequence, UndesirableState, Var, WastedTime)


# --------------------------------------------------------------------------- scopes

@dataclass(frozen=True)
class _Scope:
    """Names in scope -> their type (None when unknown, e.g. pattern variables).

    `pattern`: in an undesirableSequence pattern, a name that is not an object is a pattern
    variable (a Var) instead of an error.
    """
    names: dict = field(default_factory=dict)
    pattern: bool = False

    def bind(self, name: str, type_name: Optional[str]) -> "_Scope":
        return _Scope({**self.names, name: type_name}, self.pattern)


@dataclass(frozen=True)
class _Ctx:
    """What a term may contain where it is written: calls and arithmetic only in costs."""
    calls: bool = False
    arith: bool = False


_PLAIN = _Ctx()
_COST = _Ctx(calls=True, arith=True)

_COMPARE_OPS = {"eq": "==", "ne": "!=", "lt": "<", "le": "<=", "gt": ">", "ge": ">="}
_ARITH_OPS = {"add": "+", "sub": "-", "mul": "*", "div": "/"}
_BLOCK_NAMES = {"factdatabase": "factdatabase", "htn": "HTN", "socialrules": "socialrules",
                "problem": "problem"}
_PREDEFINED_TYPES = (AGENT, ENTITY, ATTRIBUTE) + PRIMITIVE_TYPES


# --------------------------------------------------------------------------- the builder

class Builder:
    """Walks one parse tree and builds the model; knows the file name for positions."""

    def __init__(self, filename: str, text: str):
        self.file = filename
        self.text = text
        self.objects: set[str] = set()
        self.myself: Optional[str] = None

    # ------------------------------------------------------------------ helpers

    def pos(self, node: Union[Tree, Token]) -> Pos:
        if isinstance(node, Token):
            return Pos(self.file, node.line or 1, node.column or 1)
        if node.meta.empty:
            return Pos(self.file, 1, 1)
        return Pos(self.file, node.meta.line, node.meta.column)

    def error(self, node: Union[Tree, Token], message: str) -> HatpError:
        return HatpError(self.pos(node), message)

    def load_names(self, domain: Domain) -> None:
        """Objects and myself of an already built domain (for `--task`)."""
        self.objects = {o.name for o in domain.objects}
        self.myself = domain.myself

    def integer(self, tok: Token, what: str) -> int:
        if "." in tok.value:
            raise self.error(tok, f"expected an integer {what}, got {tok.value}")
        return int(tok.value)

    @staticmethod
    def number(tok: Token) -> Union[int, Fraction]:
        return Fraction(tok.value) if "." in tok.value else int(tok.value)

    # ------------------------------------------------------------------ the file

    def domain(self, tree: Tree) -> Domain:
        blocks: dict[str, Tree] = {}
        bm_trees: list[Tree] = []
        for block in tree.children:
            if block.data == "belief_mgmt":
                bm_trees.append(block)
                continue
            if block.data in blocks:
                raise self.error(block, f"a second {_BLOCK_NAMES[block.data]} block: "
                                        f"expected only one per file")
            blocks[block.data] = block
        for required in ("factdatabase", "htn"):
            if required not in blocks:
                raise HatpError(Pos(self.file, 1, 1), f"expected a {_BLOCK_NAMES[required]} block")
        htn = blocks["htn"]
        bm_trees += [c for c in htn.children if isinstance(c, Tree) and c.data == "belief_mgmt"]
        types, attributes, objects, initial = self.factdatabase(blocks["factdatabase"])
        methods, actions = self.htn(htn)
        rules = self.socialrules(blocks["socialrules"]) if "socialrules" in blocks else ()
        problem = self.problem(blocks["problem"]) if "problem" in blocks else None
        return Domain(types=types, attributes=attributes, objects=objects, myself=self.myself,
                      initial=initial, methods=methods, actions=actions,
                      belief_management=self.belief_management(bm_trees), social_rules=rules,
                      problem=problem, source=self.file, pos=Pos(self.file, 1, 1))

    # ------------------------------------------------------------------ factdatabase

    def factdatabase(self, tree: Tree):
        types: list[EntityType] = []
        attributes: list[Attribute] = []
        objects: list[Obj] = []
        inits: list[Tree] = []
        for stmt in tree.children:
            kind = stmt.data
            if kind == "def_type":
                for tok in stmt.children:
                    if tok.value in _PREDEFINED_TYPES:
                        raise self.error(tok, f"{tok.value} is a predefined type: "
                                              f"expected a new type name")
                    types.append(EntityType(tok.value, None, self.pos(tok)))
            elif kind == "def_attrs":
                owner = stmt.children[0]
                attributes += [self.attr_decl(owner.value, d) for d in stmt.children[1:]]
            elif kind == "new_obj":
                name, type_tok = stmt.children
                objects.append(Obj(name.value, type_tok.value, self.pos(name)))
            elif kind == "myself_decl":
                name = stmt.children[0]
                if self.myself is not None:
                    raise self.error(name, f"a second myself: {self.myself} is already myself "
                                           f"(expected at most one 'X = myself;')")
                self.myself = name.value
                objects.append(Obj(name.value, AGENT, self.pos(name)))
            else:
                inits.append(stmt)
        self.objects = {o.name for o in objects}
        initial = tuple(self.init_stmt(s) for s in inits)
        return tuple(types), tuple(attributes), tuple(objects), initial

    def attr_decl(self, owner: str, tree: Tree) -> Attribute:
        mutability, kind, value_type, name = tree.children
        return Attribute(owner, name.value, mutability.data == "static", kind.data == "set",
                         value_type.value, self.pos(tree))

    def init_stmt(self, tree: Tree, world: bool = False) -> InitialValue:
        """`E.a = v;`, `E(A).a = v;`, `E.a <<= v;`, `E(A) = unknown;` (in file order, S2)."""
        target, *rest = tree.children
        value_node = rest[-1]
        op = "=" if tree.data == "init_assign" else "<<="
        entity = target.children[0].value
        agent = attr = None
        if target.data == "plain_target":
            attr = target.children[1].value
        else:
            agent = self.agent_name(target.children[1])
            if target.data == "agent_target":
                attr = target.children[2].value
        value = self.value(value_node)
        if world and agent is not None:
            raise self.error(target, "the world block gives the true values: expected E.a "
                                     "without an agent")
        if world and value in (UNKNOWN, KNOWN):
            raise self.error(value_node, f"the world block gives the true values: "
                                         f"expected a value, not {value}")
        if attr is None and (op != "=" or value is not UNKNOWN):
            raise self.error(value_node, f"expected 'unknown' in {entity}({agent}) = unknown "
                                         f"(a whole entity can only be unknown)")
        if op == "<<=" and value in (UNKNOWN, KNOWN):
            raise self.error(value_node, f"cannot add {value} to a set: expected a value")
        return InitialValue(entity, attr, agent, op, value, self.pos(tree))

    def agent_name(self, node: Token) -> str:
        if node.type == "MYSELF":
            if self.myself is None:
                raise self.error(node, "myself is used but no agent is declared "
                                       "myself (expected 'X = myself;' in the factdatabase)")
            return self.myself
        return node.value

    def value(self, node: Union[Tree, Token]):
        """A value of the factdatabase or the world block."""
        if isinstance(node, Token):
            if node.type == "MYSELF":
                return self.agent_name(node)
            return {"TRUE": True, "FALSE": False, "NULL": None, "UNKNOWN": UNKNOWN,
                    "KNOWN": KNOWN}[node.type]
        tok = node.children[0]
        if node.data == "number":
            return self.number(tok)
        if node.data == "neg_number":
            return -self.number(tok)
        if node.data == "string":
            return StrVal(tok.value[1:-1])
        return tok.value  # obj_value: an entity name, checked by checks.py

    # ------------------------------------------------------------------ HTN

    def htn(self, tree: Tree):
        methods: list[Method] = []
        actions: list[Action] = []
        for item in tree.children:
            if item.data == "method":
                methods.append(self.method(item))
            elif item.data in ("action", "comm_action"):
                actions.append(self.action(item, item.data == "comm_action"))
        return tuple(methods), tuple(actions)

    def params(self, children: list) -> tuple[tuple[Param, ...], _Scope, list]:
        """The optional `params` node at the front of `children`; returns the rest too."""
        if children and isinstance(children[0], Tree) and children[0].data == "params":
            params = []
            scope = _Scope()
            for p in children[0].children:
                type_tok, name_tok = p.children
                if name_tok.value in scope.names:
                    raise self.error(name_tok, f"parameter {name_tok.value} is declared twice")
                params.append(Param(name_tok.value, type_tok.value, self.pos(p)))
                scope = scope.bind(name_tok.value, type_tok.value)
            return tuple(params), scope, children[1:]
        return (), _Scope(), children

    def method(self, tree: Tree) -> Method:
        name, *rest = tree.children
        params, scope, rest = self.params(rest)
        goal = None
        alternatives = []
        for part in rest:
            if part.data == "goal":
                goal = self.cond_block(part.children[0], scope)
            else:
                alternatives.append(self.alternative(part, scope))
        return Method(name.value, params, goal, tuple(alternatives), self.pos(tree))

    def alternative(self, tree: Tree, scope: _Scope) -> Decomposition:
        """Preconditions see the parameters; bindings (in order) and subtasks see the bindings
        too. A binding's variable is in scope in its own filter (it is the candidate)."""
        pre = And((), self.pos(tree))
        bindings: list[Binding] = []
        subtask_trees: list[Tree] = []
        for part in tree.children:
            if part.data == "preconditions":
                pre = self.cond_block(part.children[0], scope)
                continue
            for item in part.children:
                if item.data == "subtask":
                    subtask_trees.append(item)
                    continue
                binding = self.binding(item, scope)
                scope = scope.bind(binding.var, binding.type)
                bindings.append(binding)
        subtasks = tuple(self.subtask(s, scope) for s in subtask_trees)
        return Decomposition(pre, tuple(bindings), subtasks, None, self.pos(tree))

    def binding(self, tree: Tree, scope: _Scope) -> Binding:
        var, type_tok, filter_tree, *order = tree.children
        if var.value in scope.names:
            raise self.error(var, f"{var.value} is already a parameter or a binding: "
                                  f"expected a new variable name")
        inner = scope.bind(var.value, type_tok.value)
        filt = self.cond_block(filter_tree, inner)
        order_fn = None
        direction = "<"
        if tree.data == "selectordered":
            call_tree, dir_tree = order
            order_fn = self.call(call_tree, inner)
            direction = "<" if dir_tree.data == "asc" else ">"
        return Binding(var.value, tree.data, type_tok.value, filt, order_fn, direction,
                       self.pos(tree))

    def subtask(self, tree: Tree, scope: _Scope) -> Subtask:
        id_tok, name, *rest = tree.children
        args: tuple[Term, ...] = ()
        after: list[int] = []
        for part in rest:
            if part.data == "args":
                args = self.args(part, scope, _PLAIN)
            else:
                after += [self.integer(t, "subtask id") for t in part.children]
        return Subtask(self.integer(id_tok, "subtask id"), name.value, args, tuple(after),
                       self.pos(tree))

    def args(self, tree: Tree, scope: _Scope, ctx: _Ctx) -> tuple[Term, ...]:
        return tuple(self.term(a, scope, ctx) for a in tree.children)

    def call(self, tree: Tree, scope: _Scope) -> Call:
        name, *rest = tree.children
        args = self.args(rest[0], scope, _COST) if rest else ()
        return Call(name.value, args, self.pos(tree))

    def task_call(self, tree: Tree):
        name, *rest = tree.children
        args = self.args(rest[0], _Scope(), _PLAIN) if rest else ()
        return name, args

    def action(self, tree: Tree, is_comm: bool) -> Action:
        name, *rest = tree.children
        params, scope, rest = self.params(rest)
        seen: dict[str, Tree] = {}
        pre = And((), self.pos(tree))
        effects: tuple = ()
        cost: Term = Lit(1, self.pos(tree))
        duration: Union[Term, tuple[Term, Term]] = Lit(1, self.pos(tree))
        for part in rest:
            if part.data in seen:
                word = {"a_pre": "preconditions", "a_eff": "effects", "a_cost": "cost",
                        "a_dur": "duration"}[part.data]
                raise self.error(part, f"a second {word} block in {name.value}: expected one")
            seen[part.data] = part
            if part.data == "a_pre":
                pre = self.cond_block(part.children[0], scope)
            elif part.data == "a_eff":
                effects = self.eff_block(part.children[0], scope)
            elif part.data == "a_cost" and part.children:
                cost = self.term(part.children[0], scope, _COST)
            elif part.data == "a_dur" and part.children:
                terms = [self.term(c, scope, _COST) for c in part.children]
                duration = terms[0] if len(terms) == 1 else (terms[0], terms[1])
        return Action(name.value, params, pre, effects, cost, duration, is_comm, self.pos(tree))

    def belief_management(self, trees: list[Tree]) -> tuple:
        entries: list[BmEntry] = []
        for tree in trees:
            for entry in tree.children:
                kind, *names = entry.children
                if any(e[0] == kind.value for e in entries):
                    raise self.error(kind, f"a second '{kind.value}' entry in beliefManagement")
                if len(names) != 1:
                    where = names[1] if names else entry
                    raise self.error(where, f"expected exactly one commAction name in "
                                            f"'{kind.value}', got {len(names)}")
                entries.append(BmEntry(kind.value, names[0].value, self.pos(names[0])))
        return tuple(entries)

    # ------------------------------------------------------------------ conditions

    def cond_block(self, tree: Tree, scope: _Scope) -> And:
        return And(tuple(self.cond(c, scope) for c in tree.children), self.pos(tree))

    def cond(self, tree: Tree, scope: _Scope):
        kind = tree.data
        pos = self.pos(tree)
        if kind in _COMPARE_OPS:
            left, right = (self.term(c, scope, _PLAIN) for c in tree.children)
            return Compare(_COMPARE_OPS[kind], left, right, pos)
        if kind in ("member", "not_member"):
            elem = self.term(tree.children[0], scope, _PLAIN)
            ref = self.attr_ref(tree.children[1], scope, "after 'in'")
            return Member(elem, ref, kind == "not_member", pos)
        if kind == "or_cond":
            return Or(tuple(self.cond_block(b, scope) for b in tree.children), pos)
        if kind == "not_cond":
            return Not(self.cond_block(tree.children[0], scope), pos)
        type_tok, var, filt, body = tree.children
        inner = scope.bind(var.value, type_tok.value)
        return Quant("forall" if kind == "forall_cond" else "exist", type_tok.value, var.value,
                     self.cond_block(filt, inner), self.cond_block(body, inner), pos)

    def attr_ref(self, tree: Tree, scope: _Scope, where: str) -> AttrRef:
        ref = self.term(tree, scope, _PLAIN)
        if not isinstance(ref, AttrRef):
            raise self.error(tree, f"expected an attribute (E.a or E(A).a) {where}")
        return ref

    # ------------------------------------------------------------------ effects

    def eff_block(self, tree: Tree, scope: _Scope) -> tuple:
        return tuple(self.eff(e, scope) for e in tree.children)

    def eff(self, tree: Tree, scope: _Scope):
        kind = tree.data
        pos = self.pos(tree)
        if kind in ("assign", "set_add", "set_remove"):
            op_word = {"assign": "'='", "set_add": "'<<='", "set_remove": "'=>>'"}[kind]
            target = self.attr_ref(tree.children[0], scope, f"on the left of {op_word}")
            value = self.term(tree.children[-1], scope, _PLAIN)
            cls = {"assign": Assign, "set_add": SetAdd, "set_remove": SetRemove}[kind]
            return cls(target, value, pos)
        if kind == "if_eff":
            cond, then, *otherwise = tree.children
            return IfEff(self.cond_block(cond, scope), self.eff_block(then, scope),
                         self.eff_block(otherwise[0], scope) if otherwise else (), pos)
        type_tok, var, filt, body = tree.children
        inner = scope.bind(var.value, type_tok.value)
        return ForallEff(type_tok.value, var.value, self.cond_block(filt, inner),
                         self.eff_block(body, inner), pos)

    # ------------------------------------------------------------------ terms

    def term(self, node: Union[Tree, Token], scope: _Scope, ctx: _Ctx) -> Term:
        if isinstance(node, Token):
            return self.atom(node, scope)
        kind = node.data
        pos = self.pos(node)
        if kind == "postfix":
            return self.postfix(node, scope, ctx)
        if kind == "paren":
            return self.term(node.children[0], scope, ctx)
        if kind == "size":
            return Size(self.attr_ref(node.children[0], scope, "in size(...)"), pos)
        if kind == "neg":
            inner = self.term(node.children[0], scope, ctx)
            if isinstance(inner, Lit) and _is_number(inner.value):
                return Lit(-inner.value, pos)
            if not ctx.arith:
                raise self.error(node, "arithmetic is allowed only in cost and duration "
                                       "expressions: expected a term")
            return BinOp("-", Lit(0, pos), inner, pos)
        if kind in _ARITH_OPS:
            if not ctx.arith:
                raise self.error(node, "arithmetic is allowed only in cost and duration "
                                       "expressions: expected a term")
            left, right = (self.term(c, scope, ctx) for c in node.children)
            return BinOp(_ARITH_OPS[kind], left, right, pos)
        raise self.error(node, f"expected a term, got {kind}")  # pragma: no cover (grammar)

    def atom(self, tok: Token, scope: _Scope) -> Term:
        pos = self.pos(tok)
        if tok.type == "NAME":
            return self.resolve(tok, scope)
        if tok.type == "MYSELF":
            return Myself(pos)
        if tok.type in ("UNKNOWN", "KNOWN"):
            return BeliefLit(UNKNOWN if tok.type == "UNKNOWN" else KNOWN, pos)
        if tok.type == "NUMBER":
            return Lit(self.number(tok), pos)
        if tok.type == "STRING":
            return Lit(StrVal(tok.value[1:-1]), pos)
        return Lit({"TRUE": True, "FALSE": False, "NULL": None}[tok.type], pos)

    def resolve(self, tok: Token, scope: _Scope) -> Term:
        """A name: a variable in scope, else a declared object, else (patterns) a variable."""
        name = tok.value
        if name in scope.names:
            return Var(name, self.pos(tok))
        if name in self.objects:
            return ObjRef(name, self.pos(tok))
        if scope.pattern:
            return Var(name, self.pos(tok))
        raise self.error(tok, f"unknown name {name}: expected a variable in scope or a "
                              f"declared object")

    def postfix(self, tree: Tree, scope: _Scope, ctx: _Ctx) -> Term:
        """`base`, `base.a.b`, `E(A).a`, `E.a(A).b` (A's belief of the link after the
        parentheses), or `fn(args)` where calls are allowed."""
        primary, *suffixes = tree.children
        if not suffixes:
            return self.term(primary, scope, ctx)
        first_is_call = (isinstance(primary, Token) and primary.type == "NAME"
                         and suffixes[0].data == "parens")
        if first_is_call and len(suffixes) == 1:
            return self.call_or_error(primary, suffixes[0], scope, ctx)
        base = self.term(primary, scope, ctx)
        if isinstance(base, Lit):
            raise self.error(suffixes[0], "a literal has no attributes: expected an entity")
        agent: Optional[Term] = None
        agent_node: Optional[Tree] = None
        for suffix in suffixes:
            if suffix.data == "parens":
                if agent_node is not None:
                    raise self.error(suffix, "expected '.' and an attribute after E(A)")
                agent_node = suffix
                agent = self.belief_agent(suffix, scope)
                continue
            attr_tok = suffix.children[0]
            base = AttrRef(base, self.attr_name(attr_tok, scope), agent, self.pos(tree))
            agent = agent_node = None
        if agent_node is not None:
            raise self.error(agent_node, "expected '.' and an attribute after E(A)")
        return base

    def call_or_error(self, name: Token, parens: Tree, scope: _Scope, ctx: _Ctx) -> Term:
        if not ctx.calls:
            if name.value in scope.names or name.value in self.objects:
                raise self.error(parens, f"expected '.' and an attribute after {name.value}(...)")
            raise self.error(name, f"function calls ({name.value}(...)) are allowed only in "
                                   f"cost, duration and order expressions")
        args = self.args(parens.children[0], scope, ctx) if parens.children else ()
        return Call(name.value, args, self.pos(name))

    def belief_agent(self, parens: Tree, scope: _Scope) -> Term:
        args = parens.children[0].children if parens.children else []
        if len(args) != 1:
            raise self.error(parens, f"expected one agent in E(A), got {len(args)}")
        return self.term(args[0], scope, _PLAIN)

    def attr_name(self, tok: Token, scope: _Scope) -> Union[str, Var]:
        """An attribute; a parameter of type Attribute (`E(X).T` in a commAction) is a Var."""
        if scope.names.get(tok.value, "") == ATTRIBUTE:
            return Var(tok.value, self.pos(tok))
        return tok.value

    # ------------------------------------------------------------------ social rules

    def socialrules(self, tree: Tree) -> tuple:
        return tuple(self.rule(r) for r in tree.children)

    def rule(self, tree: Tree):
        pos = self.pos(tree)
        if tree.data == "undesirable_state":
            name, cond, tail = tree.children
            penalty, priority = self.rule_tail(tail)
            return UndesirableState(name.value, self.cond_block(cond, _Scope()), penalty,
                                    priority, pos)
        if tree.data == "undesirable_sequence":
            name, *steps, tail = tree.children
            penalty, priority = self.rule_tail(tail)
            scope = _Scope(pattern=True)
            pattern = tuple(PatternStep(s.children[0].value,
                                        self.args(s.children[1], scope, _PLAIN)
                                        if len(s.children) > 1 else (), self.pos(s))
                            for s in steps)
            return UndesirableSequence(name.value, pattern, penalty, priority, pos)
        return self.weighted_rule(tree)

    def rule_tail(self, tree: Tree) -> tuple[Fraction, int]:
        penalty = Fraction(tree.children[0].children[0].value)
        priority = 1
        if len(tree.children) > 1:
            priority = self.integer(tree.children[1].children[0], "priority")
        return penalty, priority

    def weighted_rule(self, tree: Tree):
        kind_tok, *rest = tree.children
        kind = kind_tok.value
        name = kind
        if rest and isinstance(rest[0], Token):
            name = rest.pop(0).value
        agents: Optional[tuple[str, ...]] = None
        weight = Fraction(1)
        priority: Optional[int] = None
        for item in rest:
            if item.data == "agents":
                if agents is not None:
                    raise self.error(item, f"a second 'agents' line in {kind}")
                agents = tuple(self.agent_name(t) for t in item.children)
            elif item.data == "weight":
                weight = Fraction(item.children[0].children[0].value)
            else:
                if priority is not None:
                    raise self.error(item, f"priority is given twice in {kind}")
                priority = self.integer(item.children[0], "priority")
        priority = 1 if priority is None else priority
        pos = self.pos(tree)
        if kind == "intricateLinks":
            if agents is not None:
                raise self.error(tree, "intricateLinks counts every agent: expected no 'agents'")
            return IntricateLinks(weight, priority, name, pos)
        if agents is None:
            raise self.error(tree, f"expected 'agents A, B;' in {kind}")
        cls = EffortBalancing if kind == "effortBalancing" else WastedTime
        return cls(agents, weight, priority, name, pos)

    # ------------------------------------------------------------------ problem

    def problem(self, tree: Tree) -> Problem:
        tasks: tuple[Subtask, ...] = ()
        world: tuple[InitialValue, ...] = ()
        seen: set[str] = set()
        for part in tree.children:
            if part.data in seen:
                raise self.error(part, f"a second {part.data} block in problem: expected one")
            seen.add(part.data)
            if part.data == "tasks":
                tasks = tuple(self.subtask(s, _Scope()) for s in part.children)
            else:
                world = tuple(self.init_stmt(s, world=True) for s in part.children)
        return Problem(tasks, world, None, self.pos(tree))


def _is_number(v) -> bool:
    return isinstance(v, (int, Fraction)) and not isinstance(v, bool)
