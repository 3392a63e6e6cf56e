"""Small shared helpers: atomic file writes and run provenance."""

from __future__ import annotations

import contextlib
import hashlib
import os
import platform
import subprocess
import tempfile
from importlib import metadata
from pathlib import Path
from typing import Iterator


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success move it into place with one rename.

    A reader (or Snakemake) therefore sees either the old file or the complete new one, never a
    half-written file, even if the process is killed mid-write."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix or ".tmp", dir=path.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        # mkstemp files are private (0600); results are published, so apply the usual umask.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)
        with open(tmp_path, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp_path, path)
        directory = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(directory)  # make the rename itself durable
        finally:
            os.close(directory)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def atomic_write_text(path: str | Path, text: str) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def file_sha256(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def git_revision(start: Path | None = None) -> str | None:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=start or Path.cwd(), capture_output=True, text=True, timeout=10
        )
        if out.returncode != 0:
            return None
        # Only code counts: results/ holds the pipeline's own committed outputs (e.g. a regenerated
        # dataset's benchmark file), which a run must not count as an edit of the code it ran.
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude,top)results"],
            cwd=start or Path.cwd(), capture_output=True, text=True, timeout=10,
        ).stdout.strip()
        return out.stdout.strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def package_versions(names=("ipl-repro", "torch", "numpy", "metaworld", "mujoco", "gymnasium", "h5py")) -> dict:
    versions = {"python": platform.python_version()}
    for name in names:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def peak_rss_mb() -> float:
    """This process's peak resident memory. VmHWM belongs to the current address space, so unlike
    ru_maxrss it does not inherit the high-water mark of a parent that spawned us (Linux keeps
    that across exec)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return round(int(line.split()[1]) / 1024, 1)
    except OSError:
        pass
    import resource

    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)


def cpu_description(cpuinfo: str) -> dict:
    """The CPU a run trained on, from /proc/cpuinfo's first processor: its name, family and model (a
    virtual machine may name only the vendor, "AMD EPYC", so the family and model tell its generation) and
    the widest vector instruction set. Training speed, and fp32 rounding, depend on these."""
    fields: dict[str, str] = {}
    for line in cpuinfo.split("\n\n")[0].splitlines():
        key, _, value = line.partition(":")
        fields.setdefault(key.strip(), value.strip())
    flags = set(fields.get("flags", "").split())
    vector = next((name for flag, name in (("avx512f", "avx512"), ("avx2", "avx2"), ("avx", "avx")) if flag in flags), None)
    if vector and "amx_bf16" in flags:
        vector += "+amx"
    return {"cpu_model": fields.get("model name"), "cpu_family": fields.get("cpu family"),
            "cpu_model_number": fields.get("model"), "cpu_vector": vector}


def machine_info() -> dict:
    info = {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
    }
    try:
        info.update(cpu_description(Path("/proc/cpuinfo").read_text()))
    except OSError:  # not Linux: the platform string is all there is
        pass
    return info
