"""Cost functions of scenarios/fetch_deliver.hatp (HATP's cost file, given with --costs).

Module-level functions called with numbers: a cost function returns a number, a duration
function a (lo, hi) pair. costFn doubles its argument, so that a planner that ignored the
module (or read the argument as the cost) would get a different total.
"""


def costFn(x):
    return 2 * x


def durationFn(lo, hi):
    return (lo, hi)
