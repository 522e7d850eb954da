"""The costs module (`--costs`) of the random domains of tests/strategies.py.

Deterministic functions of their arguments (entity names, strings, numbers), so that both
planners and the validator get the same values through translator.costs. They return floats
with at most 3 decimals, integers and (lo, hi) pairs, and ties (for order functions), on
purpose: those are the cases the front end has to convert exactly.
"""


def _h(args) -> int:
    """A small stable hash of the arguments (not Python's salted hash)."""
    return sum((i + 1) * sum(ord(c) for c in str(a)) for i, a in enumerate(args))


def cost_fn(*args):
    """A decimal cost in {0, 0.5, 1.25, 2, 3.125}."""
    return (0, 0.5, 1.25, 2, 3.125)[_h(args) % 5]


def int_cost(*args):
    return _h(args) % 4


def dur_fn(*args):
    """A duration interval (lo, hi)."""
    lo = _h(args) % 3
    return (lo, lo + (_h(args) // 3) % 3)


def order_fn(*args):
    """An order key with ties (only three distinct values)."""
    return _h(args) % 3
