"""How numbers, steps, times and revisions are written on the pages (the jinja2 filters)."""

from __future__ import annotations

from datetime import datetime, timezone


from ipl.analysis.figures import METHOD_LABELS
from ipl.analysis.stats import is_missing  # noqa: F401 (one definition; a page filter, see pages.environment)


MISSING = "missing"




def fmt(value, digits: int = 1) -> str:
    return MISSING if is_missing(value) else f"{float(value):.{digits}f}"


def fmt_pm(mean, std, digits: int = 1) -> str:
    if is_missing(mean):
        return MISSING
    return fmt(mean, digits) if is_missing(std) else f"{float(mean):.{digits}f} ± {float(std):.{digits}f}"


def fmt_signed(value, digits: int = 1) -> str:
    return "—" if is_missing(value) else f"{float(value):+.{digits}f}"


def fmt_steps(value) -> str:
    if is_missing(value):
        return "—"
    value = int(value)
    return f"{value / 1000:g}k" if value >= 1000 else str(value)


def fmt_when(value) -> str:
    """ISO timestamp -> "2026-01-31 12:34" (UTC as recorded)."""
    if not value:
        return "—"
    try:
        return datetime.fromisoformat(str(value)).astimezone(timezone.utc).strftime("%Y-%m-%d %H:%M")
    except ValueError:
        return str(value)


def fmt_general(value) -> str:
    return MISSING if is_missing(value) else f"{float(value):g}"


def fmt_int(value) -> str:
    return "—" if is_missing(value) else f"{int(value):,}"


def fmt_hours(seconds) -> str:
    if is_missing(seconds):
        return "—"
    hours = float(seconds) / 3600
    if hours == 0:
        return "0"
    return f"{hours:.3f}" if hours < 0.1 else f"{hours:.2f}" if hours < 10 else f"{hours:.1f}"


def fmt_duration(seconds) -> str:
    """Wall-clock seconds -> "2 h 10 min" / "54 min" (to the minute)."""
    if is_missing(seconds):
        return "—"
    hours, minutes = divmod(round(float(seconds) / 60), 60)
    return f"{hours} h {minutes:02d} min" if hours else f"{minutes} min"


def method_label(method: str) -> str:
    return METHOD_LABELS.get(method, method)


def short_rev(revision) -> str:
    if not revision:
        return "unknown"
    base, dirty = (revision[:-6], "-dirty") if revision.endswith("-dirty") else (revision, "")
    return base[:10] + dirty

