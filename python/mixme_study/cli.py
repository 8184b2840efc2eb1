"""The study report's command line: `python3 -m mixme_study report|coverage-check`. Bad input
prints `mixme: error: <message>` and exits with status 2 (`mixme study report` passes it on)."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Optional

from .constants import ALPHA
from .coverage import coverage_lines
from .errors import StudyError
from .write import report


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"mixme: error: {message}", file=sys.stderr)
        sys.exit(2)


def main(argv: Optional[list] = None) -> int:
    parser = _Parser(prog="mixme_study",
                     description="The study report: RESULTS.md (or a scaling report) from "
                                 "recorded study folders.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    rep = sub.add_parser("report", help="rebuild RESULTS.md and its figures")
    rep.add_argument("--results", action="append", required=True,
                     help="a study folder results/<plan> (repeat: e.g. the policy-size plan)")
    rep.add_argument("--out", required=True, help="the Markdown report to write")
    rep.add_argument("--figures", help="folder for the figures (PNG + SVG; default: "
                     "figures/ beside --out)")
    rep.add_argument("--x", default="env_steps", choices=("env_steps", "evaluations"),
                     help="x axis of the learning curves")
    rep.add_argument("--studies", help="folder with <plan>-notes.md and <plan>-deviations.md "
                                       "(default: studies/ beside results/)")
    rep.add_argument("--alpha", type=float, default=ALPHA, help="significance level")
    cov = sub.add_parser("coverage-check", help="simulate the coverage of the report's "
                                                "intervals at 5 and 10 seeds (docs/STUDY.md)")
    cov.add_argument("--reps", type=int, default=2000, help="simulated studies per row")
    args = parser.parse_args(argv)
    if args.command == "coverage-check":
        print("\n".join(coverage_lines(args.reps)))
        return 0
    if not 0 < args.alpha < 1:
        parser.error(f"--alpha must be in (0, 1), not {args.alpha}")
    figures = args.figures or os.path.join(os.path.dirname(args.out), "figures")
    try:
        written = report(args.results, args.out, figures, args.x, args.studies, args.alpha)
    except StudyError as e:
        print(f"mixme: error: {e}", file=sys.stderr)
        return 2
    for path in written.values():
        print(path)
    return 0
