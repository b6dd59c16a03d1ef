"""satisfice: value-based decision heuristics, compiled from TOML and run in-process.

Open a Catalog of manifests, compile (or assemble) a decision into a Program, and run it in a
Machine that you reuse for every decision. Cues are callables, lists or float64 arrays (NumPy
arrays are read in place). Failures with diagnostics raise SatisficeError, which carries the
first diagnostic's code, message, file, line and column, and all of them as `diagnostics`.

    >>> import satisfice
    >>> catalog = satisfice.Catalog.shipped()
    >>> program = catalog.compile("decide_on_objects")
    >>> machine = satisfice.Machine()
    >>> d = machine.run(program, {
    ...     "/distance": [-1.0, -2.0, -3.0, -4.0, -5.0, -6.0],
    ...     "/visited": [1, 1, 0, 0, 1, 1],
    ...     "/in_doorway": [-1, -1, 1, 1, 1, 1],
    ...     "/is_book": [0.8, -0.8, -2.0, 0.6, 0.6, 0.6],
    ... })
    >>> d.choice
    ['object_5', 'object_6']
"""

from __future__ import annotations

import json
import os
from typing import Any, Iterable, Optional

from ._satisfice import (  # noqa: F401
    Catalog,
    Decision,
    Machine,
    Program,
    SatisficeError,
    Stream,
    __version__,
    tournament_columns,
    tournament_csv,
)

__all__ = [
    "Catalog",
    "Decision",
    "Machine",
    "Program",
    "SatisficeError",
    "Stream",
    "tournament",
]


def _columns(frame: Any) -> list[str]:
    columns = getattr(frame, "columns", None)
    if columns is None:
        raise TypeError("give a data frame (pandas is tested) or a CSV path")
    return [str(c) for c in columns]


def _values(frame: Any, column: str) -> list:
    series = frame[column]
    if hasattr(series, "to_list"):
        return series.to_list()
    return list(series)


def _number(v: Any) -> Optional[float]:
    if v is None:
        return None
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{v!r} is not a number") from None
    return None if x != x else x  # NaN is a missing value


def tournament(
    data: Any,
    criterion: str,
    object: Optional[str] = None,
    exclude: Iterable[str] = (),
    *,
    binarize: str = "none",
    cv: bool = False,
    repeats: int = 10,
    seed: int = 0,
    top: int = 10,
    jobs: Optional[int] = None,
    named_only: bool = False,
    shuffle: bool = False,
    name: Optional[str] = None,
) -> dict:
    """The ecological-rationality tournament on a data frame (pandas is tested) or a CSV path.

    Every assembly of the paper library and the named heuristics (take-the-best, Minimalist,
    Dawes, Franklin, regression) are scored on every pair of objects: which has the larger
    `criterion`? Returns the report as a dict (schemas/tournament.schema.json): `environment`,
    `mode`, `assemblies`, `seconds`, `named` and `leaderboard`.
    """
    options = dict(
        binarize=binarize, cv=cv, repeats=repeats, seed=seed, top=top, jobs=jobs,
        named_only=named_only, shuffle=shuffle,
    )
    options = {k: v for k, v in options.items() if v is not None}
    if isinstance(data, (str, os.PathLike)):
        text = tournament_csv(os.fspath(data), criterion, object, list(exclude), options)
        return json.loads(text)
    columns = _columns(data)
    for c in [criterion, object, *exclude]:
        if c is not None and c not in columns:
            raise SatisficeError(f"the column `{c}` is not in the data frame")
    skip = {criterion, object, *exclude}
    rows = _values(data, criterion)
    objects = [str(o) for o in _values(data, object)] if object else [str(i + 1) for i in range(len(rows))]
    crit = [_number(v) for v in rows]
    keep = [i for i, v in enumerate(crit) if v is not None]
    cues = [(c, [_number(_values(data, c)[i]) for i in keep]) for c in columns if c not in skip]
    text = tournament_columns(
        name or "data", [objects[i] for i in keep], [crit[i] for i in keep], cues, options
    )
    return json.loads(text)
