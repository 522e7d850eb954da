"""Shared test setup: hypothesis profiles and the front end's small valid sample scenarios.

Profiles (select with the HYPOTHESIS_PROFILE environment variable):
  default  50 examples per property, no deadline, the same examples at every run (CI)
  long     2000 random examples per property, no deadline (`HYPOTHESIS_PROFILE=long pytest ...`)
Tests override with `@settings(...)` only when they must, and scale with
`settings.default.max_examples` when they need more or fewer examples.

The folders group the tests by what they check: frontend/, asp/, procedural/, validator/,
properties/ (random domains against both planners and the validator), regressions/ (the
scenarios, the paper's experiments, fixed bugs, the recorded facts and plans), cli/ (the
command line and what it prints), service/ and sweep/. Every test of properties/ is marked
`slow`: they are the long property runs under the long profile, and
`python3 -m pytest -q -m "not slow"` leaves them out of a quick run.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

PROPERTIES = Path(__file__).resolve().parent / "properties"


def pytest_collection_modifyitems(items):
    for item in items:
        if PROPERTIES in Path(str(item.path)).parents:
            item.add_marker(pytest.mark.slow)

# The vendored inputs (tests/data/README.md: their source and licence). Every test that reads
# an IPC file names it through these, relative to this folder, so a fresh clone runs the same
# tests; a missing file fails the test that opens it (no test checks for the folder and skips).
DATA = Path(__file__).resolve().parent / "data"
IPC = DATA / "ipc2020-total-order"          # IPC 2020 total-order domains, DOMAIN/domain.hddl
FEATURES = DATA / "ipc2020-feature-tests"   # IPC 2020 feature tests, NAME-domain.hddl, NAME.hddl


def ipc_files(domain: str, problem: str) -> list[Path]:
    """[domain.hddl, PROBLEM] of an IPC domain folder (PROBLEM with or without `.hddl`);
    raises FileNotFoundError, failing the test, when either is not vendored."""
    name = problem if problem.endswith(".hddl") else problem + ".hddl"
    paths = [IPC / domain / "domain.hddl", IPC / domain / name]
    for path in paths:
        if not path.is_file():
            raise FileNotFoundError(f"{path}: not vendored (tests/data/README.md lists the inputs)")
    return paths


# CI draws the same examples at every run (derandomize): an unbounded optimality proof on
# a rare hard example must not make CI's duration a matter of luck (one random draw of the
# social-rules test once ran for over 10 minutes). The long profile explores.
settings.register_profile("default", max_examples=50, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=2000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


# A scenario in the style of the paper's experiments (section 6): belief management on,
# communication actions, social rules, a problem with a world block.
CLEAN_TABLE = r'''
/* The paper's table-cleaning experiment, first example (section 6.1). */
factdatabase {
	define entityType Table;
	define entityType Container;
	define entityType GameArtifact;
	define entityAttributes Agent {
		static atom string type;
		dynamic atom GameArtifact hasInRightHand;
	}
	define entityAttributes Container {
		dynamic set Agent isReachableBy;
	};
	define entityAttributes GameArtifact {
		dynamic set Agent isVisibleBy;
		dynamic set Agent isReachableBy;
		dynamic atom Container isIn;
		dynamic atom Table isOn;
		static atom number weight;
	}
	JIDO = myself;
	HERAKLES = new Agent;
	EXP_TABLE = new Table;
	PINK_TRASHBIN = new Container;
	BLUE_TRASHBIN = new Container;
	BLACK_TAPE = new GameArtifact;
	GREY_TAPE = new GameArtifact;
	JIDO.type = "robot";
	HERAKLES.type = "human";
	BLUE_TRASHBIN.isReachableBy <=<= HERAKLES;   // the paper's spelling of <<=
	PINK_TRASHBIN.isReachableBy <<= HERAKLES;
	PINK_TRASHBIN.isReachableBy <<= JIDO;
	GREY_TAPE.isReachableBy <<= JIDO;
	GREY_TAPE.isOn = EXP_TABLE;
	GREY_TAPE.weight = 0.25;
	BLACK_TAPE.weight = 1;
	BLACK_TAPE.isIn = BLUE_TRASHBIN;
	BLACK_TAPE(HERAKLES).isIn = unknown;
	GREY_TAPE(HERAKLES) = unknown;
}

HTN {
	method CleanTable(Table T) {
		goal { FORALL(GameArtifact G, { G.isOn == T; }, { G.isIn == PINK_TRASHBIN; }); };
		{
			preconditions { };
			subtasks {
				G = SELECT(GameArtifact, { G.isOn == T; });
				A = SELECTORDERED(Agent, { A in G.isReachableBy; }, effort(A, G), <);
				1: Throw(A, G, PINK_TRASHBIN);
				2: CleanTable(T) > 1;
			};
		}
	}
	method Throw(Agent A, GameArtifact G, Container C) {
		{
			preconditions { A in C.isReachableBy; };
			subtasks {
				1: PickObject(A, G);
				2: PutIn(A, G, C) > 1;
			};
		}
		{
			preconditions { NOT { A in C.isReachableBy; } };
			subtasks { };
		};
	}
	action PickObject(Agent A, GameArtifact G) {
		preconditions {
			A.hasInRightHand == NULL;
			OR { A in G.isReachableBy; } { EXIST(Container C, { G.isIn == C; }, { A in C.isReachableBy; }); };
		};
		effects {
			A.hasInRightHand = G;
			G.isOn = NULL;
			G.isIn = NULL;
			FORALL(Agent X, { X != A; }, { G(X).isIn = G(myself).isIn; });
		};
		cost { 2 * G.weight + 1 };
		duration { 1, 3 };
	}
	action PutIn(Agent A, GameArtifact G, Container C) {
		preconditions { A.hasInRightHand == G; };
		effects {
			A.hasInRightHand = NULL;
			G.isIn = C;
			IF { A.type == "robot"; } { G.isVisibleBy <<= A; } ELSE { G.isVisibleBy =>> A; };
		};
		cost { 1.5 };
	}
	commAction GiveInformationAbout(Agent A, Agent B, Entity E, Attribute T) {
		preconditions { };
		effects { FORALL(Agent X, { X != A; }, { E(X).T = E(A).T; }); };
		cost { 1 };
		duration { 2 };
	}
	commAction AskForInformation(Agent A, Agent B, Entity E, Attribute T) {
		cost { 1 };
	}
	beliefManagement {
		information { GiveInformationAbout; };
		question { AskForInformation; };
	}
}

socialrules {
	undesirableState humanHolds { HERAKLES.hasInRightHand != NULL; } penalty 5;
	undesirableSequence pickPick { PickObject(R, O); PickObject(H, O); } penalty 4 priority 2;
	effortBalancing { agents JIDO, HERAKLES; weight 2; }
	wastedTime { agents HERAKLES; weight 1; priority 2; }
	intricateLinks { weight 3; };
}

problem {
	tasks { 1: CleanTable(EXP_TABLE); };
	world { BLACK_TAPE.isIn = BLUE_TRASHBIN; };
}
'''

# The published-domain fragment of the brief (tabs, comments, OR followed by ';'), no myself
# needed except for the belief update, with its fact database.
FETCH = r'''
factdatabase {
	define entityType Object;
	define entityType Location;
	define entityAttributes Agent {
		static atom string type;
		dynamic atom Object holding;
		dynamic atom Location isAt;
	}
	define entityAttributes Object {
		dynamic atom Location isAt;
		static atom int size;
	}
	ROBOT = myself;
	KITCHEN = new Location;
	TABLE = new Location;
	CUP = new Object;
	ROBOT.type = "robot";
	ROBOT.isAt = TABLE;
	CUP.isAt = KITCHEN;
	CUP.size = -2;
}
HTN {
	method Fetch(Agent R, Object O) {
		goal { R.holding == O; };
		{
			preconditions { R.type == "robot"; R.holding == NULL; };
			subtasks {
				L = SELECTONCE(Location, { O.isAt == L; });
				1: GotoLocation(R, L);
				2:CheckScan(R,L,O)>1;
				3: Pick(R, O) > 2 > 1;
			};
		}
	}
	action GotoLocation(Agent R, Location L) {
		preconditions { R.isAt != L; };
		effects { R.isAt = L; };
		cost { costFn(1) };
	}
	action CheckScan(Agent R, Location L, Object O) { }
	action Pick(Agent R, Object O) {
		preconditions { OR { R.isAt == O.isAt; } { R.holding.isAt == O.isAt; }; };
		effects { R.holding = O; IF { O.isAt != NULL; } { O.isAt = NULL; }; FORALL(Agent X, { X.isAt == R.isAt; }, { O(X).isAt = O(myself).isAt; }); };
		cost { costFn(1) };
		duration { durationFn(1, 3) };
	}
}
problem { tasks { 1: Fetch(ROBOT, CUP); }; }
'''

SAMPLES = {"clean_table.hatp": CLEAN_TABLE, "fetch.hatp": FETCH}
