"""'What we found' sections: investigations of a result that differs from the paper, from
workflow/resources/findings.yaml. Each finding names the data file its numbers come from (a CSV the
pipeline or a committed script wrote under results/); the page shows that file's rows, so no number
on the page is typed by hand. A finding whose data file is absent is shown with a note saying so."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import yaml

FINDINGS_FILE = "workflow/resources/findings.yaml"


def _cell(value) -> str:
    if isinstance(value, float):
        if pd.isna(value):
            return "—"
        return f"{value:,.3g}" if abs(value) < 1000 else f"{value:,.0f}"
    return str(value)


def load_findings(root: Path, page_id: str) -> list[dict]:
    """The findings of one page, each with its evidence table (columns renamed as the file says)."""
    path = Path(root) / FINDINGS_FILE
    if not path.is_file():
        return []
    findings = []
    for entry in (yaml.safe_load(path.read_text()) or {}).get("findings", []):
        if entry.get("page") != page_id:
            continue
        evidence = entry.get("evidence") or {}
        source = Path(root) / evidence.get("file", "")
        table = None
        if evidence.get("file") and source.is_file():
            frame = pd.read_csv(source)
            # Optional row selection: `where` (column: value, equal), `require` (columns with a value).
            for column, value in (evidence.get("where") or {}).items():
                frame = frame[frame[column].astype(str) == str(value)]
            frame = frame.dropna(subset=evidence.get("require") or [])
            columns = {k: v for k, v in (evidence.get("columns") or {}).items() if k in frame.columns}
            frame = frame[list(columns)] if columns else frame
            table = {"header": [columns.get(c, c) for c in frame.columns],
                     "rows": [[_cell(v) for v in row] for row in frame.itertuples(index=False)]}
        findings.append({**entry, "table": table, "evidence_file": evidence.get("file"),
                         "command": evidence.get("command")})
    return findings
