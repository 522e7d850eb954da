"""The model's lookups, memoised, and the grounding of arguments: a binding tree asks the
model for the same types, objects and actions once per candidate, and the model's lookups
scan its lists. Read-only after construction apart from the memo tables."""

from __future__ import annotations

from typing import Any

from ...errors import HatpError
from ...model import NOPOS, Domain, Lit, Myself, ObjRef, Subtask, Var


class DomainIndex:
    def __init__(self, domain: Domain, me: str):
        self.d = domain
        self.me = me
        self.set_attrs = {a.name for a in domain.attributes if a.is_set}
        self._objects_of: dict[str, tuple] = {}
        self._attributes_of: dict[str, tuple] = {}
        self._object: dict[str, Any] = {}
        self._actions: dict[str, Any] = {}
        for o in domain.objects:
            self._object.setdefault(o.name, o)

    def objects_of(self, type_name: str) -> tuple:
        r = self._objects_of.get(type_name)
        if r is None:
            r = self._objects_of[type_name] = self.d.objects_of(type_name)
        return r

    def object(self, name: str):
        return self._object.get(name)

    def action_of(self, name: str):
        """The action named `name`, or None (a method, or no such task)."""
        if name not in self._actions:
            self._actions[name] = self.d.action(name)
        return self._actions[name]

    def attributes_of(self, type_name: str) -> tuple:
        r = self._attributes_of.get(type_name)
        if r is None:
            r = self._attributes_of[type_name] = self.d.attributes_of(type_name)
        return r

    def ground_args(self, st: Subtask, env) -> tuple:
        """A subtask's arguments under the environment env (a name, variable or literal each)."""
        out = []
        for t in st.args:
            if isinstance(t, Var):
                if t.name not in env:
                    raise HatpError(t.pos, f"unbound variable {t.name}")
                out.append(env[t.name])
            elif isinstance(t, ObjRef):
                out.append(t.name)
            elif isinstance(t, Myself):
                out.append(self.me)
            elif isinstance(t, Lit):
                out.append(t.value)
            else:
                raise HatpError(getattr(t, "pos", NOPOS), "a subtask argument must be a name, variable or literal")
        return tuple(out)

    def term_value(self, t, env):
        """The name a parameter, name or myself stands for under env."""
        if isinstance(t, Var):
            return env[t.name]
        if isinstance(t, ObjRef):
            return t.name
        if isinstance(t, Myself):
            return self.me
        raise HatpError(getattr(t, "pos", NOPOS), "an agent of a belief write must be a name or a variable")
