"""Run-time helpers of the DEM stages: progress/ETA lines and atomic file writes.

Atomic writes go to a temporary name in the destination directory and are moved into place
with os.replace, so a killed job never leaves a half-written file under the final name.
"""

from __future__ import annotations

import io
import json
import math
import os
import time

import numpy as np

from narrowbackfill.io import atomic_path

# --- progress -------------------------------------------------------------------------


def format_duration(seconds) -> str:
    """'12.3s', '4m05s', '1h02m03s'; '?' for an unknown (nan/inf/negative) duration."""
    if seconds is None or not math.isfinite(seconds) or seconds < 0:
        return "?"
    if seconds < 60:
        return f"{seconds:.1f}s"
    total = int(round(seconds))
    hours, rest = divmod(total, 3600)
    minutes, secs = divmod(rest, 60)
    if hours:
        return f"{hours}h{minutes:02d}m{secs:02d}s"
    return f"{minutes}m{secs:02d}s"


def eta_seconds(fraction_done: float, elapsed_s: float) -> float:
    """Remaining time by linear extrapolation; nan before any progress."""
    if not fraction_done > 0:
        return float("nan")
    return elapsed_s * (1.0 - min(fraction_done, 1.0)) / fraction_done


def progress_line(phase: str, fraction_done: float, elapsed_s: float, detail: str = "") -> str:
    """One progress line: phase, percent done, elapsed time, ETA and a free detail."""
    pct = 100.0 * min(max(fraction_done, 0.0), 1.0)
    text = (
        f"[{phase}] {pct:5.1f}% elapsed {format_duration(elapsed_s)} "
        f"ETA {format_duration(eta_seconds(fraction_done, elapsed_s))}"
    )
    return f"{text} {detail}".rstrip()


class Progress:
    """Emit a progress line each time another `step_fraction` of the work is done, or at
    least every `max_silence_s` seconds. `emit` receives the line (e.g. print to stderr);
    `clock` is injectable for tests."""

    def __init__(self, phase, emit, step_fraction=0.05, max_silence_s=60.0, clock=time.monotonic):
        self.phase = phase
        self.emit = emit
        self.step = step_fraction
        self.silence = max_silence_s
        self.clock = clock
        self.start = clock()
        self.last_time = self.start
        self.next_fraction = step_fraction

    def update(self, fraction_done: float, detail: str = "") -> bool:
        now = self.clock()
        if fraction_done >= self.next_fraction or now - self.last_time >= self.silence:
            self.emit(progress_line(self.phase, fraction_done, now - self.start, detail))
            self.last_time = now
            while self.next_fraction <= fraction_done:
                self.next_fraction += self.step
            return True
        return False


# --- atomic writes --------------------------------------------------------------------


def _atomic(path, write_bytes):
    with atomic_path(path) as temporary:
        with open(temporary, "wb") as handle:
            write_bytes(handle)
            handle.flush()
            os.fsync(handle.fileno())


def atomic_write_bytes(path, data: bytes) -> None:
    _atomic(path, lambda handle: handle.write(data))


def atomic_write_text(path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def jsonable(value):
    """Convert numpy scalars/arrays and non-finite floats (-> None) for strict JSON."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    return value


def json_text(obj) -> str:
    return json.dumps(jsonable(obj), indent=2, sort_keys=True, allow_nan=False) + "\n"


def atomic_write_json(path, obj) -> None:
    atomic_write_text(path, json_text(obj))


def atomic_save_npz(path, **arrays) -> None:
    """np.savez (uncompressed, deterministic bytes) to path, atomically."""
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    atomic_write_bytes(path, buffer.getvalue())


def format_cell(value) -> str:
    """CSV cell: shortest round-trip repr for floats ('nan' for nan and None), str otherwise."""
    if value is None:
        return "nan"
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    return str(value)


def csv_text(header, rows) -> str:
    """Comma-separated text with a header line; cells must not contain commas."""
    lines = [",".join(header)]
    for row in rows:
        if len(row) != len(header):
            raise ValueError(f"row of {len(row)} cells for {len(header)} columns")
        lines.append(",".join(format_cell(cell) for cell in row))
    return "\n".join(lines) + "\n"
