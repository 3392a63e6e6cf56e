"""The hyperparameter pages' data (Tables 4 and 5) and the paper-versus-official-code page: what
the ``official`` variant of the hyperparameter files changes, and which discrepancy explains it."""

from __future__ import annotations

from pathlib import Path

import yaml

from ipl.analysis.tables import format_hyperparameter
from ipl.config import load_hparams, method_hparams

from .format import method_label


def official_code_context(root: Path, discrepancies_file: Path, statuses: list[dict]) -> dict:
    spec = yaml.safe_load(Path(discrepancies_file).read_text())["discrepancies"]
    hparams = load_hparams("metaworld")
    entries, covered = [], set()
    for item in spec:
        values = []
        for ref in item.get("config") or []:
            method = ref.get("method")
            probe = method or next(iter(hparams["methods"]))  # a common key: any method shows it
            values.append({"method": method_label(method) if method else "all methods", "key": ref["key"],
                           "paper": _dig(method_hparams(hparams, probe, "paper"), ref["key"]),
                           "official": _dig(method_hparams(hparams, probe, "official"), ref["key"])})
            covered.update((m, ref["key"]) for m in ([method] if method else hparams["methods"]))
        entries.append({**item, "values": values})
    # A key the official variant changes that no entry explains is still listed, so none goes unseen.
    unexplained = []
    variant = (hparams.get("variants") or {}).get("official") or {}
    for method in hparams["methods"]:
        paper = method_hparams(hparams, method, "paper")
        official = method_hparams(hparams, method, "official")
        for key in sorted(_flat(official)):
            if _dig(paper, key) != _dig(official, key) and (method, key) not in covered:
                unexplained.append({"method": method_label(method), "key": key,
                                    "paper": _dig(paper, key), "official": _dig(official, key)})
    ran = [{"title": s["title"], "page": s["page"], "variant": s["variant"], "done": s["done"]}
           for s in statuses if s["done"]]
    return {"entries": entries, "unexplained": unexplained, "ran": ran,
            "variant_description": (variant.get("description") or "").strip()}


def official_changes(name: str = "metaworld") -> dict[str, str]:
    """Config key -> what the ``official`` variant sets instead, per method ("3.0 (all)" if uniform)."""
    hparams = load_hparams(name)
    if "official" not in (hparams.get("variants") or {}):
        return {}
    changes: dict[str, dict[str, str]] = {}
    for method in hparams["methods"]:
        paper = method_hparams(hparams, method, "paper")
        official = method_hparams(hparams, method, "official")
        for key in _flat(official):
            if _dig(paper, key) != _dig(official, key):
                changes.setdefault(key, {})[method] = format_hyperparameter(key, _dig(official, key))
    out = {}
    for key, per_method in changes.items():
        values = set(per_method.values())
        if len(values) == 1 and len(per_method) == len(hparams["methods"]):
            out[key] = f"{values.pop()} (all)"
        else:
            out[key] = "; ".join(f"{method_label(m)} {v}" for m, v in per_method.items())
    return out


def hparam_sources() -> dict:
    out = {}
    for name in ("metaworld", "d4rl", "robomimic"):
        try:
            hparams = load_hparams(name)
        except Exception:  # a missing file is shown as missing, not a failed build
            continue
        out[name] = {"title": hparams.get("title", name), "source": hparams.get("source", "")}
    return out


def _dig(values: dict, dotted: str):
    for part in dotted.split("."):
        if not isinstance(values, dict) or part not in values:
            return None
        values = values[part]
    return values


def _flat(values: dict, prefix: str = "") -> list[str]:
    keys = []
    for key, value in values.items():
        if isinstance(value, dict) and value:
            keys += _flat(value, f"{prefix}{key}.")
        else:
            keys.append(f"{prefix}{key}")
    return keys
