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

from .constants import GENERALISATION_NEEDED, METRICS_NEEDED, PERTURBATIONS, SUMMARY_KEYS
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


def _names(value, what: str, plan_path: str) -> list:
    """A plan list of names: a list of strings, a list of mappings with a name, or a mapping
    name -> settings."""
    if value is None:
        return []
    if isinstance(value, dict):
        return [str(k) for k in value]
    if isinstance(value, (list, tuple)):
        out = []
        for item in value:
            if isinstance(item, dict):
                name = next((item[k] for k in ("name", "robot", "method", "variant", "id")
                             if k in item), None)
                if name is None:
                    raise StudyError(f"{plan_path}: an entry of '{what}' has no name: {item}")
                out.append(str(name))
            else:
                out.append(str(item))
        return out
    if isinstance(value, str):
        return [s.strip() for s in value.split(",") if s.strip()]
    raise StudyError(f"{plan_path}: '{what}' must be a list or mapping, not {value!r}")


def plan_robots(plan: dict) -> list:
    return _names(plan.get("robots"), "robots", plan.get("_path", "plan.yaml"))


def plan_methods(plan: dict) -> list:
    return _names(plan.get("methods"), "methods", plan.get("_path", "plan.yaml"))


def plan_variants(plan: dict) -> list:
    return _names(plan.get("variants"), "variants", plan.get("_path", "plan.yaml"))


def plan_seeds(plan: dict) -> list:
    value = plan.get("seeds")
    path = plan.get("_path", "plan.yaml")
    if value is None:
        return []
    if isinstance(value, bool):
        raise StudyError(f"{path}: 'seeds' must be a count, a list or a range 'a-b'")
    if isinstance(value, int):
        return list(range(1, value + 1))
    if isinstance(value, (list, tuple)):
        try:
            return [int(s) for s in value]
        except (TypeError, ValueError):
            raise StudyError(f"{path}: 'seeds' must list integers, not {value!r}") from None
    if isinstance(value, str):
        out = []
        for part in value.split(","):
            part = part.strip()
            m = re.fullmatch(r"(\d+)\s*-\s*(\d+)", part)
            if m:
                out.extend(range(int(m.group(1)), int(m.group(2)) + 1))
            elif part.isdigit():
                out.append(int(part))
            else:
                raise StudyError(f"{path}: bad seed '{part}' in 'seeds' (valid: a count, a "
                                 f"list, or ranges like 1-10)")
        return out
    raise StudyError(f"{path}: 'seeds' must be a count, a list or a range 'a-b'")


def plan_generalisation(plan: dict) -> dict:
    """perturbation -> multipliers (empty when the plan has no generalisation)."""
    g = plan.get("generalisation") or plan.get("generalization") or {}
    if not isinstance(g, dict) or not g:
        return {}
    mult = g.get("multipliers")
    if isinstance(mult, dict):
        return {str(k): list(v) if isinstance(v, (list, tuple)) else v for k, v in mult.items()}
    perts = g.get("perturbations") or list(PERTURBATIONS)
    return {str(p): mult for p in _names(perts, "generalisation.perturbations", "plan.yaml")}


def _read_yaml(path: str) -> tuple[Any, str]:
    import yaml
    try:
        with open(path) as f:
            text = f.read()
        return yaml.safe_load(text), text
    except OSError as e:
        raise StudyError(f"cannot read {path}: {e.strerror}") from None
    except UnicodeDecodeError:
        raise StudyError(f"{path} is not a text file (a plan is YAML)") from None
    except yaml.YAMLError as e:
        raise StudyError(f"{path} is not valid YAML: {str(e).splitlines()[0]}") from None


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
    plan_path = os.path.join(folder, "plan.yaml")
    if not os.path.isfile(plan_path):
        raise StudyError(f"results folder lacks plan.yaml (expected "
                         f"results/<plan>/plan.yaml): {plan_path}")
    plan, plan_text = _read_yaml(plan_path)
    if plan is None:
        plan = {}
    if not isinstance(plan, dict):
        raise StudyError(f"{plan_path} is not a mapping")
    plan["_path"] = plan_path
    name = str(plan.get("name") or os.path.basename(folder))
    perturbations = list(plan_generalisation(plan))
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
    robots, methods, seeds = plan_robots(plan), plan_methods(plan), plan_seeds(plan)
    variants = plan_variants(plan) or [None]
    expected = [f"{r}/{unit_group(m, v)}/seed{s}" for r in robots for m in methods
                for v in variants for s in seeds]
    if not units and not expected:
        raise StudyError(f"{folder}: no finished units (seed<k>/summary.json) and the plan "
                         f"lists no robots x methods x seeds")
    return Study(name, folder, plan, plan_text, units, expected, unfinished, gen_missing)


def partition_agents(value) -> Optional[int]:
    """The number of agents of a `partition` setting AxS (A agents of S segments), else
    None."""
    m = re.fullmatch(r"\s*(\d+)\s*x\s*\d+\s*", str(value)) if value is not None else None
    return int(m.group(1)) if m else None


def plan_variant_agents(plan: dict) -> dict:
    """variant -> number of agents, for the plan's variants that set `partition: AxS`."""
    variants = plan.get("variants")
    out = {}
    if isinstance(variants, dict):
        for name, settings in variants.items():
            if isinstance(settings, dict):
                agents = partition_agents(settings.get("partition"))
                if agents is not None:
                    out[str(name)] = agents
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
