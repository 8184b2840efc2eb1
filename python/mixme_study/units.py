"""A study's units as the report sees them: units.json (written by the C++ study driver:
the plan's expanded units) and each finished unit's summary.json, metrics.csv and
generalise_<p>.csv."""

from __future__ import annotations

import dataclasses
import json
import os
import re
from typing import Any, Iterable, Optional

import numpy as np

from .constants import GENERALISATION_NEEDED, GRADIENT_METHODS, METRICS_NEEDED, SUMMARY_KEYS
from .errors import StudyError
from .groups import group_sort_key


@dataclasses.dataclass
class Unit:
    """One finished unit: robot x method x seed [x variant]."""
    path: str
    summary: dict
    metrics: Any                 # pandas.DataFrame
    generalisation: dict         # perturbation -> DataFrame(multiplier, value)

    @property
    def robot(self) -> str:
        return str(self.summary["robot"])

    @property
    def method(self) -> str:
        return str(self.summary["method"])

    @property
    def variant(self) -> Optional[str]:
        v = self.summary.get("variant")
        return None if v in (None, "") else str(v)

    @property
    def group(self) -> str:
        return unit_group(self.method, self.variant)

    @property
    def seed(self) -> int:
        return int(self.summary["seed"])

    @property
    def agents(self) -> Optional[int]:
        v = self.summary.get("agents")
        return int(v) if v is not None else None

    @property
    def hidden(self) -> Optional[int]:
        v = self.summary.get("hidden")
        if isinstance(v, (list, tuple)):
            v = v[0] if v else None
        return int(v) if v is not None else None

    def core_seconds(self, part: str) -> float:
        v = (self.summary.get("core_seconds") or {}).get(part)
        return float(v) if v is not None else 0.0

    @property
    def unit_id(self) -> str:
        return f"{self.robot}/{self.group}/seed{self.seed}"


def unit_group(method: str, variant: Optional[str]) -> str:
    return f"{method}-{variant}" if variant else method


@dataclasses.dataclass
class Study:
    name: str
    folder: str
    plan: dict
    plan_text: str
    units: list
    expected: list            # unit ids the plan lists
    unfinished: list          # unit folders without summary.json
    generalisation_missing: list  # (unit id, perturbation) the plan asks for but are absent

    @property
    def pending(self) -> list:
        have = {u.unit_id for u in self.units}
        return [e for e in self.expected if e not in have]

    def robots(self) -> list:
        listed = [r for r in plan_robots(self.plan)]
        seen = listed + sorted({u.robot for u in self.units} - set(listed))
        return seen

    def groups(self) -> list:
        found = {u.group for u in self.units}
        listed = [unit_group(m, v) for m in plan_methods(self.plan)
                  for v in (plan_variants(self.plan) or [None])]
        return sorted(set(listed) | found, key=group_sort_key)

    def select(self, robot: Optional[str] = None, group: Optional[str] = None) -> list:
        return sorted([u for u in self.units if (robot is None or u.robot == robot)
                       and (group is None or u.group == group)], key=lambda u: u.seed)

    def agents(self, robot: str) -> Optional[int]:
        # The robot's number of agents is that of its multi-agent units (an SA-ME unit is a
        # team of one); unknown until one of them is finished.
        counts = [u.agents for u in self.units
                  if u.robot == robot and u.agents is not None and u.method != "single"]
        return max(counts) if counts else None

    @property
    def is_policy_size(self) -> bool:
        # the policy-size plan's variants are hidden sizes
        return (bool(plan_variants(self.plan)) or
                len({u.hidden for u in self.units if u.hidden is not None}) >= 2) and \
            not is_scaling_study(self)


UNITS_FORMAT = 1           # the units.json format this report reads
UNITS_KEYS = ("name", "robots", "methods", "variants", "seeds", "units", "plan_text")
UNIT_KEYS = ("id", "robot", "method", "variant", "seed")


# The plan as units.json describes it (study_units.h): lists the C++ parser expanded, and the
# plan's settings as written (every scalar a string).
def plan_robots(plan: dict) -> list:
    return list(plan["robots"])


def plan_methods(plan: dict) -> list:
    return list(plan["methods"])


def plan_variants(plan: dict) -> list:
    return list(plan["variants"])


def plan_seeds(plan: dict) -> list:
    return [int(s) for s in plan["seeds"]]


def plan_perturbations(plan: dict) -> list:
    """The perturbations the report expects a generalise_<p>.csv of: those the plan gives
    multipliers for when it gives any, else all the plan's perturbations. (The first rule is
    the former plan reader's: a plan that sets multipliers for gravity alone, as
    paper-protocol, is read as a gravity-only generalisation.)"""
    given = plan.get("generalisation")
    multipliers = given.get("multipliers") if isinstance(given, dict) else None
    if isinstance(multipliers, dict):
        return [str(p) for p in multipliers]
    return [str(p) for p in plan.get("perturbations") or []]


def read_units_json(folder: str) -> dict:
    """<folder>/units.json, checked: the plan's units as the C++ study driver expanded them."""
    path = os.path.join(folder, "units.json")
    if not os.path.isfile(path):
        raise StudyError(f"results folder lacks units.json (the plan's units; `mixme study "
                         f"run` writes it, and for recorded results `mixme study units --plan "
                         f"studies/<plan>.yaml`): {path}")
    try:
        with open(path) as f:
            plan = json.load(f)
    except json.JSONDecodeError as e:
        raise StudyError(f"{path} is not valid JSON: {e.msg} (line {e.lineno})") from None
    except (OSError, UnicodeDecodeError) as e:
        raise StudyError(f"cannot read {path}: {e}") from None
    if not isinstance(plan, dict):
        raise StudyError(f"{path} is not a JSON object")
    if plan.get("format") != UNITS_FORMAT:
        raise StudyError(f"{path}: format {plan.get('format')!r}, this report reads format "
                         f"{UNITS_FORMAT} (rewrite it with `mixme study units`)")
    missing = [k for k in UNITS_KEYS if k not in plan]
    if missing:
        raise StudyError(f"{path} lacks {', '.join(missing)}")
    for k in ("robots", "methods", "variants", "seeds", "units"):
        if not isinstance(plan[k], list):
            raise StudyError(f"{path}: '{k}' must be a list, not {plan[k]!r}")
    for u in plan["units"]:
        if not isinstance(u, dict) or any(k not in u for k in UNIT_KEYS):
            raise StudyError(f"{path}: a unit lacks one of {', '.join(UNIT_KEYS)}: {u!r}")
    return plan


def expected_units(plan: dict) -> list:
    """The ids of the plan's units, robot-major (robots, methods, variants, seeds in the plan's
    order)."""
    order = [{v: k for k, v in enumerate(plan[key])} for key in ("robots", "methods")]
    variants = {v: k for k, v in enumerate(plan["variants"])}
    seeds = {int(v): k for k, v in enumerate(plan["seeds"])}

    def key(u):
        return (order[0].get(u["robot"], 0), order[1].get(u["method"], 0),
                variants.get(u["variant"], -1), seeds.get(int(u["seed"]), 0))
    return [str(u["id"]) for u in sorted(plan["units"], key=key)]


def _read_csv(path: str, needed: Iterable[str]):
    import pandas as pd
    try:
        frame = pd.read_csv(path)
    except pd.errors.EmptyDataError:
        raise StudyError(f"{path} is empty") from None
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as e:
        raise StudyError(f"{path} is not a readable CSV: {str(e).splitlines()[0]}") from None
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise StudyError(f"{path} lacks columns {', '.join(missing)} "
                         f"(has: {', '.join(map(str, frame.columns))})")
    if frame.empty:
        raise StudyError(f"{path} has no rows")
    numeric = [c for c in needed if c != "perturbation"]
    for c in numeric:
        values = pd.to_numeric(frame[c], errors="coerce")
        bad = values.isna() & frame[c].notna()
        if bad.any() or values.isna().all():
            row = int(np.flatnonzero(bad.to_numpy())[0]) + 2 if bad.any() else 2
            raise StudyError(f"{path}: column '{c}' is not numeric (line {row}: "
                             f"{frame[c].iloc[row - 2]!r})")
        frame[c] = values.astype(float)
    return frame


def read_unit(folder: str, perturbations: Iterable[str]) -> tuple[Unit, list]:
    """A finished unit folder (with summary.json); returns it and the perturbations whose
    generalise_<p>.csv is absent."""
    path = os.path.join(folder, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
    except json.JSONDecodeError as e:
        raise StudyError(f"{path} is not valid JSON: {e.msg} (line {e.lineno})") from None
    except OSError as e:
        raise StudyError(f"cannot read {path}: {e.strerror}") from None
    if not isinstance(summary, dict):
        raise StudyError(f"{path} is not a JSON object")
    missing = [k for k in SUMMARY_KEYS if summary.get(k) is None]
    if missing:
        raise StudyError(f"{path} lacks {', '.join(missing)}")
    for k in ("seed", "qd_score", "coverage", "max_fitness"):
        if not isinstance(summary[k], (int, float)) or isinstance(summary[k], bool):
            raise StudyError(f"{path}: '{k}' must be a number, not {summary[k]!r}")
    metrics_path = os.path.join(folder, "metrics.csv")
    if not os.path.isfile(metrics_path):
        raise StudyError(f"finished unit lacks metrics.csv: {metrics_path}")
    metrics = _read_csv(metrics_path, METRICS_NEEDED)
    generalisation, absent = {}, []
    found = sorted(f for f in os.listdir(folder) if re.fullmatch(r"generalise_\w+\.csv", f))
    for name in found:
        frame = _read_csv(os.path.join(folder, name), GENERALISATION_NEEDED)
        for pert, sub in frame.groupby(frame["perturbation"].astype(str)):
            values = sub["max_median_fitness"].to_numpy(dtype=float)
            generalisation[pert] = {"multiplier": sub["multiplier"].to_numpy(dtype=float),
                                    "value": np.where(np.isfinite(values), values, np.nan)}
    for pert in perturbations:
        if pert not in generalisation:
            absent.append(pert)
    return Unit(folder, summary, metrics, generalisation), absent


def read_study(folder: str) -> Study:
    folder = os.path.normpath(folder)
    if not os.path.isdir(folder):
        raise StudyError(f"results folder not found: {folder}")
    plan = read_units_json(folder)
    name = str(plan["name"] or os.path.basename(folder))
    perturbations = plan_perturbations(plan)
    units, unfinished, gen_missing = [], [], []
    for root, dirs, files in os.walk(folder):
        dirs.sort()
        if not re.fullmatch(r"seed\d+", os.path.basename(root)):
            continue
        dirs[:] = []
        if "summary.json" not in files:
            unfinished.append(os.path.relpath(root, folder))
            continue
        unit, absent = read_unit(root, perturbations)
        rel = os.path.relpath(root, folder).replace(os.sep, "/")
        if rel != unit.unit_id or unit.summary.get("unit", rel) != rel:
            raise StudyError(f"{root}/summary.json describes unit {unit.unit_id}, but the "
                             f"folder is {rel}")
        units.append(unit)
        gen_missing.extend((unit.unit_id, p) for p in absent)
    expected = expected_units(plan)
    if not units and not expected:
        raise StudyError(f"{folder}: no finished units (seed<k>/summary.json) and the plan "
                         f"lists no robots x methods x seeds")
    return Study(name, folder, plan, str(plan["plan_text"]), units, expected, unfinished,
                 gen_missing)


def partition_agents(value) -> Optional[int]:
    """The number of agents of a `partition` setting AxS (A agents of S segments), else
    None."""
    m = re.fullmatch(r"\s*(\d+)\s*x\s*\d+\s*", str(value)) if value is not None else None
    return int(m.group(1)) if m else None


AGENT_KEYS = ("partition", "agents")   # the settings that choose the number of agents


def plan_variant_agents(plan: dict) -> dict:
    """variant -> number of agents, for the plan's variants that set `partition: AxS` (the
    many-agent robots) or `agents: N` (the particle world)."""
    out = {}
    for name, settings in (plan.get("variant_settings") or {}).items():
        if isinstance(settings, dict):
            agents = partition_agents(settings.get("partition"))
            if agents is None and re.fullmatch(r"\s*\d+\s*", str(settings.get("agents", ""))):
                agents = int(settings["agents"])
            if agents is not None:
                out[str(name)] = agents
    return out


def plan_variant_series(plan: dict) -> dict:
    """variant -> the settings it makes besides the number of agents, as "key=value, ..."
    ("" for none): variants of one series differ only in their number of agents."""
    out = {}
    for name, settings in (plan.get("variant_settings") or {}).items():
        rest = settings if isinstance(settings, dict) else {}
        out[str(name)] = ", ".join(f"{k}={rest[k]}" for k in sorted(rest)
                                   if k not in AGENT_KEYS)
    return out


def variant_agents(study: Study) -> dict:
    """variant -> number of agents: from the plan's partition, else from the finished
    multi-agent units of the variant (an SA-ME unit is a team of one)."""
    out = plan_variant_agents(study.plan)
    for u in study.units:
        if u.variant is not None and u.variant not in out and u.method != "single" and \
                u.agents is not None:
            out[u.variant] = u.agents
    return out


def is_scaling_study(study: Study) -> bool:
    """One robot whose variants have at least two different numbers of agents."""
    counts = set(variant_agents(study).values())
    return len(counts) >= 2 and len(set(study.robots())) == 1


def is_gradient_study(study: Study) -> bool:
    """A plan (or finished units) with a gradient-assisted method: pga-mixme, pga-naive or
    pga-single (docs/PGA.md)."""
    methods = set(plan_methods(study.plan)) | {u.method for u in study.units}
    return bool(methods & set(GRADIENT_METHODS))
