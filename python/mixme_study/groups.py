"""Groups (a method, or method-variant): their order, labels and colours."""

from __future__ import annotations

import re
from typing import Iterable

from .constants import EXTRA_COLOURS, METHOD_COLOURS, METHOD_LABELS, METHOD_ORDER


def group_sort_key(group: str):
    method, _, variant = group.partition("-")
    m = METHOD_ORDER.index(method) if method in METHOD_ORDER else len(METHOD_ORDER)
    num = re.findall(r"\d+", variant)
    return (m, method, int(num[0]) if num else -1, variant)


def group_label(group: str) -> str:
    method, _, variant = group.partition("-")
    label = METHOD_LABELS.get(method, method)
    return f"{label} {variant}" if variant else label


def colour_of(group: str, groups: Iterable[str]) -> str:
    method = group.partition("-")[0]
    if method in METHOD_COLOURS and "-" not in group:
        return METHOD_COLOURS[method]
    others = sorted({g for g in groups if g not in METHOD_COLOURS}, key=group_sort_key)
    return EXTRA_COLOURS[others.index(group) % len(EXTRA_COLOURS)] if group in others else \
        METHOD_COLOURS.get(method, EXTRA_COLOURS[0])
