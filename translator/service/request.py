"""The service's requests: their JSON read with the position of every value, checked against
the request models, and their statements turned into the language's own syntax.

Every error is a `RequestError`: an HTTP status and one positioned line,
`<request>:LINE:COL: error: MESSAGE`, where LINE and COL are in the request body as sent,
also for an error inside a statement's text (its character in the JSON string) or a JSON-form
statement (its opening brace, or the field at fault).
"""

from __future__ import annotations

import json
import re
from fractions import Fraction
from typing import Any, Literal, Optional, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError

REQUEST = "<request>"
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
HATP_STRING = re.compile(r'"[^"\n]*"\Z')


class RequestError(Exception):
    """A request the service refuses: the HTTP status and the positioned message."""

    def __init__(self, status: int, line: int, col: int, message: str, where: str = REQUEST):
        super().__init__(f"{where}:{line}:{col}: error: {message}")
        self.status = status

    @property
    def text(self) -> str:
        return str(self)


# --------------------------------------------------------------------------- the models
# They are the request's schema (the OpenAPI description at /openapi.json is made from them)
# and they check it; the checks' errors are positioned by `_Located` below.

class Statement(BaseModel):
    """The JSON form of one initial statement: `E(A).a = v;` is {"entity": "E", "agent":
    "A", "attribute": "a", "value": v}; "op": "<<=" adds to a set; without "attribute" the
    statement is `E(A) = unknown;`. A value is written as the plan's JSON writes values: an
    entity name bare, a string value with its double quotes inside the JSON string
    ("\\"robot\\""), "NULL", "unknown", "known", "myself", true / false, a number."""
    model_config = ConfigDict(extra="forbid")
    entity: str
    attribute: Optional[str] = None
    agent: Optional[str] = None
    op: Literal["=", "<<="] = "="
    value: Union[bool, int, float, str, None] = None


class Options(BaseModel):
    """The planner's options, as the command line's."""
    model_config = ConfigDict(extra="forbid")
    planner: Literal["asp", "procedural"] = "asp"
    first: bool = False
    time_limit: Optional[float] = Field(default=None, gt=0,
                                        description="seconds; at most the server's --max-time-limit")
    max_steps: int = Field(default=64, ge=1, le=10_000)
    max_depth: Optional[int] = Field(default=None, ge=1, le=10_000)
    no_rule: list[str] = Field(default_factory=list, description="social rules switched off")
    no_symmetry: bool = False


class PlanRequest(Options):
    """POST /plan."""
    domain: str = Field(description="a loaded domain's name (GET /domains)")
    task: Optional[str] = Field(default=None, description='the root task, as --task: "PutInto(BLACK_TAPE, PINK_TRASHBIN)"')
    initial: list[Union[str, Statement]] = Field(
        default_factory=list,
        description="initial statements applied after the domain's own, in the language's "
                    "syntax (a string may hold several) or in their JSON form")
    replace: bool = Field(default=False, description="drop the domain's initial statements "
                          "about dynamic attributes first: `initial` is the whole state")
    contingent: bool = Field(default=False, description="where the optimal result is a "
                             "question, plan every answer: the tree of `hatp solve --contingent`")
    max_questions: Optional[int] = Field(default=None, ge=1, le=10, description="with "
                                         "contingent: questions on the way from the root, at "
                                         "most (default 3)")


class AnswerRequest(BaseModel):
    """POST /answer: the answer to the question of an earlier response."""
    model_config = ConfigDict(extra="forbid")
    id: str = Field(description="the Plan-Id header of the response that asked")
    value: Union[bool, int, float, str, list[Union[bool, int, float, str]], None] = Field(
        default=None, description="the answer, a value as in a JSON statement (a list for a "
                                  "set); missing: the domain's world block, as `hatp run`")


# --------------------------------------------------------------------------- JSON with places

class _Located:
    """JSON values and the (line, col) of each, by its path of keys and indices."""

    def __init__(self, text: str):
        self.text = text
        self.places: dict[tuple, tuple[int, int]] = {}
        self.keys: dict[tuple, tuple[int, int]] = {}    # the key's place for object members
        self.numbers: dict[tuple, str] = {}             # a number's text, as written
        self.index: dict[tuple, int] = {}               # the index in the text of each value
        self._decoder = json.JSONDecoder(parse_float=str, parse_int=str, parse_constant=self._bad)

    @staticmethod
    def _bad(name: str):
        raise ValueError(f"{name} is not a JSON number")

    def place(self, index: int) -> tuple[int, int]:
        line = self.text.count("\n", 0, index) + 1
        return line, index - (self.text.rfind("\n", 0, index) + 1) + 1

    def parse(self) -> Any:
        try:
            json.loads(self.text, parse_constant=self._bad)
        except json.JSONDecodeError as err:
            raise RequestError(400, err.lineno, err.colno, f"not a JSON request: {err.msg}") from None
        except (ValueError, RecursionError) as err:
            raise RequestError(400, 1, 1, f"not a JSON request: {err}") from None
        try:
            value, end = self._value(self._skip(0), ())
        except RecursionError:
            raise RequestError(400, 1, 1, "not a JSON request: nested too deeply") from None
        return value

    def _skip(self, i: int) -> int:
        while i < len(self.text) and self.text[i] in " \t\r\n":
            i += 1
        return i

    def _value(self, i: int, path: tuple) -> tuple[Any, int]:
        self.places[path] = self.place(i)
        self.index[path] = i
        c = self.text[i]
        if c == "{":
            out: dict = {}
            i = self._skip(i + 1)
            if self.text[i] == "}":
                return out, i + 1
            while True:
                key_at = i
                key, i = self._decoder.raw_decode(self.text, i)
                i = self._skip(self._skip(i) + 1)          # past ':'
                self.keys[path + (key,)] = self.place(key_at)
                out[key], i = self._value(i, path + (key,))
                i = self._skip(i)
                if self.text[i] == "}":
                    return out, i + 1
                i = self._skip(i + 1)                      # past ','
        if c == "[":
            items: list = []
            i = self._skip(i + 1)
            if self.text[i] == "]":
                return items, i + 1
            while True:
                item, i = self._value(i, path + (len(items),))
                items.append(item)
                i = self._skip(i)
                if self.text[i] == "]":
                    return items, i + 1
                i = self._skip(i + 1)
        value, end = self._decoder.raw_decode(self.text, i)
        if isinstance(value, str) and c != '"':             # a number, kept as written
            self.numbers[path] = value
            if re.fullmatch(r"-?\d+", value):
                value = int(value)
            else:
                try:
                    value = float(Fraction(value))
                except OverflowError:
                    raise RequestError(422, *self.places[path], f"number {value} is too large") from None
        return value, end


def read(body: bytes, model: type[BaseModel]) -> tuple[BaseModel, _Located]:
    """The request checked against `model`; RequestError with the place of the first error."""
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError as err:
        raise RequestError(400, 1, 1, f"not a UTF-8 request body ({err.reason})") from None
    located = _Located(text)
    data = located.parse() if text.strip() else None
    if not isinstance(data, dict):
        line, col = located.places.get((), (1, 1))
        raise RequestError(422, line, col, "expected a JSON object")
    try:
        return model.model_validate(data), located
    except ValidationError as err:
        # of a union's errors (one per member it tried), the one that went deepest
        first = max(err.errors(), key=lambda e: len(e["loc"]))
        loc = tuple(first["loc"])
        # the place: the path without the union members' names pydantic puts into it
        path: tuple = ()
        for part in loc:
            if path + (part,) in located.places or path + (part,) in located.keys:
                path += (part,)
        kind = first["type"]
        if kind == "extra_forbidden":
            line, col = located.keys.get(path, located.places.get(path, (1, 1)))
            raise RequestError(422, line, col, f"unknown field {loc[-1]!r}") from None
        line, col = located.places.get(path, located.keys.get(path, (1, 1)))
        field = ".".join(str(p) for p in path) or "the request"
        if kind == "missing":
            line, col = located.places.get((), (1, 1))
            raise RequestError(422, line, col, f"missing field {loc[-1]!r}") from None
        raise RequestError(422, line, col, f"{field}: {first['msg'].lower()}") from None


# --------------------------------------------------------------------------- statements

def value_text(value: Any, number_text: Optional[str]) -> Optional[str]:
    """A JSON value as the language writes it, or None if it is none."""
    if value is True:
        return "true"
    if value is False:
        return "false"
    if value is None:
        return "NULL"
    if isinstance(value, (int, float)):
        return number_text if number_text is not None else str(value)
    if isinstance(value, str):
        if NAME.match(value) or HATP_STRING.match(value):
            return value
    return None


def _string_offsets(text: str, start: int) -> list[int]:
    """For the JSON string literal at `start` (its opening quote), the index in `text` of each
    character of its decoded value, and of its closing quote last."""
    out = []
    i = start + 1
    while text[i] != '"':
        out.append(i)
        if text[i] == "\\":
            i += 6 if text[i + 1] == "u" else 2
        else:
            i += 1
    out.append(i)
    return out


class Statements:
    """A request's statements as one text in the language's syntax, and the way back from a
    place in that text to the place in the body it comes from (a string's character, or a
    JSON-form statement's opening brace)."""

    def __init__(self, request: PlanRequest, located: _Located):
        self.located = located
        self.lines: list[str] = []
        self.origin: list[tuple[Optional[list[int]], tuple[int, int]]] = []
        for i, item in enumerate(request.initial):
            path = ("initial", i)
            if isinstance(item, str):
                offsets = _string_offsets(located.text, located.index[path])
                at = 0
                for piece in item.split("\n"):
                    self.lines.append(piece)
                    self.origin.append((offsets[at:at + len(piece) + 1], located.places[path]))
                    at += len(piece) + 1
                continue
            self.lines.append(self._json_form(item, path))
            self.origin.append((None, located.places[path]))
        self.text = "\n".join(self.lines)

    def _json_form(self, item: Statement, path: tuple) -> str:
        """Names and values are checked to be single tokens, so that no JSON field can bring
        in more than its own statement."""
        located = self.located
        for field in ("entity", "attribute", "agent"):
            name = getattr(item, field)
            if name is not None and not NAME.match(name):
                line, col = located.places.get(path + (field,), located.places[path])
                raise RequestError(422, line, col, f"{field} {name!r} is not a name")
        where = located.places.get(path + ("value",), located.places[path])
        text = value_text(item.value, located.numbers.get(path + ("value",)))
        if text is None:
            raise RequestError(422, *where, f"{item.value!r} is not a value: expected an entity "
                                            "name, NULL, unknown, known, myself, true, false, a "
                                            'number or a string written "\\"text\\""')
        target = item.entity + (f"({item.agent})" if item.agent else "")
        target += f".{item.attribute}" if item.attribute else ""
        return f"{target} {item.op} {text};"

    def place(self, line: int, col: int) -> tuple[int, int]:
        """The body's (line, col) of the statements' text at (line, col)."""
        if not self.origin:
            return self.located.places.get(("initial",), (1, 1))
        line = min(max(line, 1), len(self.origin))
        offsets, fallback = self.origin[line - 1]
        if offsets is None:
            return fallback
        return self.located.place(offsets[min(max(col, 1), len(offsets)) - 1])


def answer_value(value: Any) -> Optional[str]:
    """An answer's value in the language's syntax (a set: its elements' texts, joined by a
    comma), or None if a value is no value."""
    if isinstance(value, list):
        texts = [value_text(v, None) for v in value]
        return None if None in texts else ",".join(texts)
    return value_text(value, None)
