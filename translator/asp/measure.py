"""Measuring the ASP planner: a clean-the-table family with N tapes and 3 agents, all five
social rules, and the ground program's growth with N.

    python -m translator.asp.measure 2 4 8 16          # sizes
    python -m translator.asp.measure --paper           # the paper's scenarios, whole process

The instance: JIDO (myself) and two humans in one room; tape i is reachable by agent i mod 3
(the robot reaches every third tape); only the humans reach PINK_TRASHBIN; the root tasks
PutInto(TAPE_i, PINK_TRASHBIN) are ordered; one human does not know where every fourth tape
is (an information action), the other believes every fifth tape is behind the wrong box.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def clean_table(n: int) -> str:
    with open(os.path.join(ROOT, "scenarios", "clean_table_7.hatp")) as fh:
        src = fh.read()
    htn = src[src.index("HTN {"):src.index("problem {")]
    agents = ["JIDO_ROBOT", "HERAKLES_HUMAN", "ATHENA_HUMAN"]
    lines = ["factdatabase {",
             "  define entityType Room; define entityType Table; define entityType Container;",
             "  define entityType Box; define entityType GameArtifact;",
             "  define entityAttributes Agent { static atom string type; static atom Room isInRoom;"
             " dynamic atom GameArtifact hasInRightHand; }",
             "  define entityAttributes Container { dynamic set Agent isReachableBy; }",
             "  define entityAttributes GameArtifact { dynamic set Agent isVisibleBy; dynamic set Agent"
             " isReachableBy; dynamic atom Container isIn; dynamic atom Table isOn; dynamic atom Box isBehind; }",
             "  JIDO_ROBOT = myself; HERAKLES_HUMAN = new Agent; ATHENA_HUMAN = new Agent;",
             "  EXP_ROOM = new Room; EXP_TABLE = new Table; PINK_TRASHBIN = new Container;",
             "  BOX1 = new Box; BOX2 = new Box;"]
    lines += [f"  TAPE_{i} = new GameArtifact;" for i in range(n)]
    lines += ['  JIDO_ROBOT.type = "robot"; HERAKLES_HUMAN.type = "human"; ATHENA_HUMAN.type = "human";']
    lines += [f"  {a}.isInRoom = EXP_ROOM;" for a in agents]
    lines += ["  PINK_TRASHBIN.isReachableBy <<= HERAKLES_HUMAN; PINK_TRASHBIN.isReachableBy <<= ATHENA_HUMAN;"]
    for i in range(n):
        t = f"TAPE_{i}"
        lines += [f"  {t}.isOn = EXP_TABLE;", f"  {t}.isVisibleBy <<= JIDO_ROBOT;",
                  f"  {t}.isReachableBy <<= {agents[i % 3]};"]
        if i % 3:
            lines.append(f"  {t}.isVisibleBy <<= {agents[i % 3]};")
    for i in range(n):
        if i % 4 == 1:
            lines.append(f"  TAPE_{i}(HERAKLES_HUMAN).isOn = unknown;")
        if i % 5 == 2:
            lines.append(f"  TAPE_{i}.isBehind = BOX2; TAPE_{i}(ATHENA_HUMAN).isBehind = BOX1;")
    lines.append("}")
    social = """socialrules {
  undesirableState robotHolds { JIDO_ROBOT.hasInRightHand != NULL; } penalty 1;
  undesirableSequence giveBack { GiveObject(A, O, B); GiveObject(B, P, A); } penalty 4;
  effortBalancing { agents HERAKLES_HUMAN, ATHENA_HUMAN; weight 1; }
  wastedTime { agents HERAKLES_HUMAN, ATHENA_HUMAN; weight 0.5; }
  intricateLinks { weight 1; }
}
"""
    tasks = " ".join(f"{i + 1}: PutInto(TAPE_{i}, PINK_TRASHBIN)" + (f" > {i};" if i else ";")
                     for i in range(n))
    return "\n".join(lines) + "\n" + htn + social + "problem {\n  tasks { " + tasks + " };\n}\n"


def run(path: str, extra=()) -> tuple[float, dict]:
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, os.path.join(ROOT, "cli.py"), "solve", path, "--format", "json", *extra],
                       capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    try:
        return wall, json.loads(p.stdout)
    except json.JSONDecodeError:
        return wall, {"report": "ERROR", "stderr": p.stderr[-400:]}


def main(argv: list[str]) -> int:
    if "--paper" in argv:
        for name in ("clean_table_6_1", "clean_table_6_2", "clean_table_7"):
            wall, d = run(os.path.join(ROOT, "scenarios", name + ".hatp"))
            print(f"{name}: {wall:.3f} s whole process, {d.get('report')} optimal={d.get('optimal')} "
                  f"objective={d.get('objective')} stats={d.get('stats')}")
        return 0
    for n in [int(a) for a in argv if a.isdigit()] or [2, 4, 8, 16]:
        with tempfile.NamedTemporaryFile("w", suffix=".hatp", delete=False) as fh:
            fh.write(clean_table(n))
        wall, d = run(fh.name, [a for a in argv if a.startswith("--") and a != "--paper"])
        st = d.get("stats", {})
        print(f"tapes {n:3d}: {wall:7.2f} s  {d.get('report')} optimal={d.get('optimal')} "
              f"objective={d.get('objective')} atoms={st.get('atoms')} rules={st.get('rules')} "
              f"ground_s={st.get('ground_s')} solve_s={st.get('solve_s')} horizons={st.get('horizons')}"
              + (f" {d.get('stderr')}" if d.get('report') == 'ERROR' else ""), flush=True)
        os.unlink(fh.name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
