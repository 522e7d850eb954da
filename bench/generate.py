"""Seeded scenario generators: write benchmark scenarios as HATP text (docs/language.md).

    python bench/generate.py clean-table --tapes N --agents A --seed S [--divergences K]
                             [--roots ordered|unordered] -o file.hatp
    python bench/generate.py fetch-deliver --locations L --objects O --seed S -o file.hatp
    python bench/generate.py fetch --items N --agents A --seed S [--rule NAME] -o file.hatp

clean-table: the paper's experiment (sections 6 and 7), with the domain of
scenarios/clean_table_7.hatp (PutInto with its two alternatives: throw it yourself, or pick it
and hand it to an agent who reaches the bin; PickObject, GiveObject, ThrowObject; the three
communication actions with co-presence). N tapes (2..20) must go into PINK_TRASHBIN; A agents
(2 or 3): JIDO_ROBOT = myself and one or two humans. Reachability is split between the agents
(each tape, and each trash bin, is reachable by a random non-empty set of agents; some tapes
start in BLUE_TRASHBIN and are reachable through it, some are hidden behind a box and seen by
the robot only). K random belief divergences of the humans (Table 1 of the paper: a different
value, unknown, the whole entity unknown, or known while myself does not know). All five
social rules are on. Every variable myself does not know gets a value in the world block, and
every such value keeps the problem solvable (see _world_value).

fetch-deliver: the published HATP style of scenarios/fetch_deliver.hatp: rooms and locations,
robots that travel (SayGoingOut + Travelto between rooms, Approach inside a room), scan, pick
and hand objects over to a human; O objects spread over L locations; belief management off.

fetch: N unordered, independent Fetch(item) tasks over agents who reach different places, each
item with one belief divergence of a human (Table 1's kinds); no social rule, or one alone
(--rule). The family the partial-order reduction (docs/semantics.md, S25) is measured on.

The functions `clean_table(...)`, `fetch_deliver(...)` and `fetch(...)` return the text; the tests
(tests/strategies.py, tests/properties/test_beliefs_property.py) and bench/belief_sweep.py use them.
"""

from __future__ import annotations

import argparse
import random
import sys
from typing import Optional

COLORS = ("BLACK", "GREY", "WHITE", "RED", "GREEN", "YELLOW", "ORANGE", "PURPLE", "BROWN", "CYAN")
ROBOT = "JIDO_ROBOT"
HUMANS = ("HERAKLES_HUMAN", "ACHILLE_HUMAN")
BOXES = ("BOX1", "BOX2")
TARGET = "PINK_TRASHBIN"
OTHER_BIN = "BLUE_TRASHBIN"
BELIEF_KINDS = ("different", "unknown", "entity", "known")
# The variables of a tape that PickObject's preconditions read (S8), and so the ones a
# human's belief about matters for (S15): where it is, what hides it, who reaches it.
TAPE_VARIABLES = ("isIn", "isBehind", "isReachableBy")


def tape_names(n: int) -> list[str]:
    return [f"{COLORS[i]}_TAPE" if i < len(COLORS) else f"TAPE{i + 1}" for i in range(n)]


def agent_names(agents: int) -> list[str]:
    if agents not in (2, 3):
        raise ValueError("--agents must be 2 or 3")
    return [ROBOT] + list(HUMANS[:agents - 1])


def clean_table_variables(tapes: int, agents: int, seed: int = 0) -> list[tuple[str, str, str]]:
    """(human, tape, attribute) for every relevant variable of every human, in a fixed order."""
    return [(h, t, a) for t in tape_names(tapes) for a in TAPE_VARIABLES
            for h in agent_names(agents)[1:]]


class _Truth:
    """Myself's view of one clean-table instance (the ground truth), drawn from the seed."""

    def __init__(self, tapes: int, agents: int, seed: int):
        if not 2 <= tapes <= 20:
            raise ValueError("--tapes must be between 2 and 20")
        rng = random.Random(seed)
        self.agents = agent_names(agents)
        self.tapes = tape_names(tapes)
        subset = lambda: [a for a in self.agents if rng.random() < 0.5] or [rng.choice(self.agents)]
        self.bin_reach = {TARGET: subset(), OTHER_BIN: subset()}
        self.isIn: dict[str, Optional[str]] = {}
        self.isOn: dict[str, Optional[str]] = {}
        self.isBehind: dict[str, Optional[str]] = {}
        self.reach: dict[str, list[str]] = {}
        self.visible: dict[str, list[str]] = {}
        for i, t in enumerate(self.tapes):
            in_bin = i > 0 and rng.random() < 0.2
            self.isIn[t] = OTHER_BIN if in_bin else None
            self.isOn[t] = None if in_bin else "EXP_TABLE"
            # reachable directly by a non-empty set (a tape in the blue bin: through it only, sometimes)
            self.reach[t] = [] if in_bin and rng.random() < 0.5 else subset()
            hidden = not in_bin and rng.random() < 0.3
            self.isBehind[t] = rng.choice(BOXES) if hidden else None
            self.visible[t] = [ROBOT] if hidden else list(self.agents)

    def value(self, tape: str, attr: str):
        return {"isIn": self.isIn, "isBehind": self.isBehind, "isReachableBy": self.reach}[attr][tape]


def _other(rng: random.Random, truth: _Truth, tape: str, attr: str):
    """A value of the variable different from myself's."""
    v = truth.value(tape, attr)
    if attr == "isIn":
        return rng.choice([x for x in (None, OTHER_BIN, TARGET) if x != v])
    if attr == "isBehind":
        return rng.choice([x for x in (None,) + BOXES if x != v])
    while True:
        s = [a for a in truth.agents if rng.random() < 0.5] or [rng.choice(truth.agents)]
        if sorted(s) != sorted(v):
            return s


def _world_value(rng: random.Random, truth: _Truth, tape: str, attr: str):
    """A random true value for a variable myself does not know, chosen so that the problem
    stays solvable: PickObject needs a picker who reaches the tape (directly or through its
    bin) and who sees it or knows where it is (isBehind or isIn not NULL)."""
    if attr == "isIn":
        if not truth.reach[tape] or (truth.isBehind[tape] is None and truth.visible[tape] != truth.agents):
            return truth.isIn[tape]
        return rng.choice([None, OTHER_BIN, TARGET])
    if attr == "isBehind":
        if truth.visible[tape] == truth.agents:
            return rng.choice((None,) + BOXES)
        return rng.choice(BOXES)
    # isReachableBy: any non-empty set has a picker (who throws it, or hands it over)
    return [a for a in truth.agents if rng.random() < 0.5] or [rng.choice(truth.agents)]


def _fmt(v) -> str:
    return "NULL" if v is None else str(v)


def clean_table(tapes: int, agents: int = 2, seed: int = 0, divergences: int = 0,
                beliefs: Optional[dict] = None, world_seed: Optional[int] = None,
                roots: str = "ordered") -> str:
    """The clean-table scenario as HATP text.

    beliefs: {(human, tape, attribute): kind} with kind in BELIEF_KINDS (see the module
    docstring); when None, `divergences` random ones are drawn from the seed. "known": myself
    does not know the variable and that human does (several humans may know it); "entity":
    the whole tape is unknown to that human (written first, so the human's other per-variable
    beliefs about the tape override it, S2).
    """
    truth = _Truth(tapes, agents, seed)
    rng = random.Random(seed * 7919 + 1)
    if beliefs is None:
        keys = clean_table_variables(tapes, agents, seed)
        beliefs = {k: rng.choice(BELIEF_KINDS) for k in rng.sample(keys, min(divergences, len(keys)))}
    wrng = random.Random(seed * 104729 + 7 if world_seed is None else world_seed)
    humans = truth.agents[1:]
    lines: list[str] = []
    add = lines.append
    add(f"// clean-table: {tapes} tapes, {agents} agents, seed {seed}; generated by bench/generate.py")
    add(f"// belief divergences: {len(beliefs)}"
        + "".join(f"\n//   {h} / {t}.{a}: {k}" for (h, t, a), k in sorted(beliefs.items())))
    add("factdatabase {")
    for t in ("Room", "Table", "Container", "Box", "GameArtifact"):
        add(f"  define entityType {t};")
    add("  define entityAttributes Agent {\n    static atom string type;\n    static atom Room isInRoom;\n"
        "    dynamic atom GameArtifact hasInRightHand;\n  }")
    add("  define entityAttributes Container {\n    dynamic set Agent isReachableBy;\n  }")
    add("  define entityAttributes GameArtifact {\n    dynamic set Agent isVisibleBy;\n"
        "    dynamic set Agent isReachableBy;\n    dynamic atom Container isIn;\n"
        "    dynamic atom Table isOn;\n    dynamic atom Box isBehind;\n  }")
    add(f"  {ROBOT} = myself;")
    for h in humans:
        add(f"  {h} = new Agent;")
    add("  EXP_ROOM = new Room;\n  EXP_TABLE = new Table;")
    add(f"  {TARGET} = new Container;\n  {OTHER_BIN} = new Container;")
    for b in BOXES:
        add(f"  {b} = new Box;")
    for t in truth.tapes:
        add(f"  {t} = new GameArtifact;")
    for a in truth.agents:
        add(f'  {a}.type = "{"robot" if a == ROBOT else "human"}";')
        add(f"  {a}.isInRoom = EXP_ROOM;")
    for c, who in truth.bin_reach.items():
        for a in who:
            add(f"  {c}.isReachableBy <<= {a};")
    for t in truth.tapes:
        if truth.isOn[t]:
            add(f"  {t}.isOn = {truth.isOn[t]};")
        if truth.isIn[t]:
            add(f"  {t}.isIn = {truth.isIn[t]};")
        if truth.isBehind[t]:
            add(f"  {t}.isBehind = {truth.isBehind[t]};")
        for a in truth.visible[t]:
            add(f"  {t}.isVisibleBy <<= {a};")
        for a in truth.reach[t]:
            add(f"  {t}.isReachableBy <<= {a};")
    # beliefs: whole entities first, then myself's unknowns, then each human's variable
    world: list[str] = []
    add("  // beliefs (after the shared values: a later statement without an agent would overwrite them)")
    for (h, t, a), k in sorted(beliefs.items()):
        if k == "entity":
            add(f"  {t}({h}) = unknown;")
    unknown_to_me = sorted({(t, a) for (h, t, a), k in beliefs.items() if k == "known"})
    for t, a in unknown_to_me:
        add(f"  {t}({ROBOT}).{a} = unknown;")
        v = _world_value(wrng, truth, t, a)
        if isinstance(v, list):
            world += [f"{t}.{a} <<= {x};" for x in v]
        else:
            world.append(f"{t}.{a} = {_fmt(v)};")
    for t, a in unknown_to_me:      # "same as myself" for the other humans: they do not know either
        for h in humans:
            if (h, t, a) not in beliefs:
                add(f"  {t}({h}).{a} = unknown;")
    for (h, t, a), k in sorted(beliefs.items()):
        if k == "known":
            add(f"  {t}({h}).{a} = known;")
        elif k == "unknown":
            add(f"  {t}({h}).{a} = unknown;")
        elif k == "different":
            v = _other(rng, truth, t, a)
            if isinstance(v, list):
                add(f"  {t}({h}).{a} = unknown;")
                lines += [f"  {t}({h}).{a} <<= {x};" for x in v]
            else:
                add(f"  {t}({h}).{a} = {_fmt(v)};")
    add("}")
    add(_CLEAN_TABLE_HTN)
    add("socialrules {")
    add(f"  undesirableState humanHolds {{ {humans[0]}.hasInRightHand != NULL; }} penalty 0.5;")
    add(f"  undesirableSequence robotHandsOver {{ PickObject({ROBOT}, O); GiveObject({ROBOT}, O, H); }} penalty 1;")
    add(f"  effortBalancing {{ agents {', '.join(truth.agents)}; weight 0.5; }}")
    add(f"  wastedTime {{ agents {', '.join(humans)}; weight 0.25; }}")
    add("  intricateLinks { weight 0.5; }")
    add("}")
    add("problem {")
    tasks = []
    for i, t in enumerate(truth.tapes):
        after = f" > {i}" if roots == "ordered" and i > 0 else ""
        tasks.append(f"    {i + 1}: PutInto({t}, {TARGET}){after};")
    add("  tasks {\n" + "\n".join(tasks) + "\n  };")
    if world:
        add("  world { " + " ".join(world) + " };")
    add("}")
    return "\n".join(lines) + "\n"


# The communication actions and their mapping, the same in the clean-table and the
# independent-fetch families (those of scenarios/clean_table_7.hatp); the HTN block's end.
_COMMUNICATION = """\
  commAction GiveInformationAbout(Agent A, Agent B, Entity E, Attribute T) {
    preconditions { A.isInRoom == B.isInRoom; };
    effects { FORALL(Agent X, { X != A; X != B; X.isInRoom == A.isInRoom; }, { E(X).T = E(A).T; }); };
    cost { 1 };
    duration { 1 };
  }
  commAction ForceInformation(Agent A, Agent B, Entity E, Attribute T) {
    preconditions { A.isInRoom == B.isInRoom; };
    effects { FORALL(Agent X, { X != A; X != B; X.isInRoom == A.isInRoom; }, { E(X).T = E(A).T; }); };
    cost { 2 };
    duration { 2 };
  }
  commAction AskForInformation(Agent A, Agent B, Entity E, Attribute T) {
    preconditions { A.isInRoom == B.isInRoom; };
    effects { FORALL(Agent X, { X != A; X != B; X.isInRoom == A.isInRoom; }, { E(X).T = E(B).T; }); };
    cost { 1 };
    duration { 1 };
  }
  beliefManagement {
    information { GiveInformationAbout; };
    contradiction { ForceInformation; };
    question { AskForInformation; };
  }
}"""


_CLEAN_TABLE_HTN = """HTN {
  // PutInto(O, C): put the tape O into the container C (scenarios/clean_table_7.hatp).
  method PutInto(GameArtifact O, Container C) {
    {
      subtasks {
        A = SELECT(Agent, { A in C.isReachableBy; });
        1: PickObject(A, O);
        2: ThrowObject(A, O, C) > 1;
      };
    }
    {
      subtasks {
        A = SELECT(Agent, { A not in C.isReachableBy; });
        B = SELECT(Agent, { B != A; B in C.isReachableBy; });
        1: PickObject(A, O);
        2: GiveObject(A, O, B) > 1;
        3: ThrowObject(B, O, C) > 2;
      };
    }
  }
  action PickObject(Agent A, GameArtifact O) {
    preconditions {
      A.hasInRightHand == NULL;
      OR { A in O.isReachableBy; } { A in O.isIn.isReachableBy; };
      OR { A in O.isVisibleBy; } { O.isBehind != NULL; } { O.isIn != NULL; };
    };
    effects {
      A.hasInRightHand = O;
      O.isIn = NULL;
      O.isOn = NULL;
      O.isBehind = NULL;
      FORALL(Agent X, { X != A; }, { A(X).hasInRightHand = O; });
    };
    cost { 2 };
    duration { 2 };
  }
  action ThrowObject(Agent A, GameArtifact O, Container C) {
    preconditions { A.hasInRightHand == O; A in C.isReachableBy; };
    effects {
      A.hasInRightHand = NULL;
      O.isIn = C;
      FORALL(Agent X, { X != A; }, { A(X).hasInRightHand = NULL; });
    };
    cost { 1 };
    duration { 1 };
  }
  action GiveObject(Agent A, GameArtifact O, Agent B) {
    preconditions { A.hasInRightHand == O; B.hasInRightHand == NULL; };
    effects { A.hasInRightHand = NULL; B.hasInRightHand = O; };
    cost { 2 };
    duration { 2 };
  }
""" + _COMMUNICATION


# --------------------------------------------------------------------------- fetch and deliver

def fetch_deliver(locations: int, objects: int, seed: int = 0) -> str:
    """Fetch-and-deliver in the style of the published HATP domains, as HATP text."""
    if locations < 2 or objects < 1:
        raise ValueError("--locations must be at least 2 and --objects at least 1")
    rng = random.Random(seed)
    n_rooms = 1 if locations < 3 else min(3, 1 + locations // 3)
    rooms = [f"ROOM{i + 1}" for i in range(n_rooms)]
    locs = [f"LOC{i + 1}" for i in range(locations)]
    in_room = {l: rooms[i % n_rooms] for i, l in enumerate(locs)}
    objs = [f"OBJ{i + 1}" for i in range(objects)]
    robots = ["JIDO", "PR2"] if locations >= 4 else ["JIDO"]
    human = "HERAKLES"
    lines = [f"// fetch-deliver: {locations} locations, {objects} objects, seed {seed}; "
             "generated by bench/generate.py",
             "factdatabase {",
             "  define entityType Room;", "  define entityType Location;", "  define entityType Object;",
             "  define entityAttributes Agent {\n    static atom string type;\n"
             "    dynamic atom Location isAt;\n    dynamic atom Object holding;\n  }",
             "  define entityAttributes Location {\n    static atom Room inRoom;\n  }",
             "  define entityAttributes Object {\n    dynamic atom Location isAt;\n"
             "    dynamic set Agent seenBy;\n    static atom int weight;\n  }"]
    lines += [f"  {r} = new Room;" for r in rooms]
    lines += [f"  {l} = new Location;" for l in locs]
    lines += [f"  {a} = new Agent;" for a in robots + [human]]
    lines += [f"  {o} = new Object;" for o in objs]
    lines += [f"  {l}.inRoom = {in_room[l]};" for l in locs]
    for a in robots:
        lines += [f'  {a}.type = "robot";', f"  {a}.isAt = {rng.choice(locs)};"]
    lines += [f'  {human}.type = "human";', f"  {human}.isAt = {rng.choice(locs)};"]
    for o in objs:
        lines += [f"  {o}.isAt = {rng.choice(locs)};", f"  {o}.weight = {rng.randint(1, 3)};"]
    lines.append("}")
    lines.append(_FETCH_HTN)
    lines.append("socialrules {\n  wastedTime { agents " + human + "; weight 0.5; }\n"
                 "  effortBalancing { agents " + ", ".join(robots) + "; weight 0.25; }\n}"
                 if len(robots) > 1 else "socialrules {\n  wastedTime { agents " + human + "; weight 0.5; }\n}")
    tasks = [f"    {i + 1}: Bring({o}, {human}){' > ' + str(i) if i else ''};" for i, o in enumerate(objs)]
    lines.append("problem {\n  tasks {\n" + "\n".join(tasks) + "\n  };\n}")
    return "\n".join(lines) + "\n"


_FETCH_HTN = """HTN {
  // Bring an object to a human: a robot fetches it, travels and hands it over; the human
  // then puts it away (his hand must be free for the next one).
  method Bring(Object O, Agent H) {
    {
      preconditions { H.holding == NULL; };
      subtasks {
        R = SELECT(Agent, { R.type == "robot"; });
        1: Fetch(R, O);
        2: Deliver(R, O, H) > 1;
        3: Store(H, O) > 2;
      };
    }
  }
  method Fetch(Agent R, Object O) {
    goal { R.holding == O; };
    {
      preconditions { R.holding == NULL; };
      subtasks {
        L = SELECTONCE(Location, { O.isAt == L; });
        1: GotoLocation(R, L);
        2: CheckScan(R, L) > 1;
        3: Pick(R, O) > 2;
      };
    }
  }
  method Deliver(Agent R, Object O, Agent H) {
    goal { H.holding == O; };
    {
      preconditions { R.holding == O; };
      subtasks {
        L = SELECTONCE(Location, { H.isAt == L; });
        1: GotoLocation(R, L);
        2: Handover(R, O, H) > 1;
      };
    }
  }
  method GotoLocation(Agent A, Location L) {
    goal { A.isAt == L; };
    {
      preconditions { A.isAt.inRoom == L.inRoom; };
      subtasks { 1: Approach(A, L); };
    }
    {
      preconditions { A.isAt.inRoom != L.inRoom; };
      subtasks {
        1: SayGoingOut(A);
        2: Travelto(A, L) > 1;
      };
    }
  }
  action SayGoingOut(Agent A) {
    cost { 0.5 };
    duration { 1 };
  }
  action Travelto(Agent A, Location L) {
    preconditions { A.isAt.inRoom != L.inRoom; };
    effects {
      A.isAt = L;
      IF { A.holding != NULL; } { A.holding.isAt = L; };
    };
    cost { 6 };
    duration { 2, 4 };
  }
  action Approach(Agent A, Location L) {
    preconditions { A.isAt.inRoom == L.inRoom; A.isAt != L; };
    effects {
      A.isAt = L;
      IF { A.holding != NULL; } { A.holding.isAt = L; };
    };
    cost { 2 };
    duration { 1, 2 };
  }
  action CheckScan(Agent R, Location L) {
    preconditions { R.isAt == L; };
    effects { FORALL(Object X, { X.isAt == L; }, { X.seenBy <<= R; }); };
    cost { 1 };
    duration { 1 };
  }
  action Pick(Agent R, Object O) {
    preconditions {
      R.holding == NULL;
      R.isAt == O.isAt;
      OR { R in O.seenBy; } { R.type == "human"; };
    };
    effects { R.holding = O; };
    cost { 1 + O.weight };
    duration { 1, 2 };
  }
  action Handover(Agent R, Object O, Agent H) {
    preconditions { R.holding == O; H.holding == NULL; R.isAt == H.isAt; };
    effects { R.holding = NULL; H.holding = O; O.isAt = NULL; };
    cost { 3 };
    duration { 1, 3 };
  }
  action Store(Agent H, Object O) {
    preconditions { H.holding == O; };
    effects { H.holding = NULL; };
    cost { 1 };
    duration { 1 };
  }
}"""


# --------------------------------------------------------------------------- independent fetch

FETCH_RULES = ("undesirableState", "undesirableSequence", "effortBalancing", "wastedTime",
               "intricateLinks")
FETCH_PLACES = ("SHELF", "TABLE", "FLOOR", "CUPBOARD")
FETCH_KINDS = ("different", "unknown", "entity")


def fetch(items: int, agents: int = 2, seed: int = 0, rule: Optional[str] = None,
          kinds: tuple = FETCH_KINDS) -> str:
    """N independent Fetch(item) root tasks, unordered: an agent who reaches the place where
    the item is carries it into the box (one action). The agents (JIDO_ROBOT = myself and one
    or two humans) reach different places (each place a random non-empty set of agents); each
    item lies at a random place and has one belief divergence of a human, of a kind drawn
    from `kinds` (Table 1: "different" the human believes it elsewhere, "unknown" the human
    does not know where it is, "entity" the human knows nothing of the item, "known" myself
    does not know where it is and the human does: a question). No social rule, or only
    `rule` (one of FETCH_RULES)."""
    if items < 1:
        raise ValueError("--items must be at least 1")
    if rule is not None and rule not in FETCH_RULES:
        raise ValueError(f"--rule must be one of {', '.join(FETCH_RULES)}")
    for k in kinds:
        if k not in BELIEF_KINDS:
            raise ValueError(f"unknown belief kind {k}")
    rng = random.Random(seed)
    ags = agent_names(agents)
    humans = ags[1:]
    # the robot alone reaches the shelf, the humans alone the floor, everyone the table
    reach = {"SHELF": [ROBOT], "TABLE": list(ags), "FLOOR": list(humans),
             "CUPBOARD": [a for a in ags if rng.random() < 0.5] or [rng.choice(ags)]}
    names = [f"ITEM{i + 1}" for i in range(items)]
    at = {o: rng.choice(FETCH_PLACES) for o in names}
    lines: list[str] = []
    add = lines.append
    add(f"// fetch: {items} items, {agents} agents, seed {seed}, rule {rule or 'none'}; "
        "generated by bench/generate.py")
    add("factdatabase {")
    add("  define entityType Room;\n  define entityType Place;\n  define entityType Box;\n"
        "  define entityType Item;")
    add("  define entityAttributes Agent {\n    static atom string type;\n    static atom Room isInRoom;\n  }")
    add("  define entityAttributes Place {\n    static set Agent reachableBy;\n  }")
    add("  define entityAttributes Item {\n    dynamic atom Place isAt;\n    dynamic atom Box isIn;\n  }")
    add(f"  {ROBOT} = myself;")
    for h in humans:
        add(f"  {h} = new Agent;")
    add("  ROOM = new Room;\n  BOX = new Box;")
    for pl in FETCH_PLACES:
        add(f"  {pl} = new Place;")
    for o in names:
        add(f"  {o} = new Item;")
    for a in ags:
        add(f'  {a}.type = "{"robot" if a == ROBOT else "human"}";')
        add(f"  {a}.isInRoom = ROOM;")
    for pl, who in reach.items():
        for a in who:
            add(f"  {pl}.reachableBy <<= {a};")
    for o in names:
        add(f"  {o}.isAt = {at[o]};")
    world = []
    add("  // beliefs (after the shared values)")
    for o in names:
        h, k = rng.choice(humans), rng.choice(tuple(kinds))
        if k == "different":
            add(f"  {o}({h}).isAt = {rng.choice([p for p in FETCH_PLACES if p != at[o]])};")
        elif k == "unknown":
            add(f"  {o}({h}).isAt = unknown;")
        elif k == "entity":
            add(f"  {o}({h}) = unknown;")
        else:
            add(f"  {o}({ROBOT}).isAt = unknown;")
            for h2 in humans:
                add(f"  {o}({h2}).isAt = {'known' if h2 == h else 'unknown'};")
            world.append(f"{o}.isAt = {at[o]};")
    add("}")
    add(_INDEPENDENT_FETCH_HTN)
    rules = {
        "undesirableState": f"  undesirableState firstLeftOut {{ {names[0]}.isIn == NULL; }} penalty 0.5;",
        "undesirableSequence": f"  undesirableSequence humanTwice {{ Carry({humans[0]}, O, B); "
                               f"Carry({humans[0]}, O2, B2); }} penalty 1;",
        "effortBalancing": f"  effortBalancing {{ agents {', '.join(ags)}; weight 0.5; }}",
        "wastedTime": f"  wastedTime {{ agents {', '.join(humans)}; weight 0.25; }}",
        "intricateLinks": "  intricateLinks { weight 0.5; }",
    }
    if rule is not None:
        add("socialrules {\n" + rules[rule] + "\n}")
    add("problem {")
    add("  tasks {\n" + "\n".join(f"    {i + 1}: Fetch({o});" for i, o in enumerate(names)) + "\n  };")
    if world:
        add("  world { " + " ".join(world) + " };")
    add("}")
    return "\n".join(lines) + "\n"


_INDEPENDENT_FETCH_HTN = """HTN {
  // Fetch(O): someone who reaches the place where O is carries it into the box.
  method Fetch(Item O) {
    {
      subtasks {
        A = SELECT(Agent, { A in O.isAt.reachableBy; });
        1: Carry(A, O, BOX);
      };
    }
  }
  action Carry(Agent A, Item O, Box B) {
    preconditions { O.isIn == NULL; A in O.isAt.reachableBy; };
    effects { O.isIn = B; O.isAt = NULL; };
    cost { 2 };
    duration { 2 };
  }
""" + _COMMUNICATION


# --------------------------------------------------------------------------- command line

def main(argv: Optional[list[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="family", required=True)
    c = sub.add_parser("clean-table", help="the paper's clean-the-table experiment")
    c.add_argument("--tapes", type=int, default=3, help="number of tapes, 2..20")
    c.add_argument("--agents", type=int, default=2, choices=(2, 3), help="robot + 1 or 2 humans")
    c.add_argument("--divergences", type=int, default=0, help="random belief divergences of the humans")
    c.add_argument("--roots", choices=("ordered", "unordered"), default="ordered",
                   help="root tasks one after the other, or unordered (every linearization)")
    c.add_argument("--seed", type=int, default=0)
    c.add_argument("-o", "--output", help="file to write (default: stdout)")
    f = sub.add_parser("fetch-deliver", help="robots fetch objects and hand them to a human")
    f.add_argument("--locations", type=int, default=4)
    f.add_argument("--objects", type=int, default=2)
    f.add_argument("--seed", type=int, default=0)
    f.add_argument("-o", "--output", help="file to write (default: stdout)")
    g = sub.add_parser("fetch", help="N independent fetch tasks, one belief divergence each")
    g.add_argument("--items", type=int, default=4)
    g.add_argument("--agents", type=int, default=2, choices=(2, 3), help="robot + 1 or 2 humans")
    g.add_argument("--rule", choices=FETCH_RULES, default=None, help="switch this social rule on alone")
    g.add_argument("--kinds", default=",".join(FETCH_KINDS),
                   help="belief divergence kinds to draw from (comma-separated; also: known)")
    g.add_argument("--seed", type=int, default=0)
    g.add_argument("-o", "--output", help="file to write (default: stdout)")
    args = p.parse_args(argv)
    try:
        if args.family == "clean-table":
            text = clean_table(args.tapes, args.agents, args.seed, args.divergences, roots=args.roots)
        elif args.family == "fetch":
            text = fetch(args.items, args.agents, args.seed, args.rule, tuple(args.kinds.split(",")))
        else:
            text = fetch_deliver(args.locations, args.objects, args.seed)
    except ValueError as err:
        p.error(str(err))
    if args.output:
        with open(args.output, "w") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
