"""Groups (a method, or method-variant): their order, labels and colours."""

from __future__ import annotations

import re
from typing import Iterable

from .constants import (
    EXTRA_COLOURS, GRADIENT_METHODS, METHOD_COLOURS, METHOD_LABELS, METHOD_ORDER)


def split_group(group: str) -> tuple:
    """(method, variant) of a group name `<method>[-<variant>]`; the PGA methods' names hold a
    hyphen themselves (pga-mixme, pga-mixme-h16)."""
    for method in GRADIENT_METHODS:
        if group == method or group.startswith(method + "-"):
            return method, group[len(method) + 1:]
    method, _, variant = group.partition("-")
    return method, variant


def group_sort_key(group: str):
    method, variant = split_group(group)
    order = METHOD_ORDER + GRADIENT_METHODS
    m = order.index(method) if method in order else len(order)
    num = re.findall(r"\d+", variant)
    return (m, method, int(num[0]) if num else -1, variant)


def group_label(group: str) -> str:
    method, variant = split_group(group)
    label = METHOD_LABELS.get(method, method)
    return f"{label} {variant}" if variant else label


def colour_of(group: str, groups: Iterable[str]) -> str:
    method, variant = split_group(group)
    if method in METHOD_COLOURS and not variant:
        return METHOD_COLOURS[method]
    others = sorted({g for g in groups if g not in METHOD_COLOURS}, key=group_sort_key)
    return EXTRA_COLOURS[others.index(group) % len(EXTRA_COLOURS)] if group in others else \
        METHOD_COLOURS.get(method, EXTRA_COLOURS[0])
