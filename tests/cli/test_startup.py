"""The per-process shortcut (lazy imports) changes nothing that can be seen:
`cli.py solve` with the ASP planner imports none of the modules it does not need.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_solve_imports_only_what_it_needs():
    # cli.py's __main__ ends the process at once (run_and_exit): call its main() instead
    code = ("import runpy, sys\n"
            "sys.argv = ['cli.py', 'solve', 'scenarios/clean_table_6_1.hatp']\n"
            "cli = runpy.run_path('cli.py', run_name='cli')\n"
            "try:\n"
            "    cli['main']()\n"
            "except SystemExit:\n"
            "    pass\n"
            "print(' '.join(sorted(m for m in sys.modules)), file=sys.stderr)\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True)
    loaded = set(out.stderr.split())
    for unneeded in ("translator.validator.validate", "translator.presentation.render", "translator.procedural",
                     "translator.frontend.hddl", "translator.frontend.printer", "translator.presentation.summary",
                     "translator.validator.compare", "translator.driver", "hypothesis"):
        assert unneeded not in loaded, unneeded


def test_lark_is_imported_without_the_regex_module_which_stays_importable():
    # translator/frontend/lark_import.py: lark would import `regex` (10 ms) whenever it is installed
    import importlib.util
    if importlib.util.find_spec("regex") is None:
        import pytest
        pytest.skip("the regex module is not installed here")
    code = ("import sys, translator.frontend.parser, translator.frontend.hddl, lark.utils\n"
            "print('regex' in sys.modules, lark.utils._has_regex)\n"
            "import regex\n"
            "print(regex.__name__)\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True)
    assert out.stdout.split() == ["False", "False", "regex"]
