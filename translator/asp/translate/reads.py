"""What a condition or an effect may read: (entity, attribute) keys, an entity the translator
cannot name being ("*", its type or None) and an attribute it cannot name None. Shared by the
read ends (bounds), belief divergence, the static copies of communication actions and the
commutation of siblings; an over-approximation everywhere, which is sound for each of them."""

from __future__ import annotations

from ...model import AttrName, AttrRef, ForallEff, Myself, Quant, Var
from .domain_index import DomainIndex
from .static import StaticEvaluator


class Reads:
    def __init__(self, index: DomainIndex, static: StaticEvaluator):
        self.ix = index
        self.st = static
        self.me = index.me

    def read_key(self, x: AttrRef, env, typed: dict) -> tuple:
        """(entity, attribute) of one read: the entity's name, or ("*", its type or None)
        where the translator cannot name it; the attribute's name, or None."""
        e = self.me if isinstance(x.base, Myself) else self.st.term(x.base, env)
        if isinstance(e, str) and self.ix.object(e) is not None:
            ent = e
        elif isinstance(x.base, Var) and x.base.name in typed:
            ent = ("*", typed[x.base.name])
        elif isinstance(x.base, AttrRef) and isinstance(x.base.attr, str):
            kinds = {at.value_type for at in self.ix.d.attributes if at.name == x.base.attr}
            kind = kinds.pop() if len(kinds) == 1 else None
            ent = ("*", kind if kind is not None and self.ix.objects_of(kind) else None)
        else:
            ent = ("*", None)
        if isinstance(x.attr, str):
            an = x.attr
        else:
            v = env.get(x.attr.name)
            an = v.name if isinstance(v, AttrName) else None
        return ent, an

    def may_name(self, ent, name: str) -> bool:
        """Whether a read's entity (read_key: a name, or ("*", a type or None)) may be the
        object `name`."""
        if isinstance(ent, str):
            return ent == name
        return ent[1] is None or self.ix.object(name) in self.ix.objects_of(ent[1])

    def reads_of(self, x, env, typed: dict, out: set) -> None:
        """The (entity, attribute) pairs x may read (windows.read_ends); an effect's target counts as
        read too (an over-approximation is sound there). `typed`: quantified variables and
        their types."""
        if isinstance(x, AttrRef):
            out.add(self.read_key(x, env, typed))
            self.reads_of(x.base, env, typed, out)
            self.reads_of(x.agent, env, typed, out)
        elif isinstance(x, (Quant, ForallEff)):
            inner = {k: v for k, v in env.items() if k != x.var}
            kinds = dict(typed, **{x.var: x.type})
            self.reads_of(x.filter, inner, kinds, out)
            self.reads_of(x.body, inner, kinds, out)
        elif isinstance(x, (tuple, list)):
            for y in x:
                self.reads_of(y, env, typed, out)
        elif hasattr(x, "__dataclass_fields__"):
            for f in x.__dataclass_fields__:
                if f != "pos":
                    self.reads_of(getattr(x, f), env, typed, out)
