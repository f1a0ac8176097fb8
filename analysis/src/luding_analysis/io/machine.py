"""What a number was measured on: host, CPU, cores and the checkout's commit."""

from __future__ import annotations

import os
import platform

from luding_analysis.io.provenance import analysis_commit


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def summary() -> dict[str, object]:
    return {"host": platform.node(), "cpu": cpu_model(), "cores": os.cpu_count(), "commit": analysis_commit()}


def describe() -> str:
    """One line for a benchmark's table."""
    s = summary()
    return f"{s['host']}: {s['cpu']}, {s['cores']} cores; commit {s['commit'] or 'unknown'}"
