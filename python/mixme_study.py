#!/usr/bin/python3
"""The study report's former script, kept as an entry point because the committed RESULTS.md
names it (`python3 python/mixme_study.py coverage-check`): the same as
`PYTHONPATH=python python3 -m mixme_study ...` (the package mixme_study beside this file)."""

import sys

from mixme_study.cli import main  # this file's folder is sys.path[0]

if __name__ == "__main__":
    sys.exit(main())
