"""The per-process shortcuts of issue 6 change nothing that can be seen.

- translator/parser.py's lexer (one shared regular expression instead of one per parser
  state) gives lark's own tokens and errors, on every HATP file of the repository and on
  mutations of them;
- `cli.py solve` imports none of the modules it does not need.
"""

from __future__ import annotations

import copy
import dataclasses
import pickle
import random
import subprocess
import sys
from pathlib import Path

import pytest
from lark import Lark
from lark.exceptions import UnexpectedInput

from translator import parser

ROOT = Path(__file__).resolve().parent.parent
FILES = sorted(p for p in ROOT.glob("**/*.hatp") if ".git" not in p.parts)


@pytest.fixture(scope="module")
def lark_own():
    """The same grammar and options, with lark's contextual lexer."""
    return Lark(parser._GRAMMAR.read_text(), parser="lalr", lexer="contextual",
                propagate_positions=True, start=["start", "task_call"],
                maybe_placeholders=False, cache=True)


def _outcome(lark: Lark, text: str, start: str = "start"):
    try:
        tree = lark.parse(text, start=start)
    except UnexpectedInput as err:
        tok = getattr(err, "token", None)
        return ("error", type(err).__name__, err.line, err.column,
                sorted(getattr(err, "expected", None) or getattr(err, "allowed", None) or ()),
                tok and (tok.type, str(tok), tok.line, tok.column))
    tokens = [(t.type, str(t), t.line, t.column, t.end_line, t.end_column)
              for t in tree.scan_values(lambda v: True)]
    return ("tree", str(tree), tokens)


def _mutations(text: str, rng: random.Random, n: int):
    alphabet = list("{}();,.=<>!-+*/:\"\n ") + ["define", "myself", "NULL", "world", "x"]
    for _ in range(n):
        i = rng.randrange(len(text) + 1)
        j = min(len(text), i + rng.randrange(4))
        yield text[:i] + rng.choice(["", rng.choice(alphabet)]) + text[j:]


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_lexer_gives_lark_tokens_and_errors(path, lark_own):
    text = path.read_text(encoding="utf-8-sig")
    assert _outcome(parser._LARK, text) == _outcome(lark_own, text)
    rng = random.Random(path.name)
    for mutated in _mutations(text, rng, 40):
        assert _outcome(parser._LARK, mutated) == _outcome(lark_own, mutated), mutated


@pytest.mark.parametrize("call", ["Bring(TAPE, HUMAN)", "Go()", "Bring(TAPE,", "define(x)",
                                  "1: X()", "Bring(\"a\", 2.5, NULL)"])
def test_lexer_task_call(call, lark_own):
    assert _outcome(parser._LARK, call, "task_call") == _outcome(lark_own, call, "task_call")


def test_solve_imports_only_what_it_needs():
    code = ("import runpy, sys\n"
            "sys.argv = ['cli.py', 'solve', 'scenarios/clean_table_6_1.hatp']\n"
            "try:\n"
            "    runpy.run_path('cli.py', run_name='__main__')\n"
            "except SystemExit:\n"
            "    pass\n"
            "print(' '.join(sorted(m for m in sys.modules)), file=sys.stderr)\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True)
    loaded = set(out.stderr.split())
    for unneeded in ("translator.validate", "translator.render", "translator.procedural",
                     "translator.hddl", "translator.printer", "translator.summary",
                     "translator.compare", "translator.driver", "hypothesis"):
        assert unneeded not in loaded, unneeded


def _model_classes():
    from translator import model
    return [c for c in vars(model).values()
            if isinstance(c, type) and c.__module__ == model.__name__
            and dataclasses.is_dataclass(c)]


def _twin(cls):
    """The same class made by dataclasses itself."""
    specs = [(f.name, f.type, dataclasses.field(default=f.default, compare=f.compare,
                                                 repr=f.repr, hash=f.hash))
             if f.default is not dataclasses.MISSING else (f.name, f.type)
             for f in dataclasses.fields(cls)]
    twin = dataclasses.make_dataclass(cls.__name__, specs, frozen=True,
                                      namespace={k: v for k, v in vars(cls).items()
                                                 if k in ("__str__", "__repr__")})
    twin.__qualname__ = cls.__qualname__
    return twin


@pytest.mark.parametrize("cls", _model_classes(), ids=lambda c: c.__name__)
def test_model_classes_behave_as_frozen_dataclasses(cls):
    from translator.model import Pos
    twin = _twin(cls)
    fs = dataclasses.fields(cls)
    assert [(f.name, f.type, f.default, f.compare) for f in fs] == \
        [(f.name, f.type, f.default, f.compare) for f in dataclasses.fields(twin)]
    assert cls.__match_args__ == twin.__match_args__
    required = [f for f in fs if f.default is dataclasses.MISSING]
    for k, values in enumerate([("a", 1), ("b", 2), ("a", 1)]):
        args = [values[i % 2] for i in range(len(required))]
        for kw in ({}, {"pos": Pos("f", k, 1)} if any(f.name == "pos" for f in fs) else {}):
            mine, theirs = cls(*args, **kw), twin(*args, **kw)
            assert repr(mine) == repr(theirs)
            assert hash(mine) == hash(theirs)
            assert vars(mine) == vars(theirs) and list(vars(mine)) == list(vars(theirs))
            assert dataclasses.astuple(mine) == dataclasses.astuple(theirs)
            by_name = cls(**{f.name: getattr(mine, f.name) for f in fs})
            assert by_name == mine and hash(by_name) == hash(mine)
            assert dataclasses.replace(mine) == mine
            assert pickle.loads(pickle.dumps(mine)) == mine and copy.deepcopy(mine) == mine
            assert (mine == cls(*args)) == (theirs == twin(*args))
            assert mine != theirs and (mine == 1) is False
            for name in [f.name for f in fs] + ["other"]:
                with pytest.raises(dataclasses.FrozenInstanceError):
                    setattr(mine, name, 1)
                with pytest.raises(dataclasses.FrozenInstanceError):
                    delattr(mine, name)
    if required:
        with pytest.raises(TypeError):
            cls()
    with pytest.raises(TypeError):
        cls(*range(len(fs) + 1))
    with pytest.raises(TypeError):
        cls(*range(len(required)), no_such_field=1)
    if required:
        with pytest.raises(TypeError):
            cls(*range(len(required)), **{required[0].name: 1})
