"""`python3 -m mixme_study`: the report's command line (mixme_study.cli)."""

import sys

from .cli import main

sys.exit(main())
