"""The ``sloshpin`` command: run scenario files and the bundled demos.

Exit codes: 0 the run completed; 1 the run broke down (everything computed up to then is
still written); 2 bad input (a message naming the file, key and allowed range, no
traceback); 130 interrupted.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import __version__
from .demos import demo_description, demo_names, demo_path
from .result import Result
from .scenario import Scenario, load_scenario, run
from .tank import InputError

EXIT_OK, EXIT_BREAKDOWN, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``sloshpin`` command."""
    parser = argparse.ArgumentParser(
        prog="sloshpin",
        description="Nonlinear 2D sloshing in a rectangular tank, moved by a prescribed "
                    "motion or carried by a URDF structure whose motion is computed with "
                    "the liquid's (potential-flow BEM after Ortiz & Barhorst).",
        epilog="Exit status: 0 completed, 1 the run broke down (results up to then are "
               "written), 2 bad input.")
    parser.add_argument("--version", action="version", version=f"sloshpin {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p_run = sub.add_parser("run", help="run a scenario file",
                           description="Run a scenario file; write DIR/result.npz, "
                                       "DIR/summary.json, PNG plots and, on request, "
                                       "DIR/animation.html.")
    p_run.add_argument("scenario", metavar="SCENARIO.toml", help="the scenario file")
    _add_output_options(p_run)
    p_run.set_defaults(subparser=p_run)  # for usage errors that show this command's usage

    p_demo = sub.add_parser("demo", help="run a bundled demo",
                            description="Run a bundled demo scenario (the same as "
                                        "`sloshpin run` on its file).")
    p_demo.add_argument("name", nargs="?", metavar="NAME", help="the demo to run")
    p_demo.add_argument("--list", action="store_true", help="list the demos and exit")
    _add_output_options(p_demo)
    p_demo.set_defaults(subparser=p_demo)
    return parser


def _add_output_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", metavar="DIR", type=Path,
                   help="output folder (created; existing result files are overwritten)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar and no final line (errors are still printed)")
    p.add_argument("--no-plots", action="store_true",
                   help="do not write PNG plots, whatever [output] plots says")
    p.add_argument("--html", action="store_true",
                   help="also write DIR/animation.html, a self-contained animation that "
                        "opens offline in any browser (as [output] html = true)")
    p.add_argument("--light", action="store_true",
                   help="with --html: a lighter file (collision meshes drawn, at most "
                        "25 frames per second), as [output] html_light = true")


def main(argv: list[str] | None = None) -> int:
    """Run the command line ``argv`` (default: ``sys.argv[1:]``); returns the exit status."""
    args = build_parser().parse_args(argv)
    if args.command == "demo" and args.list:
        _list_demos()
        return EXIT_OK
    if args.command == "demo" and args.name is None:
        args.subparser.error("give the NAME of a demo, or --list to see them")
    if args.out is None:
        args.subparser.error("the output folder is required: --out DIR")
    try:
        path = demo_path(args.name) if args.command == "demo" else Path(args.scenario)
        scenario = load_scenario(path)
        out = scenario.output
        html = args.html or args.light or out.html
        return _run(scenario, args.out, quiet=args.quiet, plots=not args.no_plots,
                    html=html, light=args.light or out.html_light)
    except InputError as e:
        return _fail(str(e), EXIT_INPUT)
    except KeyboardInterrupt:
        return _fail("interrupted", EXIT_INTERRUPTED)


def _list_demos() -> None:
    for name in demo_names():
        print(f"{name:12s} {demo_description(name)}")


def _run(scenario: Scenario, out: Path, quiet: bool, plots: bool, html: bool = False,
         light: bool = False) -> int:
    """Run, save, plot, animate and report; returns the exit status."""
    _check_writable(out)
    # a progress bar only where someone watches: not in logs or pipes
    result = run(scenario, progress=not quiet and sys.stderr.isatty())
    try:
        result.save(out)
        if plots and scenario.output.plots:
            result.plot(out)
        if html:
            result.to_html(out / "animation.html", light=light)
    except OSError as e:
        return _fail(f"cannot write the results to {out}: {e.strerror or e}", EXIT_INPUT)
    if result.status == "breakdown":
        print(f"sloshpin: the run broke down: {result.message}", file=sys.stderr)
        print(f"sloshpin: the results up to t = {result.summary['simulated_time']:.4f} s "
              f"are written to {out}", file=sys.stderr)
    if not quiet:
        print(_final_line(result, out))
    return EXIT_BREAKDOWN if result.status == "breakdown" else EXIT_OK


def _check_writable(out: Path) -> None:
    # fail before the run, not after minutes of computing
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise InputError(f"--out {out}: cannot create the output folder: "
                         f"{e.strerror or e}") from None


def _final_line(result: Result, out: Path) -> str:
    s = result.summary
    return (f"{result.status}: {s['simulated_time']:.3f} s simulated in {s['wall_time']:.2f} s "
            f"wall time ({s['real_time_factor']:.2f}x real time); results in {out}")


def _fail(message: str, code: int) -> int:
    print(f"sloshpin: error: {message}", file=sys.stderr)
    return code


if __name__ == "__main__":
    raise SystemExit(main())
