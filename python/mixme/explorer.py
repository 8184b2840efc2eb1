"""mixme.view(run, out): a run's archive explorer, one self-contained HTML file (the same file
as `mixme view --run RUN --out OUT`; docs/FIGURES.md "Archive explorer")."""

from __future__ import annotations

import os
from typing import Iterable, Optional

from ._core import ext


def view(run, out: Optional[str] = None, cells: Iterable[int] = (), replays: int = 16,
         episode: int = 0, length: int = 0, force: bool = False) -> dict:
    """Writes the explorer of run (a run folder or a mixme.Run) to out (default
    RUN/view.html) and returns {"path", "bytes", "replay_bytes", "library_bytes",
    "replay_cells"}. Replays: the best elite, then `cells`, then elites spread over the
    archive, `replays` in all; each is episode `episode` of `mixme eval --cell C` (at most
    `length` control steps, 0 = the run's episode_length). An existing out is refused unless
    force (FileExistsError); bad input raises ValueError."""
    path = os.fspath(getattr(run, "path", run))
    out = os.fspath(out) if out is not None else os.path.join(path, "view.html")
    if os.path.isdir(out):
        raise ValueError(f"out {out!r} is a folder; give the HTML file to write")
    if os.path.exists(out) and not force:
        raise FileExistsError(f"{out} exists (pass force=True to overwrite)")
    if int(replays) < 1:
        raise ValueError(f"replays must be at least 1, got {replays}")
    info = dict(ext.write_view(path, out, [int(c) for c in cells], int(replays), int(episode),
                               int(length)))
    info["path"] = out
    info["replay_cells"] = [int(c) for c in info["replay_cells"]]
    return info
