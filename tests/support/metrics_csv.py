"""Reading a metrics CSV (impedance.results.tables.write_csv) back in SI units:
headers carry the shown unit (``position_error_rms_window [mm]``) and the
numbers are in it; this undoes both, so a test compares with Metrics.row()."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

from impedance.results.tables import COLUMNS


def _si(key: str, text: str) -> Any:
    if key not in COLUMNS or text == "":
        return text
    try:
        value = json.loads(text)
    except json.JSONDecodeError:  # a column of words (``saturated``: "no", "j2 12 %")
        return text
    scale = COLUMNS[key].scale
    return [v / scale for v in value] if isinstance(value, list) else value / scale


def read_metrics_csv(path: Path) -> list[dict[str, Any]]:
    """The rows of ``path`` keyed by :meth:`Metrics.row`'s keys (units stripped
    from the headers), the numbers of :data:`COLUMNS` back in SI units (lists as
    lists); every other cell as the text it is."""
    with Path(path).open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    return [{h.split(" [")[0]: _si(h.split(" [")[0], v) for h, v in row.items()} for row in rows]
