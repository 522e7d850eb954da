"""HATP text -> the typed model (translator/model.py): the entry points and the syntax.

`parse_hatp(text, filename)` parses a whole scenario; `parse_task_call(text, filename, domain)`
parses the one task call of `--task`; `parse_initial_statements(text, filename, domain)` the
initial statements of a planning service request. The grammar is
translator/frontend/grammar.lark (lark, LALR). This module runs lark, turns its exceptions into
positioned HatpErrors in the user's words (the expected tokens), and refuses text nested more
than MAX_NESTING levels before anything recurses over it; the parse tree becomes the model in
translator/frontend/hatp_builder.py. Everything that can be checked on the model is left to
translator/frontend/checks.py, which also serves the HDDL front end.
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterable

from ..errors import HatpError
from .hatp_builder import Builder
from .parse_cache import lark_parser
from .lark_import import (PatternStr, Token, Tree, UnexpectedCharacters,
                          UnexpectedInput, UnexpectedToken)
from ..model import Domain, InitialValue, Pos, Subtask

_GRAMMAR = Path(__file__).with_name("grammar.lark")
# the compiled parser is kept in the user's private cache directory (parse_cache.lark_parser)
_LARK = lark_parser(_GRAMMAR.read_text(), parser="lalr", lexer="contextual", propagate_positions=True,
                    start=["start", "task_call"], maybe_placeholders=False)

# Human words for the grammar's named terminals (anonymous string terminals print as 'text').
_TERMINAL_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "STRING": "a string",
    "ADD_OP": "'<<='",
    "BM_KIND": "'information', 'contradiction' or 'question'",
    "RULE_KIND": "'effortBalancing', 'wastedTime' or 'intricateLinks'",
    "$END": "the end of the file",
}


# --------------------------------------------------------------------------- public interface

def parse_hatp(text: str, filename: str) -> Domain:
    """Parse a HATP scenario (factdatabase, HTN, optional socialrules, problem, beliefManagement)."""
    tree = _parse(text, filename, "start")
    check_nesting(tree, filename)
    try:
        return Builder(filename, text).domain(tree)
    except RecursionError:
        raise HatpError(Pos(filename, 1, 1), "the file is nested too deeply: expected fewer "
                                             "nested parentheses or blocks") from None


def parse_task_call(text: str, filename: str, domain: Domain) -> Subtask:
    """Parse `Name(args)` (the `--task` option) against the objects of `domain`."""
    tree = _parse(text, filename, "task_call")
    check_nesting(tree, filename)
    builder = Builder(filename, text)
    builder.load_names(domain)
    name, args = builder.task_call(tree)
    return Subtask(1, name.value, args, (), builder.pos(tree))


# --------------------------------------------------------------------------- nesting

# The deepest a condition, effect or expression may nest (docs/language.md, "Limits"). The
# builder, the checks, both planners and the validator walk these structures recursively;
# refusing deeper text here, once, keeps every later walk within Python's recursion limit.
# Real domains nest a few levels; the whole pipeline is tested at this depth
# (tests/cli/test_no_traceback.py).
MAX_NESTING = 64

# tree nodes that are one level of nesting each: condition and effect blocks, parentheses,
# operators; a `postfix` counts one level per suffix (`.attribute` or a call's arguments)
_NESTING_NODES = frozenset({"cond_block", "eff_block", "paren", "size", "add", "sub", "mul",
                            "div", "neg"})


def check_nesting(tree: Tree, filename: str) -> None:
    """HatpError at the first construct nested more than MAX_NESTING levels deep. Iterative,
    so that any depth lark's (iterative) parser accepts is measured without recursion."""
    stack: list[tuple[Tree, int]] = [(tree, 0)]
    while stack:
        node, level = stack.pop()
        if node.data in _NESTING_NODES:
            level += 1
        elif node.data == "postfix":   # `E.a.b(x)`: each suffix wraps what comes before it
            level += sum(1 for c in node.children if isinstance(c, Tree) and c.data in ("dot", "parens"))
        if level > MAX_NESTING:
            raise _nesting_error(node, filename)
        stack.extend((child, level) for child in reversed(node.children) if isinstance(child, Tree))


def _nesting_error(node: Tree, filename: str) -> HatpError:
    pos = Pos(filename, 1, 1) if node.meta.empty else Pos(filename, node.meta.line, node.meta.column)
    return HatpError(pos, f"nested more than {MAX_NESTING} levels deep (blocks, parentheses, "
                          f"operators and attribute steps): expected a flatter condition, "
                          f"effect or expression")


def parse_initial_statements(text: str, filename: str, domain: Domain) -> tuple[InitialValue, ...]:
    """Parse initial statements (`E.a = v;`, `E(A).a = v;`, `E.a <<= v;`, `E(A) = unknown;`,
    the factdatabase's step 4) against the objects and myself of `domain`; used by the
    planning service for a request's state. Positions are in `text`. The grammar has no start
    symbol for statements alone, so the text is parsed as the body of a factdatabase block
    that begins on the line before it; anything in it but an initial statement (a declaration,
    a block closed early) is an error at that place."""
    wrapped = "factdatabase {\n" + text + "\n}"
    lines = text.split("\n")

    def moved(pos: Pos) -> Pos:
        line = pos.line - 1
        if line < 1:
            return Pos(filename, 1, 1)
        if line > len(lines):           # the closing brace added here: the end of the text
            return _end_pos(text, filename)
        return Pos(filename, line, pos.col)

    def error_at(err: HatpError) -> HatpError:
        message = err.message.replace("end of the file", "end of the statements")
        if message.startswith("unexpected '}'") and err.pos.line - 1 > len(lines):
            message = "unexpected end of the statements" + message[len("unexpected '}'"):]
        return HatpError(moved(err.pos), message)

    # a brace outside strings and comments would close the block: no statement has one
    import re
    for m in re.finditer(r'"[^"\n]*"|//[^\n]*|/\*.*?\*/|[{}]', text, re.S):
        if m.group() in "{}":
            line = text.count("\n", 0, m.start()) + 1
            col = m.start() - (text.rfind("\n", 0, m.start()) + 1) + 1
            raise HatpError(Pos(filename, line, col), f"unexpected '{m.group()}': expected "
                                                      "initial statements only")
    try:
        tree = _parse(wrapped, filename, "start")
    except HatpError as err:
        raise error_at(err) from None
    blocks = list(tree.children)
    builder = Builder(filename, wrapped)
    builder.load_names(domain)
    if len(blocks) != 1 or blocks[0].data != "factdatabase":
        extra = blocks[1] if len(blocks) > 1 else blocks[0]
        raise HatpError(moved(builder.pos(extra)), "expected initial statements only")
    out = []
    for stmt in blocks[0].children:
        if stmt.data not in ("init_assign", "init_add"):
            raise HatpError(moved(builder.pos(stmt)), "expected an initial statement "
                                                      "(E.a = v;), not a declaration")
        try:
            iv = builder.init_stmt(stmt)
        except HatpError as err:
            raise error_at(err) from None
        out.append(InitialValue(iv.entity, iv.attr, iv.agent, iv.op, iv.value, moved(iv.pos)))
    return tuple(out)


# --------------------------------------------------------------------------- syntax errors

def _parse(text: str, filename: str, start: str) -> Tree:
    """Run lark; turn its exceptions into HatpError with a position and the expected tokens."""
    try:
        return _LARK.parse(text, start=start)
    except UnexpectedInput as err:
        raise _syntax_error(err, text, filename) from None


def _syntax_error(err: UnexpectedInput, text: str, filename: str) -> HatpError:
    expected = _expected_words(getattr(err, "expected", None) or getattr(err, "allowed", None) or ())
    tail = f", expected {expected}" if expected else ""
    if isinstance(err, UnexpectedToken) and err.token.type != "$END":
        pos = Pos(filename, err.token.line or 1, err.token.column or 1)
        start = getattr(err.token, "start_pos", None)
        if start is not None and text.startswith("/*", start):
            return HatpError(pos, "unterminated comment: expected '*/'")
        return HatpError(pos, f"unexpected {_describe_token(err.token)}{tail}")
    if isinstance(err, UnexpectedCharacters):
        pos = Pos(filename, err.line, err.column)
        char = text[err.pos_in_stream] if 0 <= err.pos_in_stream < len(text) else "?"
        if text.startswith("/*", err.pos_in_stream):
            return HatpError(pos, "unterminated comment: expected '*/'")
        if char == '"':
            return HatpError(pos, "unterminated string: expected '\"' before the end of the line")
        return HatpError(pos, f"unexpected character {char!r}{tail}")
    return HatpError(_end_pos(text, filename), f"unexpected end of the file{tail}")


def _describe_token(tok: Token) -> str:
    if tok.type == "NAME":
        return f"name '{tok.value}'"
    if tok.type == "NUMBER":
        return f"number {tok.value}"
    if tok.type == "STRING":
        return f"string {tok.value}"
    return f"'{tok.value}'"


def _expected_words(names: Iterable[str]) -> str:
    """'expected one of: ...' in the user's words, e.g. SEMICOLON -> ';'."""
    words = sorted({_terminal_word(n) for n in names})
    if not words:
        return ""
    if len(words) == 1:
        return words[0]
    return "one of " + ", ".join(words)


def _terminal_word(name: str) -> str:
    if name in _TERMINAL_WORDS:
        return _TERMINAL_WORDS[name]
    term = next((t for t in _LARK.terminals if t.name == name), None)
    if term is not None and isinstance(term.pattern, PatternStr):
        return f"'{term.pattern.value}'"
    return name.lower()


def _end_pos(text: str, filename: str) -> Pos:
    lines = text.split("\n")
    return Pos(filename, len(lines), len(lines[-1]) + 1)
