"""The hard-case catalogue on every solver path (docs/robustness.md)."""
import pytest

from shearband_spectral.analysis.hard_cases import CASES, PATHS, check

PARAMS = [pytest.param(c, p, id=f"{c.name}-{p}", marks=[pytest.mark.dedalus] if p == "dedalus" else [])
          for c in CASES for p in PATHS if p in c.tolerance and p not in c.not_run]


@pytest.mark.parametrize("case,path", PARAMS)
def test_hard_case(case, path):
    r = check(case, path)
    assert r["ok"], r


ULTRA = [pytest.param(c, id=c.name) for c in CASES if "ultraspherical" not in c.not_run]


@pytest.mark.parametrize("case", ULTRA)
def test_ultraspherical_meets_its_own_floor(case):
    """The default path is held to 1e-10 on every case (its measured floor)."""
    r = check(case, "ultraspherical")
    assert r["ok"] and r["error"] <= 1e-10, r
