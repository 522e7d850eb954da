"""The --vary file of `hatp sweep`: which beliefs vary, their alternatives, their answers.

    BLACK_TAPE(HERAKLES).isIn = unknown | BLUE_TRASHBIN | known;
    GREY_TAPE(HERAKLES).isBehind = unknown;
    GREY_TAPE(HERAKLES).isReachableBy = {JIDO, HERAKLES} | unknown;
    PINK_TRASHBIN(HERAKLES).canReach <<= JIDO | HERAKLES;
    world { BLACK_TAPE.isIn = BLUE_TRASHBIN; }

Each statement is an initial statement of the scenario's factdatabase (docs/language.md,
section 3) whose value is a list of alternatives separated by `|`. Each entry is either off
(the scenario as written) or one of its alternatives, so an entry of n alternatives has n + 1
choices, and a sweep of entries e1..ek has the product of their choices as configurations;
"divergences on" counts the entries that are not off. An alternative is the statement with
that value, added after the scenario's initial statements (S2: they apply in order); `{V1,
V2}` on a set attribute is the agent believing exactly that set (`E(A).a = unknown;` and a
`<<=` for each value, as a scenario writes it). `known`
for an agent H (`E(H).a = known`) also makes myself's value unknown (`E(myself).a = unknown`
first), which is what makes H's knowledge a question.

Where an alternative makes myself's value of E.a unknown and the scenario's world block does
not give E.a, the configuration's world block gets the answer: the --vary file's own world
block's statements about E.a if it has any, else myself's value of E.a in the scenario (the
robot's belief was the truth). A world statement about a variable the scenario's world block
gives already is an error.

Errors are positioned in the --vary file like a scenario's (`FILE:LINE:COL: error: ...`):
syntax, unknown names and types (translator/frontend/checks.py runs on every alternative alone, so each
of its errors points at the alternative's statement), an alternative twice in one entry, and
two entries that vary the same belief (one agent's value of one variable; they would override
each other, and the ground program's externals assume they do not).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Union

from ..frontend.checks import check_domain
from ..errors import HatpError
from ..frontend.lark_import import PatternStr, Token, Tree, UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from ..model import KNOWN, UNKNOWN, Domain, InitialValue, Pos
from ..frontend.parse_cache import lark_parser
from ..frontend.hatp_builder import Builder

_GRAMMAR = Path(__file__).with_name("vary.lark")
_LARK = None

_WORDS = {"NAME": "a name", "NUMBER": "a number", "STRING": "a string", "ADD_OP": "'<<='",
          "$END": "the end of the file"}


@dataclass(frozen=True)
class Alternative:
    """One value of an entry: the initial statements it adds, and the world statements that
    answer the question it may raise."""
    label: str                              # the value as written: unknown, BLUE_TRASHBIN, known
    initial: tuple[InitialValue, ...]
    world: tuple[InitialValue, ...]
    pos: Pos


@dataclass(frozen=True)
class Entry:
    """One varied belief: the statement's target (`BLACK_TAPE(HERAKLES).isIn`), its operator
    and its alternatives."""
    target: str
    op: str
    alternatives: tuple[Alternative, ...]
    pos: Pos

    def statement(self, choice: int) -> str:
        """The statement of choice `choice` (1-based; 0 is off: the empty string)."""
        if choice == 0:
            return ""
        return f"{self.target} {self.op} {self.alternatives[choice - 1].label}"


@dataclass(frozen=True)
class VarySpec:
    """The entries of a --vary file. Configuration i is the mixed-radix number i over the
    entries, the first entry its lowest digit (with two choices each, bit j of i is entry j)."""
    source: str
    entries: tuple[Entry, ...]

    @property
    def radices(self) -> tuple[int, ...]:
        return tuple(len(e.alternatives) + 1 for e in self.entries)

    @property
    def total(self) -> int:
        return math.prod(self.radices)

    def choices(self, index: int) -> tuple[int, ...]:
        """Each entry's choice in configuration `index`: 0 off, j the j-th alternative."""
        if not 0 <= index < self.total:
            raise IndexError(index)
        out = []
        for r in self.radices:
            index, c = divmod(index, r)
            out.append(c)
        return tuple(out)

    def index(self, choices: tuple[int, ...]) -> int:
        i = 0
        for c, r in zip(reversed(choices), reversed(self.radices)):
            i = i * r + c
        return i

    def configuration(self, base: Domain, choices: tuple[int, ...]) -> Domain:
        """The scenario with the chosen alternatives' statements after its own."""
        init, world = list(base.initial), list(base.problem.world if base.problem else ())
        for entry, c in zip(self.entries, choices):
            if c:
                alt = entry.alternatives[c - 1]
                init += alt.initial
                world += alt.world
        problem = dataclasses.replace(base.problem, world=tuple(world)) if base.problem else None
        return dataclasses.replace(base, initial=tuple(init), problem=problem)


# --------------------------------------------------------------------------- parsing

def _parser():
    global _LARK
    if _LARK is None:
        _LARK = lark_parser(_GRAMMAR.read_text(), parser="lalr", lexer="contextual",
                            propagate_positions=True, maybe_placeholders=False)
    return _LARK


def parse_vary(text: str, filename: str, base: Domain) -> VarySpec:
    """The --vary file `text` against the parsed, checked scenario `base`; HatpError (at a
    position of `filename`) for anything wrong in it."""
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as err:
        raise _syntax_error(err, text, filename) from None
    if base.myself is None:
        raise HatpError(Pos(filename, 1, 1), "the scenario declares no myself, so no agent has "
                                             "beliefs of its own to vary (expected 'X = myself;')")
    b = Builder(filename, text)
    b.load_names(base)
    stmts = [c for c in tree.children if c.data != "world"]
    worlds = [c for c in tree.children if c.data == "world"]
    if not stmts:
        raise HatpError(Pos(filename, 1, 1), "no varied belief: expected a statement such as "
                                             "'E(AGENT).attr = unknown | VALUE;'")
    answers: dict[tuple[str, str], list[InitialValue]] = {}
    scenario_world = {(iv.entity, iv.attr): iv for iv in (base.problem.world if base.problem else ())}
    for w in worlds:
        for s in w.children:
            iv = b.init_stmt(s, world=True)
            if (iv.entity, iv.attr) in scenario_world:
                first = scenario_world[(iv.entity, iv.attr)].pos
                raise HatpError(iv.pos, f"the scenario's world block gives {iv.entity}.{iv.attr} "
                                        f"already (at {first}): expected an answer only for a "
                                        f"variable it does not give")
            answers.setdefault((iv.entity, iv.attr), []).append(iv)
    entries = []
    touched: dict[tuple[str, str, str], Entry] = {}
    for s in stmts:
        entry = _entry(b, text, s, base, answers, scenario_world)
        keys = set()
        for alt in entry.alternatives:
            keys |= _touched(base, alt.initial)
        for k in sorted(keys):
            if k in touched:
                other = touched[k]
                raise HatpError(entry.pos, f"{k[1]}({k[0]}).{k[2]} is varied twice: by this "
                                           f"entry and by {other.target} at {other.pos} (expected "
                                           f"one entry per belief)")
        for k in keys:
            touched[k] = entry
        entries.append(entry)
    spec = VarySpec(filename, tuple(entries))
    # every alternative alone passes the scenario's checks; their errors point at it
    for i, entry in enumerate(spec.entries):
        for j in range(len(entry.alternatives)):
            choices = tuple(j + 1 if n == i else 0 for n in range(len(spec.entries)))
            check_domain(spec.configuration(base, choices))
    return spec


def _entry(b: Builder, text: str, tree: Tree, base: Domain, answers, scenario_world) -> Entry:
    target, *rest = tree.children
    alts_tree = rest[-1]
    op = "=" if tree.data == "vary_assign" else "<<="
    me = base.myself
    alternatives = []
    seen: dict[str, Pos] = {}
    for node in alts_tree.children:
        pos = b.pos(node)
        label = _source(text, node)
        if label in seen:
            raise HatpError(pos, f"{label} is an alternative of this entry twice (first at "
                                 f"{seen[label]})")
        seen[label] = pos
        if isinstance(node, Tree) and node.data == "set_value":
            # {V1, V2}: the agent believes exactly this set (unknown, then each value added)
            if op != "=":
                raise HatpError(pos, "a set of values is an alternative of '=': expected one "
                                     "value after '<<='")
            adds = [dataclasses.replace(b.init_stmt(Tree("init_add", [target, v], tree.meta)), pos=pos)
                    for v in node.children]
            first = adds[0]
            if first.attr is None:
                raise HatpError(pos, f"expected 'unknown' in {first.entity}({first.agent}) = "
                                     f"unknown (a whole entity can only be unknown)")
            obj = base.object(first.entity)
            attr = base.attribute(obj.type, first.attr) if obj is not None else None
            if attr is not None and not attr.is_set:
                raise HatpError(pos, f"{first.entity}.{first.attr} is not a set: expected one "
                                     f"value, not {{...}}")
            initial = [InitialValue(first.entity, first.attr, first.agent, "=", UNKNOWN, pos)] + adds
        else:
            # one statement per alternative, built by the scenario parser's own code
            stmt = Tree("init_assign" if op == "=" else "init_add", [target, node], tree.meta)
            initial = [dataclasses.replace(b.init_stmt(stmt), pos=pos)]
        iv = initial[-1]
        if iv.value is KNOWN and iv.agent not in (None, me) and iv.attr is not None \
                and _value_of(base.initial, base, me, iv.entity, iv.attr) is not UNKNOWN:
            # another agent knows what myself does not: myself's value becomes unknown first
            initial.insert(0, InitialValue(iv.entity, iv.attr, me, "=", UNKNOWN, pos))
        world = []
        for (h, e, a) in sorted(_touched(base, initial)):
            if h != me or (e, a) in scenario_world:
                continue
            before = _value_of(base.initial, base, me, e, a)
            after = _value_of(base.initial + tuple(initial), base, me, e, a)
            if after is UNKNOWN and before is not UNKNOWN:
                world += answers.get((e, a)) or _as_world(e, a, before, pos)
        alternatives.append(Alternative(label, tuple(initial), tuple(world), pos))
    return Entry(_source(text, target), op, tuple(alternatives), b.pos(tree))


def _source(text: str, node: Union[Tree, Token]) -> str:
    if isinstance(node, Token):
        return node.value
    return " ".join(text[node.meta.start_pos:node.meta.end_pos].split())


def _touched(base: Domain, initial) -> set[tuple[str, str, str]]:
    """(holder, entity, attribute) of every belief the statements set."""
    holders = base.agents
    obj = {o.name: o for o in base.objects}
    out = set()
    for iv in initial:
        if iv.entity not in obj:
            continue
        attrs = [a.name for a in base.attributes_of(obj[iv.entity].type)] if iv.attr is None else [iv.attr]
        for h in (holders if iv.agent is None else (iv.agent,)):
            for a in attrs:
                out.add((h, iv.entity, a))
    return out


def _value_of(initial, base: Domain, holder: str, entity: str, attr: str):
    """`holder`'s initial value of entity.attr after the statements (S2, in order)."""
    obj = {o.name: o for o in base.objects}
    a = base.attribute(obj[entity].type, attr) if entity in obj else None
    is_set = a is not None and a.is_set
    v = frozenset() if is_set else None
    for iv in initial:
        if iv.entity != entity or (iv.agent is not None and iv.agent != holder):
            continue
        if iv.attr is None:
            v = UNKNOWN
        elif iv.attr != attr:
            continue
        elif iv.op == "<<=":
            v = (v if isinstance(v, frozenset) else frozenset()) | {iv.value}
        else:
            v = frozenset() if is_set and iv.value is None else iv.value
    return v


def _as_world(entity: str, attr: str, value, pos: Pos) -> list[InitialValue]:
    """World statements that give entity.attr the value `value`."""
    if value is KNOWN:
        return []
    if isinstance(value, frozenset):
        if not value:
            return [InitialValue(entity, attr, None, "=", frozenset(), pos)]
        return [InitialValue(entity, attr, None, "<<=", x, pos) for x in sorted(value, key=str)]
    return [InitialValue(entity, attr, None, "=", value, pos)]


def _syntax_error(err: UnexpectedInput, text: str, filename: str) -> HatpError:
    """lark's exception as a positioned error, in the scenario parser's words."""
    names = getattr(err, "expected", None) or getattr(err, "allowed", None) or ()
    words = sorted({_word(n) for n in names})
    tail = "" if not words else f", expected {words[0]}" if len(words) == 1 else \
        ", expected one of " + ", ".join(words)
    if isinstance(err, UnexpectedToken) and err.token.type != "$END":
        tok = err.token
        what = {"NAME": f"name '{tok.value}'", "NUMBER": f"number {tok.value}",
                "STRING": f"string {tok.value}"}.get(tok.type, f"'{tok.value}'")
        return HatpError(Pos(filename, tok.line or 1, tok.column or 1), f"unexpected {what}{tail}")
    if isinstance(err, UnexpectedCharacters):
        char = text[err.pos_in_stream] if 0 <= err.pos_in_stream < len(text) else "?"
        if text.startswith("/*", err.pos_in_stream):
            return HatpError(Pos(filename, err.line, err.column), "unterminated comment: expected '*/'")
        return HatpError(Pos(filename, err.line, err.column), f"unexpected character {char!r}{tail}")
    lines = text.split("\n")
    return HatpError(Pos(filename, len(lines), len(lines[-1]) + 1), f"unexpected end of the file{tail}")


def _word(name: str) -> str:
    if name in _WORDS:
        return _WORDS[name]
    term = next((t for t in _parser().terminals if t.name == name), None)
    if term is not None and isinstance(term.pattern, PatternStr):
        return f"'{term.pattern.value}'"
    return name.lower()


def read_vary_text(path: str) -> str:
    """The text of the --vary file at `path`, read as a scenario is (frontend.read_source: a
    regular file within the input size bound, UTF-8); one that cannot be read is an error
    at its line 1."""
    from ..frontend.load import read_source
    try:
        return read_source(path)
    except HatpError as err:
        raise HatpError(err.pos, f"cannot read the --vary file: {err.message}") from None
