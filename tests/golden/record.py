"""The behaviour the refactors of the translator must keep: for a fixed set of inputs, the
facts the ASP translator emits (as a sorted set of lines) and the JSON plan of each planner.

    python3 tests/golden/record.py            # compare with tests/golden/expected.json
    python3 tests/golden/record.py --write    # record a deliberate change of behaviour

The inputs are every scenario, the test cases of tests/cases, three IPC 2020 instances and a few
generated scenarios (bench/generate.py, fixed seeds). A plan is compared without its `stats`
(times vary). tests/regressions/test_behaviour_preserved.py runs the comparison; a change that alters any
fact or plan fails it until the new figures are recorded with --write, on purpose.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

EXPECTED = Path(__file__).resolve().parent / "expected.json"
IPC = ROOT / "tests" / "data" / "ipc2020-total-order"

# (name, files, costs module, planners)
BOTH = ("asp", "procedural")


def inputs() -> list[tuple[str, list[str], object, tuple[str, ...]]]:
    out = []
    for path in sorted((ROOT / "scenarios").glob("*.hatp")):
        costs = ROOT / "scenarios" / "fetch_deliver_costs.py" if path.stem == "fetch_deliver" else None
        out.append((f"scenarios/{path.name}", [str(path)], costs, BOTH))
    for path in sorted((ROOT / "tests" / "cases").glob("*.hatp")):
        # proving this one's NO_PLAN takes a minute: its facts are compared, not its plan
        slow = path.stem == "no_plan_past_several_horizons"
        out.append((f"tests/cases/{path.name}", [str(path)], None, () if slow else ("asp",)))
    for dom, prob in (("Transport", "pfile01.hddl"), ("Blocksworld-GTOHP", "p01.hddl"),
                      ("Rover-GTOHP", "p01.hddl")):
        out.append((f"ipc/{dom}/{prob}", [str(IPC / dom / "domain.hddl"), str(IPC / dom / prob)],
                    None, ("asp",)))
    return out


def generated() -> list[tuple[str, str]]:
    import generate
    return [("generated/clean-table-4-3-s1-k3", generate.clean_table(4, 3, seed=1, divergences=3)),
            ("generated/clean-table-5-2-s2-k2-unordered",
             generate.clean_table(5, 2, seed=2, divergences=2, roots="unordered")),
            ("generated/fetch-5-s3", generate.fetch(5, 2, seed=3)),
            ("generated/fetch-deliver-3-3-s4", generate.fetch_deliver(3, 3, seed=4))]


def record_one(domain, planners) -> dict:
    from translator.asp.translate import domain_facts
    from translator.asp.solve import AspSession
    from translator.options import PlanOptions
    from translator.plan import to_json
    import translator.procedural as procedural

    options = PlanOptions(time_limit=60.0, progress=None)
    facts = sorted(set(line for line in domain_facts(domain, options).splitlines()
                       if line.strip() and not line.lstrip().startswith("%")))
    entry = {"facts_sha256": hashlib.sha256("\n".join(facts).encode()).hexdigest(),
             "facts_count": len(facts)}
    for planner in planners:
        result = (AspSession(domain, options).solve() if planner == "asp"
                  else procedural.solve(domain, options))
        plan = to_json(result)
        plan.pop("stats", None)
        entry[planner] = plan
    return entry


def cases() -> dict:
    """name -> (the checked model, the planners whose plans are recorded)."""
    from translator.frontend.load import load_scenario
    from translator.frontend.parser import parse_hatp

    out = {}
    for name, files, costs, planners in inputs():
        domain, _ = load_scenario(tuple(files), costs=str(costs) if costs else None)
        out[name] = (domain, planners)
    for name, text in generated():
        out[name] = (parse_hatp(text, name), BOTH)
    return out


def record() -> dict:
    return {name: record_one(domain, planners) for name, (domain, planners) in cases().items()}


def main(argv: list[str]) -> int:
    got = record()
    if "--write" in argv:
        EXPECTED.write_text(json.dumps(got, indent=1, sort_keys=True) + "\n")
        print(f"recorded {len(got)} inputs in {EXPECTED}")
        return 0
    want = json.loads(EXPECTED.read_text())
    differ = [name for name in sorted(set(want) | set(got)) if want.get(name) != got.get(name)]
    for name in differ:
        print(f"differs: {name}")
    print(f"{len(got)} inputs, {len(differ)} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
