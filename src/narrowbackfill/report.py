"""Pieces of the self-contained HTML report: embedded files, tables, provenance."""

from __future__ import annotations

import base64
import datetime
import importlib.metadata
import platform
import re
import subprocess
from pathlib import Path

import pandas as pd


def data_uri(path, mime: str) -> str:
    """The file as a data: URI, so the report needs no file beside it."""
    return f"data:{mime};base64,{base64.b64encode(Path(path).read_bytes()).decode('ascii')}"


def locked_packages(lock_path) -> list[dict]:
    """Name, pinned version and installed version of every package in environment.lock."""
    rows = []
    for line in Path(lock_path).read_text().splitlines():
        match = re.match(r"^([A-Za-z0-9_.\-]+)==([^\s\\;]+)", line)
        if match:
            name, pinned = match.groups()
            try:
                installed = importlib.metadata.version(name)
            except importlib.metadata.PackageNotFoundError:
                installed = "not installed"
            rows.append({"package": name, "pinned": pinned, "installed": installed})
    return rows


def debian_pins(lock_path) -> list[dict]:
    """Debian packages pinned in the lock's header, with the version dpkg reports."""
    rows = []
    for line in Path(lock_path).read_text().splitlines():
        match = re.match(r"^# debian: ([^=\s]+)=(\S+)", line)
        if match:
            name, pinned = match.groups()
            result = subprocess.run(["dpkg-query", "-W", "-f=${Version}", name],
                                    capture_output=True, text=True, check=False)
            rows.append({"package": name, "pinned": pinned,
                         "installed": result.stdout.strip() or "not installed"})
    return rows


def git_commit(directory=".") -> str:
    """The commit the report was built from, marked when the work tree had changes."""
    def git(*args):
        return subprocess.run(["git", *args], cwd=directory, capture_output=True, text=True,
                              check=False).stdout.strip()
    commit = git("rev-parse", "HEAD")
    if not commit:
        return "not a git checkout"
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return commit + (" (with uncommitted changes)" if dirty else "")


def runtime_rows(benchmark_paths) -> pd.DataFrame:
    """Run time and peak memory per job from Snakemake's benchmark TSV files."""
    rows = []
    for path in benchmark_paths:
        path = Path(path)
        table = pd.read_csv(path, sep="\t")
        rule = path.parent.name if path.parent.name != "benchmarks" else path.stem
        job = path.stem if path.parent.name != "benchmarks" else ""
        rows.append({"rule": rule, "job": job, "seconds": float(table["s"].iloc[0]),
                     "max_rss_MB": float(table["max_rss"].iloc[0]) if "max_rss" in table else float("nan")})
    return pd.DataFrame(rows, columns=["rule", "job", "seconds", "max_rss_MB"])


def environment_summary() -> dict:
    return {"python": platform.python_version(), "platform": platform.platform(),
            "built": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}


def table2_frame(reproduced: pd.DataFrame, published: dict, dem: pd.DataFrame | None = None,
                 dem_widths: dict | None = None, fidelity: str = "") -> pd.DataFrame:
    """Table 2 with the published rows and the reproduced ones, widths as columns, plus averages.
    dem (the DEM summary) adds one row per stop with h0/H of the scenes of dem_widths (scene ->
    configured width b, m, before any geometry scaling of the fidelity)."""
    widths = [float(width) for width in published["widths"]]
    labels = {"coulomb": "Coulomb theory (published)", "experiment": "Experimental study [1] (published)",
              "presented_approach": "Presented approach (published)"}
    rows = []
    for key, label in labels.items():
        rows.append({"method": label, **{f"{w:g} m": v for w, v in zip(widths, published["rows"][key])},
                     "average": published["averages"][key]})
    reproduced_labels = {"coulomb": "Coulomb theory (reproduced)", "rankine": "Rankine theory (reproduced)",
                         "paper": "Presented approach (reproduced)"}
    for method, label in reproduced_labels.items():
        subset = reproduced[reproduced["method"] == method]
        values = {f"{w:g} m": v for w, v in zip(subset["b_m"], subset["h0_over_H"])}
        rows.append({"method": label, **values, "average": subset["h0_over_H"].mean()})
    if dem is not None:
        shown = dem[dem["scene"].isin(list(dem_widths or {}))]
        for stop in sorted(shown["stop"].unique()):
            subset = shown[shown["stop"] == stop]
            values = {f"{dem_widths[scene]:g} m": v for scene, v in zip(subset["scene"], subset["h0_over_H_relaxed"])}
            rows.append({"method": f"DEM, {stop} stop (fidelity {fidelity})", **values,
                         "average": subset["h0_over_H_relaxed"].mean()})
    frame = pd.DataFrame(rows)
    widths_shown = sorted((column for column in frame.columns if column.endswith(" m")),
                          key=lambda column: float(column[:-2]))
    return frame[["method", *widths_shown, "average"]]
