"""The reason of a communication action (docs/output.md, "reason"), recomputed from the
beliefs, and the difference between a reported reason and the recomputed one.

`expected_reason` gives the reason of the communication S15 step 2 inserts before an action:
the first participant and variable read whose belief differs from myself's.
`reason_difference` compares two reasons field by field (values by S5's equality, UNKNOWN and
KNOWN told apart) and says the first field that differs."""

from __future__ import annotations

from typing import Optional

from ..model import KNOWN, UNKNOWN, Action
from ..plan import Reason
from .actions import participants
from .evaluate import Reads
from .state import Model, State
from .values import same, show_call, show_value


def expected_reason(m: Model, st: State, action: Action, args: tuple, pre: Reads,
                    action_id: Optional[int]) -> Optional[Reason]:
    """The reason (docs/output.md, "reason") of the communication action S15 step 2 inserts
    before `action` in state `st`, recomputed from the beliefs: the first participant and
    variable read whose belief differs from myself's; None when they all agree."""
    if m.me is None or action.is_comm:
        return None
    for p in participants(action, args):
        if p == m.me or m.agent_key(p) is None:
            continue
        for e, a in sorted(pre.state, key=m.var_key):
            mine, theirs = st.get(None, e, a), st.get(p, e, a)
            if theirs is KNOWN:
                continue
            if theirs is UNKNOWN:
                whole = all(st.get(p, e, at.name) is UNKNOWN for at in m.attrs.get(e, ()))
                return Reason("information", action_id, action.name, tuple(args), p, e, a,
                              mine, UNKNOWN, whole)
            if not same(mine, theirs):
                return Reason("contradiction", action_id, action.name, tuple(args), p, e, a,
                              mine, theirs, False)
    return None


REASON_FIELDS = ("case", "action", "action_name", "action_parameters", "agent", "entity",
                  "attribute", "robot_value", "belief", "whole_entity")


def reason_difference(want: Reason, got: Optional[Reason], fields=REASON_FIELDS) -> Optional[str]:
    """None when `got` is `want` in the given fields, else the difference as text."""
    if got is None:
        return "no reason"
    for f in fields:
        w, g = getattr(want, f), getattr(got, f)
        if f == "action_parameters":
            ok = len(w) == len(g) and all(same(x, y) for x, y in zip(w, g))
        elif f in ("robot_value", "belief"):
            ok = same(w, g) and (w is UNKNOWN) == (g is UNKNOWN) and (w is KNOWN) == (g is KNOWN)
        else:
            ok = w == g
        if not ok:
            shown = (lambda v: show_call("", v)[1:-1]) if f == "action_parameters" else show_value
            return f"reason {f} is {shown(g)}, recomputed {shown(w)}"
    return None
