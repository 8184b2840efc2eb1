"""The one error of the report: bad input, with a message naming the file and the problem."""

from __future__ import annotations


class StudyError(Exception):
    """Bad input: the message names the file and what is wrong with it."""
