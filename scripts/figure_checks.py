"""The `--require FIGURE:LIMIT` checks shared by the analysis scripts (wave_flume_analysis.py,
standing_wave_analysis.py, moored_body_analysis.py).

Each check prints `check NAME: |VALUE| <= LIMIT: pass|FAIL`. The ctest expected failures match that FAIL line,
so that a crash of the analysis never counts as the expected miss. A figure that is missing or not finite
fails its check.
"""
import math


def check_requirements(figures, requirements, digits=4):
    """Prints one line per 'NAME:LIMIT' in `requirements` and returns the names that failed."""
    failed = []
    for req in requirements:
        name, limit = req.split(":")
        value = figures.get(name, float("nan"))
        ok = isinstance(value, (int, float)) and math.isfinite(value) and abs(value) <= float(limit)
        print(f"check {name}: |{value:+.{digits}f}| <= {float(limit)}: {'pass' if ok else 'FAIL'}")
        if not ok:
            failed.append(name)
    return failed
