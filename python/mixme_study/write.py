"""Which report a set of study folders gets (main, with variant and policy size, scaling, or
gradient), and writing it with its figures."""

from __future__ import annotations

import os
from typing import Optional

from .constants import ALPHA, PLAN_FILE, REPORT
from .errors import StudyError
from .figures import (
    figure_generalisation, figure_learning_curves, figure_policy_size, figure_relative)
from .budget import budget_ratios, figure_budget
from .gradient import report_gradient
from .report import protocol_of, read_notes, render_report
from .scaling import report_scaling
from .units import is_gradient_study, is_scaling_study, read_study


# the source tree: python/mixme_study/ -> python/ -> the repository
SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _studies_dir(results: str, override: Optional[str]) -> Optional[str]:
    if override:
        return override
    # results/<plan> lives in the repository beside studies/
    for candidate in (os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(results))),
                                   "studies"),
                      os.path.join(SOURCE_DIR, "studies")):
        if os.path.isdir(candidate):
            return candidate
    return None


def _notes_texts(studies: list, studies_dir: Optional[str]) -> dict:
    """plan name -> the text of studies/<plan>-notes.md, for the plans that have one."""
    notes = {}
    for s in studies:
        sdir = _studies_dir(s.folder, studies_dir)
        notes_path = os.path.join(sdir, f"{s.name}-notes.md") if sdir else None
        if notes_path and os.path.isfile(notes_path):
            with open(notes_path) as f:
                notes[s.name] = f.read()
    return notes


def report(results: list, out: str, figures_dir: str, x: str = "env_steps",
           studies_dir: Optional[str] = None, alpha: float = ALPHA) -> dict:
    """Reads the study folders, writes figures and the Markdown report; returns the paths."""
    studies = [read_study(r) for r in results]
    # (test, kind, what it is, its short name, its document, figures folder, writer)
    for is_kind, kind, what, short, doc, figures_hint, write in (
            (is_gradient_study, "gradient", "a gradient study (methods pga-*)",
             "a gradient study (methods pga-*)", "docs/PGA.md", "docs/figures/pga",
             report_gradient),
            (is_scaling_study, "scaling", "a scaling study (variants that change the number of "
             "agents)", "a scaling study", "docs/SCALING.md", "docs/figures/scaling",
             report_scaling)):
        alone = [s for s in studies if is_kind(s)]
        if not alone:
            continue
        if len(alone) < len(studies):
            other = next(s for s in studies if not is_kind(s))
            raise StudyError(f"{alone[0].folder}: {what} is reported with other {kind} studies "
                             f"only, not with {other.folder}; give only {kind} plans' --results "
                             f"(or --plan)")
        if os.path.basename(out) == "RESULTS.md":
            # `mixme study report` defaults to --out RESULTS.md, the main study's report
            raise StudyError(f"{alone[0].folder} is {short}: its report does not replace "
                             f"RESULTS.md; give --out {doc} (and --figures {figures_hint})")
        return write(alone if len(alone) > 1 else alone[0], out, figures_dir, x, alpha,
                     _notes_texts(alone, studies_dir))
    mains = [s for s in studies if not s.is_policy_size]
    policies = [s for s in studies if s.is_policy_size]
    # the main study: the one recorded under the paper's evaluation protocol (per-slot reset
    # states), else the first; a second non-policy-size study is the variant
    main_study = next((s for s in mains if protocol_of(s) == "per_slot"),
                      mains[0] if mains else studies[0])
    # a budget point: main's units of some robots with more iterations, nothing else changed
    budget_points = [(s, budget_ratios(s, main_study)) for s in mains if s is not main_study]
    budget_points = [(s, r) for s, r in budget_points if r]
    variant = next((s for s in mains if s is not main_study and
                    not any(s is b for b, _ in budget_points)), None)

    def policy_for(s):
        same = [p for p in policies if protocol_of(p) == protocol_of(s)]
        return same[0] if same else None
    policy = policy_for(main_study) if variant else (policies[0] if policies else None)
    if main_study.is_policy_size and policy is None:
        policy = main_study
    variant_policy = policy_for(variant) if variant else None
    figures = {}
    for name, make in (("learning_curves", lambda: figure_learning_curves(main_study,
                                                                          figures_dir, x)),
                       ("relative_qd", lambda: figure_relative(main_study, figures_dir)),
                       ("generalisation", lambda: figure_generalisation(main_study,
                                                                        figures_dir)),
                       ("policy_size", lambda: figure_policy_size(policy or variant_policy,
                                                                  figures_dir)
                        if (policy or variant_policy) else [])):
        written = make()
        png = next((p for p in written if p.endswith(".png")), None)
        if png:
            figures[name] = png
    for point, ratios in budget_points:
        png = next((p for p in figure_budget(point, main_study, figures_dir, ratios)
                    if p.endswith(".png")), None)
        if png:
            figures[f"budget_{point.name}"] = png

    def notes_of(s):
        sdir = _studies_dir(s.folder, studies_dir)
        notes = read_notes(os.path.join(sdir, f"{s.name}-notes.md")) if sdir else {}
        deviations = None
        if sdir and os.path.isfile(os.path.join(sdir, f"{s.name}-deviations.md")):
            with open(os.path.join(sdir, f"{s.name}-deviations.md")) as f:
                deviations = f.read()
        return notes, deviations
    notes, deviations = notes_of(main_study)
    vnotes, vdeviations = notes_of(variant) if variant else ({}, None)
    plans = " ".join(f"--plan {PLAN_FILE.format(plan=x.name)}" for x in studies)
    command = REPORT.format(plans=plans, out=out, figures=figures_dir)
    text = render_report(main_study, policy, figures, out, command, notes, deviations, alpha,
                         variant, variant_policy, vnotes, vdeviations, budget_points)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as f:
        f.write(text)
    return {"report": out, **figures}
