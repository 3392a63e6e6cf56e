"""'What we found' sections come from a data file, never typed into a page."""

from pathlib import Path

import pandas as pd
import yaml

from ipl.site.findings import FINDINGS_FILE, load_findings

ROOT = Path(__file__).resolve().parents[1]


def test_finding_shows_the_rows_of_its_data_file(tmp_path):
    (tmp_path / "results/diagnostics/x").mkdir(parents=True)
    pd.DataFrame({"hypothesis": ["oracle", "bc"], "max_success_mean": [0.0, 12.5], "ignored": [1, 2]}).to_csv(
        tmp_path / "results/diagnostics/x/summary.csv", index=False)
    (tmp_path / FINDINGS_FILE).parent.mkdir(parents=True)
    (tmp_path / FINDINGS_FILE).write_text(yaml.safe_dump({"findings": [
        {"id": "x", "page": "table6", "title": "T", "text": "why",
         "evidence": {"file": "results/diagnostics/x/summary.csv", "command": "python bench/x.py",
                      "columns": {"hypothesis": "Hypothesis", "max_success_mean": "Best success (%)"}}},
        {"id": "y", "page": "table2", "title": "other page", "text": "-"},
    ]}))
    [finding] = load_findings(tmp_path, "table6")
    assert finding["table"]["header"] == ["Hypothesis", "Best success (%)"]
    assert finding["table"]["rows"] == [["oracle", "0"], ["bc", "12.5"]]
    assert finding["command"] == "python bench/x.py"


def test_finding_selects_the_rows_it_is_about(tmp_path):
    (tmp_path / "results/paper").mkdir(parents=True)
    pd.DataFrame({"task": ["drawer-open-v3", "drawer-open-v3", "sweep-into-v3"], "mean": [88.0, None, 40.0]}).to_csv(
        tmp_path / "results/paper/table6.csv", index=False)
    (tmp_path / FINDINGS_FILE).parent.mkdir(parents=True)
    (tmp_path / FINDINGS_FILE).write_text(yaml.safe_dump({"findings": [
        {"id": "x", "page": "table6", "title": "T", "text": "why",
         "evidence": {"file": "results/paper/table6.csv", "where": {"task": "drawer-open-v3"}, "require": ["mean"]}}]}))
    [finding] = load_findings(tmp_path, "table6")
    assert finding["table"]["rows"] == [["drawer-open-v3", "88"]]


def test_finding_without_its_data_file_says_so(tmp_path):
    (tmp_path / FINDINGS_FILE).parent.mkdir(parents=True)
    (tmp_path / FINDINGS_FILE).write_text(yaml.safe_dump({"findings": [
        {"id": "x", "page": "table6", "title": "T", "text": "why", "evidence": {"file": "results/none.csv"}}]}))
    [finding] = load_findings(tmp_path, "table6")
    assert finding["table"] is None and finding["evidence_file"] == "results/none.csv"


def test_published_findings_name_existing_data_files():
    findings = yaml.safe_load((ROOT / FINDINGS_FILE).read_text())["findings"]
    for finding in findings:
        assert (ROOT / finding["evidence"]["file"]).is_file(), finding["id"]
        assert load_findings(ROOT, finding["page"])
