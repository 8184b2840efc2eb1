#!/usr/bin/python3
"""The committed reports rebuild byte for byte from the committed results/ alone (issue 20's
"done when"): RESULTS.md, docs/SCALING.md and docs/PGA.md are each rewritten by the command
their first lines name, into this test's own temporary folder (the same relative paths, so
the figure links and the printed command are the same), and the Markdown and every figure
file it writes (PNG, SVG, JSON) must equal the repository's, byte for byte. Reads the
repository's results/ and studies/, writes only into its pytest tmp_path. Run with Debian's
python:

    PYTHONPATH=python /usr/bin/python3 -m pytest -q -p no:cacheprovider \
        tests/study/test_committed_reports.py
"""

import contextlib
import filecmp
import io
import os
import re
import shlex

import pytest

from mixme_study.cli import main

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COMMAND = re.compile(r"Generated from the recorded files alone by `(mixme study report [^`]+)`")


def report_command(doc: str) -> list:
    """The `mixme study report` arguments the committed document names."""
    with open(os.path.join(SOURCE, doc)) as f:
        m = COMMAND.search(f.read())
    assert m, f"{doc} names no `mixme study report ...` command"
    return shlex.split(m.group(1))[3:]


def rebuilt(doc: str, tmp: str) -> tuple:
    """(out, figures): the report rebuilt into tmp with the committed command's paths, its
    --plan arguments read from the repository's results/<plan>."""
    args = report_command(doc)
    plans = [args[i + 1] for i, a in enumerate(args) if a == "--plan"]
    out = args[args.index("--out") + 1]
    figures = args[args.index("--figures") + 1]
    assert out == doc, f"{doc} names --out {out}"
    results = [os.path.join(SOURCE, "results", os.path.splitext(os.path.basename(p))[0])
               for p in plans]
    argv = ["report", *[x for r in results for x in ("--results", r)], "--out", out,
            "--figures", figures, "--studies", os.path.join(SOURCE, "studies")]
    cwd = os.getcwd()
    os.chdir(tmp)
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(argv)
    finally:
        os.chdir(cwd)
    assert code == 0, err.getvalue()
    return out, figures


def assert_same(doc: str, tmp: str) -> None:
    out, figures = rebuilt(doc, tmp)
    with open(os.path.join(SOURCE, doc)) as f:
        committed = f.read()
    with open(os.path.join(tmp, out)) as f:
        fresh = f.read()
    if fresh != committed:
        a, b = committed.splitlines(), fresh.splitlines()
        first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        pytest.fail(f"{doc} differs from its rebuild at line {first + 1}:\n"
                    f"committed: {a[first] if first < len(a) else '(end)'}\n"
                    f"rebuilt:   {b[first] if first < len(b) else '(end)'}\n"
                    f"(rebuild it: {' '.join(['mixme study report'] + report_command(doc))})")
    fresh_dir, committed_dir = os.path.join(tmp, figures), os.path.join(SOURCE, figures)
    written, committed_files = files_under(fresh_dir), files_under(committed_dir)
    unknown = sorted(written - committed_files)
    assert not unknown, f"the rebuild writes figure files not committed: {unknown}"
    missing = sorted(committed_files - written)
    differ = sorted(name for name in written
                    if not filecmp.cmp(os.path.join(fresh_dir, name),
                                       os.path.join(committed_dir, name), shallow=False))
    assert not differ, f"figures differ from the committed {figures}/: {differ}"
    # every committed figure file of the report is one the rebuild writes (none stale)
    assert not missing, f"committed figure files the rebuild does not write: {missing}"


def files_under(folder: str) -> set:
    """Paths of the files under folder, relative to it (empty if it does not exist)."""
    out = set()
    for root, _, files in os.walk(folder):
        out |= {os.path.relpath(os.path.join(root, f), folder) for f in files}
    return out


class TestCommittedResults:
    def test_results_md_rebuilds_byte_for_byte(self, tmp_path):
        assert_same("RESULTS.md", str(tmp_path))


class TestCommittedScaling:
    def test_scaling_md_rebuilds_byte_for_byte(self, tmp_path):
        assert_same("docs/SCALING.md", str(tmp_path))


class TestCommittedGradient:
    def test_pga_md_rebuilds_byte_for_byte(self, tmp_path):
        assert_same("docs/PGA.md", str(tmp_path))
