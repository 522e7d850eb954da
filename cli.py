"""HATP-ASP command line: check, translate, solve, run, compare, render, serve, sweep
(docs/output.md, docs/service.md, docs/sweep.md).

Exit codes: 0 a plan (or a question, for `solve`), 1 no plan, 2 bad input or usage, 3 no
answer at the `run --interactive` prompt (its input ended), 130 interrupted (Ctrl-C).
Errors are printed as `FILE:LINE:COL: error: MESSAGE`, never as a traceback; an option's
error is click's usage error (`Error: Invalid value for ...`), also exit 2.
"""

from __future__ import annotations

# Each command imports what it needs when it runs (translator.validator.validate, render, procedural,
# hddl... are large): every process pays for its imports (bench/startup.py).
import functools
import math
import os
import sys
import time

# --time-limit counts from the process's first line when the process is the command
# (run_and_exit), else from main()'s call (click's test runner, a program calling main()):
# translator/asp/solve/session.py, AspSession's `started`
_STARTED = time.perf_counter()
_COUNT_FROM_IMPORT = [False]      # set by run_and_exit for its one call of main()
from typing import Callable, Optional

import click

from translator.errors import HatpError
from translator.model import Pos
from translator.options import MAX_STEPS, MAX_THREADS, PlanOptions


def _fail_on_input_errors(fn: Callable) -> Callable:
    """Turn the project's positioned errors into `FILE:LINE:COL: error:` and exit code 2."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except HatpError as err:
            click.echo(str(err), err=True)
            sys.exit(2)
    return wrapper


def _load(paths: tuple[str, ...], costs: Optional[str], task: Optional[str]):
    """The scenario's model, its warnings printed; the command's options that name something
    in the domain (--no-rule) are checked against it here, where it first exists."""
    from translator.frontend.load import load_scenario
    domain, warnings = load_scenario(paths, costs=costs, task=task)
    for w in warnings:
        click.echo(str(w), err=True)
    ctx = click.get_current_context(silent=True)
    if ctx is not None:
        _check_rule_names(domain, ctx.params.get("no_rule") or ())
    return domain


def _check_rule_names(domain, names) -> None:
    """`--no-rule NAME` switches off a rule the domain declares; any other name (a typo,
    another letter case: names are case-sensitive) would leave every rule on unnoticed."""
    declared = [rule.name for rule in domain.social_rules]
    for name in names:
        if name in declared:
            continue
        if not declared:
            raise click.BadParameter(f"{name!r}: the domain declares no social rules.",
                                     param_hint="'--no-rule'")
        close = [d for d in declared if d.lower() == name.lower()]
        hint = f" (names are case-sensitive: did you mean {close[0]!r}?)" if close else ""
        raise click.BadParameter(f"{name!r} is not a social rule of the domain{hint}; it "
                                 f"declares: {', '.join(declared)}.", param_hint="'--no-rule'")


# Exit codes of their own (the others: 0 a plan, 1 no plan, 2 bad input or usage)
EXIT_NO_ANSWER = 3          # run --interactive: the input ended at the prompt
EXIT_INTERRUPTED = 130      # Ctrl-C: 128 + SIGINT's number, as shells report it


# Progress lines (translator/progress.py): with --progress from the start; by default only
# when stderr is a terminal, and once the run has lasted this long, so quick runs stay quiet
PROGRESS_AFTER = 1.0


def _options(max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry,
             progress=False, no_reduction=False) -> PlanOptions:
    if progress is None:
        progress = PROGRESS_AFTER if sys.stderr.isatty() else None
    else:
        progress = 0.0 if progress else None
    return PlanOptions(max_steps=max_steps, max_depth=max_depth, time_limit=time_limit,
                       threads=threads, first=first, disabled_rules=frozenset(no_rule),
                       symmetry=not no_symmetry, reduction=not no_reduction, progress=progress)


# What the process built and never frees: run_and_exit ends it with os._exit, and the
# operating system takes the memory back at once. Dropped at the end of the planner's call,
# the ASP session would free its ground program before the plan is printed: 9 ms of
# clean_table_7's 0.29 s, 0.18 s of the 16-tape clean-table's 3.4 s.
_RETAINED: list = []


def _planner(name: str):
    if name == "asp":
        from translator.asp.solve import AspSession

        def solve(domain, options):
            session = AspSession(domain, options, started=_STARTED)
            _RETAINED.append(session)
            return session.solve()
    else:
        from translator.procedural import solve
    return solve


scenario_args = [
    click.argument("paths", nargs=-1, required=True, type=click.Path()),
    click.option("--task", help='Root task instead of the problem block, e.g. "Bring(TAPE, HUMAN)".'),
    click.option("--costs", type=click.Path(), help="Python file with the cost and duration functions."),
]


class _Seconds(click.FloatRange):
    """A time limit: a finite number of seconds above 0 (click's FloatRange lets nan and inf
    through, since no comparison with nan is true)."""
    name = "seconds"

    def __init__(self) -> None:
        super().__init__(min=0, min_open=True)

    def convert(self, value, param, ctx):
        seconds = super().convert(value, param, ctx)
        if not math.isfinite(seconds):
            self.fail(f"{seconds} is not a finite number of seconds.", param, ctx)
        return seconds


plan_args = [
    click.option("--max-steps", type=click.IntRange(1, MAX_STEPS), default=64, show_default=True,
                 help="Bound on sequential actions (communication included)."),
    click.option("--max-depth", type=click.IntRange(1, MAX_STEPS), default=None,
                 help="Bound on decomposition depth (default: --max-steps)."),
    click.option("--time-limit", type=_Seconds(), default=None,
                 help="Seconds, a finite number (default: none); then report the best plan "
                      "found so far, or NO_PLAN if there is none yet (optimal: false: not proven)."),
    click.option("--threads", type=click.IntRange(1, MAX_THREADS), default=1, show_default=True,
                 help=f"clingo solver threads, at most {MAX_THREADS} (from the 15th on, clasp's "
                      "portfolio searches with lookahead, which the planner's heuristic "
                      "cannot use); the procedural planner uses one."),
    click.option("--first", is_flag=True, help="Stop at the first plan (no optimality proof)."),
    click.option("--no-rule", multiple=True,
                 help="Switch a social rule off by its name in the domain (case-sensitive; "
                      "repeatable). A name the domain does not declare is an error."),
    click.option("--no-symmetry", is_flag=True,
                 help="Try every renaming of interchangeable objects (HDDL; docs/hddl.md)."),
    click.option("--no-reduction", is_flag=True,
                 help="Search every order of commuting sibling subtasks, not one of each class "
                      "(docs/semantics.md, S25)."),
]
# for the commands that plan: how the search is going, on stderr
progress_args = [
    click.option("--progress/--no-progress", default=None,
                 help="Report the search on stderr as it goes: each horizon's result, each "
                      "better plan, and after 5 s without news a line saying it is still searching. "
                      "Default: only when stderr is a terminal, and once the run has lasted "
                      "1 s. With --time-limit each better plan is reported in any case."),
]


def _with(options):
    def deco(fn):
        for opt in reversed(options):
            fn = opt(fn)
        return fn
    return deco


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
def main() -> None:
    """HATP-ASP: human-aware HTN planning with belief management, solved with clingo.

    A SCENARIO is a HATP file (factdatabase, HTN, optional socialrules and problem blocks), or
    an HDDL domain and problem pair. The format is told by the content, not the extension.

    \b
    Exit codes:
      0    a plan (or a question, for solve); validate: the plan is valid
      1    no plan; validate: the plan is not valid; compare: the planners disagree
      2    bad input (FILE:LINE:COL: error: MESSAGE) or a bad option
      3    run --interactive: the input ended at the prompt, no answer
      130  interrupted (Ctrl-C)
    """
    global _STARTED
    if not _COUNT_FROM_IMPORT[0]:
        _STARTED = time.perf_counter()
    _COUNT_FROM_IMPORT[0] = False


@main.command()
@_with(scenario_args)
@_fail_on_input_errors
def check(paths, task, costs):
    """Parse and validate a scenario; print a summary of it."""
    from translator.presentation.summary import summary
    domain = _load(paths, costs, task)
    click.echo(summary(domain))


@main.command()
@_with(scenario_args + plan_args)
@_fail_on_input_errors
def translate(paths, task, costs, max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry, no_reduction):
    """Print the clingo program (facts and encodings) for a scenario."""
    from translator.asp.solve import program_text
    domain = _load(paths, costs, task)
    click.echo(program_text(domain, _options(max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry, no_reduction=no_reduction)))


@main.command()
@_with(scenario_args + plan_args + progress_args)
@click.option("--planner", type=click.Choice(["asp", "procedural"]), default="asp", show_default=True)
@click.option("--format", "fmt", type=click.Choice(["text", "json", "hddl"]), default="text", show_default=True)
@click.option("--contingent", is_flag=True,
              help="Where the optimal result is a question, plan every answer (a tree, "
                   "docs/output.md); exit 1 if every leaf is NO_PLAN.")
@click.option("--max-questions", type=click.IntRange(1, 10), default=None,
              help="With --contingent: questions on the way from the root, at most "
                   "(1..10, default 3); a branch that would ask more is a QUESTION leaf.")
@_fail_on_input_errors
def solve(paths, task, costs, max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry, no_reduction, progress,
          planner, fmt, contingent, max_questions):
    """Plan once. Exit 0 with a plan or a question, 1 with no plan."""
    if contingent:
        _check_contingent(first, fmt)
    elif max_questions is not None:
        raise click.BadParameter("needs --contingent.", param_hint="'--max-questions'")
    domain = _load(paths, costs, task)
    if contingent:
        _solve_contingent(domain, planner, _options(max_steps, max_depth, time_limit, threads, first,
                                                    no_rule, no_symmetry, progress,
                                                    no_reduction=no_reduction),
                          max_questions, fmt)
    result = _planner(planner)(domain, _options(max_steps, max_depth, time_limit, threads, first, no_rule,
                                                no_symmetry, progress, no_reduction=no_reduction))
    _print(domain, result, fmt)
    sys.exit(0 if result.report in ("OK", "QUESTION") else 1)


def _check_contingent(first: bool, fmt: str) -> None:
    """--contingent plans where the optimal result is a question: --first proves no optimum,
    and a tree is no IPC plan."""
    if first:
        raise click.UsageError("--contingent plans where the optimal result is a question; "
                               "--first gives a first result, not the optimal one: use one of them.")
    if fmt == "hddl":
        raise click.BadParameter("a contingent tree has no HDDL form: use text or json.",
                                 param_hint="'--format'")


def _solve_contingent(domain, planner: str, options, max_questions, fmt: str) -> None:
    from translator.contingent import MAX_QUESTIONS_DEFAULT, has_plan, plan_tree, tree_json
    from translator.driver import _session
    from translator.plan import PlanResult
    if planner == "asp":
        from translator.asp.solve import AspSession
        session = AspSession(domain, options, started=_STARTED)
        _RETAINED.append(session)
    else:
        session = _session(domain, planner, options)
    tree = plan_tree(domain, planner, options,
                     MAX_QUESTIONS_DEFAULT if max_questions is None else max_questions,
                     session=session)
    if isinstance(tree, PlanResult):
        _print(domain, tree, fmt)
    elif fmt == "json":
        import json
        click.echo(json.dumps(tree_json(tree), indent=2))
    else:
        from translator.presentation.output import contingent_text
        click.echo(contingent_text(domain, tree))
    sys.exit(0 if has_plan(tree) else 1)


@main.command()
@_with(scenario_args + plan_args + progress_args)
@click.option("--planner", type=click.Choice(["asp", "procedural"]), default="asp", show_default=True)
@click.option("--format", "fmt", type=click.Choice(["text", "json", "hddl"]), default="text", show_default=True)
@click.option("--interactive", is_flag=True, help="Answer questions at a prompt instead of from the world block.")
@click.option("--max-rounds", type=click.IntRange(min=1), default=10, show_default=True,
              help="Stop after this many planning rounds, at least 1.")
@_fail_on_input_errors
def run(paths, task, costs, max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry, no_reduction, progress,
        planner, fmt, interactive, max_rounds):
    """Plan, ask, re-plan until a complete plan or no plan; every round is reported."""
    from translator.driver import NoAnswer, run_rounds
    domain = _load(paths, costs, task)
    opts = _options(max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry, progress, no_reduction=no_reduction)
    try:
        result = run_rounds(domain, planner, opts, interactive=interactive, max_rounds=max_rounds,
                            echo=(lambda s: click.echo(s, err=True)) if fmt == "json" else click.echo,
                            retain=_RETAINED.append)
    except NoAnswer as err:
        click.echo("", nl=True)                 # end the prompt's line
        click.echo(f"error: {err}", err=True)
        sys.exit(EXIT_NO_ANSWER)
    _print(domain, result, fmt)
    sys.exit(0 if result.report == "OK" else 1)


@main.command()
@_with(scenario_args + plan_args)
@click.option("--plan", "plan_file", required=True, type=click.Path(),
              help="A plan as written by `solve --format json`.")
@_fail_on_input_errors
def validate(paths, task, costs, max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry, no_reduction, plan_file):
    """Replay a JSON plan against the scenario; exit 0 if it is valid, 1 if not."""
    from translator.plan import read_plan_file
    from translator.validator.plan_json import result_from_json
    from translator.validator.validate import validate as replay
    domain = _load(paths, costs, task)
    plan = read_plan_file(plan_file)
    problems = replay(domain, result_from_json(domain, plan.data, plan.pos),
                      _options(max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry,
                               no_reduction=no_reduction))
    for problem in problems:
        click.echo(problem)
    click.echo("valid" if not problems else f"{len(problems)} problem(s)")
    sys.exit(0 if not problems else 1)


@main.command()
@_with(scenario_args + plan_args + progress_args)
@_fail_on_input_errors
def compare(paths, task, costs, max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry, no_reduction, progress):
    """Run both planners on one scenario: plans, objectives, times, and whether they agree."""
    from translator.validator.compare import compare_planners
    domain = _load(paths, costs, task)
    text, agree = compare_planners(domain, _options(max_steps, max_depth, time_limit, threads, first, no_rule,
                                                    no_symmetry, progress, no_reduction=no_reduction))
    click.echo(text)
    sys.exit(0 if agree else 1)


@main.command()
@_with(scenario_args + plan_args + progress_args)
@click.option("-o", "--output", required=True, type=click.Path(), help="plan.svg or plan.html")
@click.option("--planner", type=click.Choice(["asp", "procedural"]), default="asp", show_default=True)
@click.option("--contingent", is_flag=True,
              help="Where the optimal result is a question, draw the plan of every answer "
                   "(HTML: one foldable lane set per branch).")
@click.option("--max-questions", type=click.IntRange(1, 10), default=None,
              help="With --contingent: questions on the way from the root, at most (default 3).")
@_fail_on_input_errors
def render(paths, task, costs, max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry, no_reduction, progress,
           output, planner, contingent, max_questions):
    """Draw the agents' streams on a time axis (SVG, or HTML with the decomposition tree)."""
    from translator.presentation.render import check_output, render_contingent_file, render_file
    if contingent:
        _check_contingent(first, "html")
        if not output.lower().endswith((".html", ".htm")):
            raise click.BadParameter("a contingent plan is drawn as an HTML page: end the file "
                                     "name with .html.", param_hint="'--output'")
    elif max_questions is not None:
        raise click.BadParameter("needs --contingent.", param_hint="'--max-questions'")
    domain = _load(paths, costs, task)
    check_output(output)
    options = _options(max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry,
                       progress, no_reduction=no_reduction)
    if contingent:
        from translator.contingent import MAX_QUESTIONS_DEFAULT, plan_tree
        from translator.plan import PlanResult
        tree = plan_tree(domain, planner, options,
                         MAX_QUESTIONS_DEFAULT if max_questions is None else max_questions)
        if isinstance(tree, PlanResult):
            render_file(domain, tree, output)
        else:
            render_contingent_file(domain, tree, output)
    else:
        render_file(domain, _planner(planner)(domain, options), output)
    click.echo(f"wrote {output}")


@main.command()
@click.argument("paths", nargs=-1, required=True, metavar="DOMAIN...", type=click.Path())
@click.option("--costs", multiple=True, metavar="DOMAIN=FILE",
              help="The cost functions of a domain, by its name (repeatable).")
@click.option("--name", "names", multiple=True, metavar="NAME",
              help="The domains' names, in the order given (default: each file's stem; an "
                   "HDDL pair: the problem's).")
@click.option("--host", default="127.0.0.1", show_default=True,
              help="The address to listen on (the default: this machine only).")
@click.option("--port", type=click.IntRange(0, 65535), default=8034, show_default=True,
              help="The port (0: any free port, printed at start).")
@click.option("--workers", type=click.IntRange(1, 64), default=2, show_default=True,
              help="Planning worker processes, each with its own warm programs.")
@click.option("--max-time-limit", type=_Seconds(), default=60.0, show_default=True,
              help="The longest search a request may ask for, and the limit of one that asks none.")
@click.option("--cache", "cache_size", type=click.IntRange(1, 4096), default=32, show_default=True,
              help="Warm programs kept per worker, the least recently used dropped first.")
@click.option("--max-request-bytes", type=click.IntRange(256, 1 << 30), default=1 << 20,
              show_default=True, help="The largest request body accepted (413 above).")
@_fail_on_input_errors
def serve(paths, costs, names, host, port, workers, max_time_limit, cache_size, max_request_bytes):
    """Serve planning over HTTP (docs/service.md): POST /plan, POST /answer, GET /health,
    GET /domains, the OpenAPI description at /openapi.json. Each DOMAIN is a HATP file, or an
    HDDL domain file followed by its problem file; each is loaded, checked and ground at
    start. SIGTERM stops it after the responses in flight."""
    from translator.frontend.load import is_hddl, load_scenario, read_source
    try:
        from translator.service.app import ServeError, domain_info, serve as run_server
    except ModuleNotFoundError as err:
        if err.name not in ("fastapi", "uvicorn", "pydantic", "starlette"):
            raise
        raise click.UsageError(f"serve needs the 'serve' extra ({err.name} is not installed): "
                               f"python3 -m pip install 'hatp-asp[serve]'") from None
    groups: list[tuple[str, ...]] = []
    rest = list(paths)
    while rest:
        n = 2 if is_hddl(read_source(rest[0])) else 1
        if len(rest) < n:
            raise HatpError(Pos(rest[0], 1, 1), "an HDDL domain needs its problem file after it")
        groups.append(tuple(rest[:n]))
        rest = rest[n:]
    if names and len(names) != len(groups):
        raise click.BadParameter(f"{len(names)} name(s) for {len(groups)} domain(s)",
                                 param_hint="'--name'")
    default = [os.path.splitext(os.path.basename(g[-1]))[0] for g in groups]
    names = list(names) or default
    cost_files: dict[str, str] = {}
    for item in costs:
        name, sep, file = item.partition("=")
        if not sep or name not in names:
            raise click.BadParameter(f"{item!r}: expected DOMAIN=FILE with DOMAIN one of "
                                     f"{', '.join(names)}", param_hint="'--costs'")
        cost_files[name] = file
    domains, info = {}, []
    for name, group in zip(names, groups):
        if name in domains:
            raise click.BadParameter(f"two domains are named {name!r}: name them with --name",
                                     param_hint="'--name'")
        domain, warnings = load_scenario(group, costs=cost_files.get(name))
        for w in warnings:
            click.echo(str(w), err=True)
        domains[name] = (group, cost_files.get(name))
        info.append(domain_info(name, domain))
    try:
        run_server(domains, host, port, workers, max_time_limit, cache_size, max_request_bytes,
                   info, echo=lambda s: click.echo(s, err=True))
    except ServeError as err:           # the address is taken, or a worker could not start
        failed = click.ClickException(str(err))
        failed.exit_code = 2
        raise failed from None


@main.command()
@_with(scenario_args + plan_args)
@click.option("--vary", "vary", required=True, type=click.Path(),
              help="The varied beliefs and their alternatives (docs/sweep.md), e.g. "
                   "'BLACK_TAPE(HERAKLES).isIn = unknown | BLUE_TRASHBIN | known;'.")
@click.option("--planner", type=click.Choice(["asp", "procedural", "both"]), default="asp",
              show_default=True, help="both: each configuration with each planner, and the "
                                      "configurations on which they disagree (exit 1 if any).")
@click.option("--run", "run_rounds_", is_flag=True,
              help="Plan, ask, re-plan (answers from the world block) instead of one round.")
@click.option("--max-rounds", type=click.IntRange(min=1), default=10, show_default=True,
              help="With --run: stop after this many planning rounds.")
@click.option("--sample", type=click.IntRange(min=1), default=None,
              help="Plan N configurations drawn at random (with --seed) instead of every one.")
@click.option("--seed", type=int, default=0, show_default=True, help="The seed of --sample.")
@click.option("--jobs", type=click.IntRange(min=1), default=1, show_default=True,
              help="Local worker processes; with '--dask local', its number of workers.")
@click.option("--dask", "dask_address", default=None,
              help="A Dask scheduler's address (tcp://HOST:PORT), or 'local' for a LocalCluster "
                   "of --jobs worker processes (default: one per core).")
@click.option("--chunk", type=click.IntRange(min=1), default=None,
              help="Configurations per task (default: about eight tasks per worker, at most 32).")
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Directory for results.csv, results.parquet (with pyarrow), summary.txt and "
                   "the plots (PNG and SVG).")
@_fail_on_input_errors
def sweep(paths, task, costs, max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry,
          no_reduction, vary, planner, run_rounds_, max_rounds, sample, seed, jobs, dask_address, chunk, out):
    """Plan every configuration of varied beliefs (or a sample): a table, a summary, plots."""
    from translator.sweep.command import sweep as run_sweep
    from translator.sweep.engine import EngineError
    domain = _load(paths, costs, task)
    opts = _options(max_steps, max_depth, time_limit, threads, first, no_rule, no_symmetry,
                    no_reduction=no_reduction)
    try:
        code = run_sweep(domain, paths, costs, task, vary, opts, planner, run_rounds_, max_rounds,
                         sample, seed, jobs, dask_address, chunk, out, click.echo)
    except EngineError as err:
        raise click.BadParameter(str(err), param_hint="'--dask'") from None
    sys.exit(code)


def _print(domain, result, fmt: str) -> None:
    from translator.presentation import output
    from translator.plan import to_json
    if fmt == "json":
        import json
        click.echo(json.dumps(to_json(result), indent=2))
    elif fmt == "hddl":
        click.echo(output.hddl_plan(domain, result))
    else:
        click.echo(output.text(domain, result))


def _interrupted() -> None:
    """End the process at once: one line on stderr, exit 130 (128 + SIGINT, as shells do)."""
    os.write(2, b"interrupted\n")
    os._exit(EXIT_INTERRUPTED)


def _take_sigint() -> None:
    """Make Ctrl-C end the process with `_interrupted`, wherever it comes.

    Python's own handling raises KeyboardInterrupt in the main thread, and only when that
    thread next runs Python code: during a clingo solve that is when the solve returns (a
    long solve went on for 50 s after Ctrl-C), and raised inside one of clingo's callbacks it
    makes clingo print "going to terminate" and exit 1. So SIGINT is blocked here, before
    any other thread exists (clingo's solver threads inherit the mask), and one thread waits
    for it with sigwait, which returns at once while the main thread is inside clingo. A
    KeyboardInterrupt that code raises itself (a --costs module) is then not mistaken for
    Ctrl-C. Where SIGINT is ignored (a background job), it stays ignored."""
    import signal
    import threading
    if (signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            or threading.current_thread() is not threading.main_thread()):
        return                      # signals are the main thread's to handle
    if not hasattr(signal, "pthread_sigmask"):      # no POSIX threads' signal masks
        signal.signal(signal.SIGINT, lambda _signum, _frame: _interrupted())
        return

    def wait() -> None:
        signal.sigwait({signal.SIGINT})
        _interrupted()

    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    threading.Thread(target=wait, name="sigint", daemon=True).start()


def run_and_exit() -> None:
    """Run the command line and end the process without freeing what it built. A large ground
    program takes seconds to free (Childsnack p04: 1.9 s between the plan printed and the
    process gone), which the operating system does at once. Output is
    flushed first; the exit code is click's. Ctrl-C ends the process with exit 130
    (`_take_sigint`)."""
    _take_sigint()
    _COUNT_FROM_IMPORT[0] = True
    try:
        main()
        code = 0
    except SystemExit as done:
        if done.code is None or isinstance(done.code, int):
            code = done.code or 0
        else:                       # sys.exit("message"): printed, exit code 1
            print(done.code, file=sys.stderr)
            code = 1
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except BrokenPipeError:         # the reader went away (| head): nothing left to say
        pass
    os._exit(code)


if __name__ == "__main__":
    run_and_exit()
