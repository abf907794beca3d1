"""The server process's allocator thresholds: the Monte Carlo's temporaries reuse heap
memory instead of being mapped and faulted in afresh on every request."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from app.server import tune_allocator
from app.settings import Settings

# In a process of its own, since the thresholds hold for the whole process: hold thirty
# arrays of the Monte Carlo's size at once, as its temporaries are, free them, and count the
# page faults that costs over a hundred rounds.
_FAULTS = """
import json, resource, sys
import numpy as np
from app.server import tune_allocator
from app.settings import Settings
tuned = tune_allocator(Settings(**json.loads(sys.argv[1])))
def round_of_temporaries():
    held = [np.ones(40_000) for _ in range(30)]  # 320 kB each, above glibc's default 128 kB
    return sum(a[0] for a in held)
round_of_temporaries()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(100):
    round_of_temporaries()
print(json.dumps({"tuned": tuned, "faults": resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before}))
"""


def _faults(**settings) -> dict:
    values = {"environment": "test", "secret_key": "x" * 40, **settings}
    done = subprocess.run([sys.executable, "-c", _FAULTS, json.dumps(values)], capture_output=True, text=True,
                          check=True)
    return json.loads(done.stdout)


def test_the_default_thresholds_keep_the_monte_carlo_s_arrays_on_the_heap():
    default = _faults()
    untouched = _faults(allocator_mmap_threshold_bytes=0)
    assert default["tuned"] is True and untouched["tuned"] is False
    # glibc's own thresholds hand the 9.6 MB back after every round and fault it in again
    # (2,350 pages); kept on the heap, it faults in once.
    assert untouched["faults"] >= 100 * 1000
    assert default["faults"] < 1000


def test_a_zero_threshold_leaves_the_c_library_alone():
    assert tune_allocator(Settings(environment="test", secret_key="x" * 40, allocator_trim_threshold_bytes=0)) is False


@pytest.mark.parametrize("name", ["allocator_mmap_threshold_bytes", "allocator_trim_threshold_bytes"])
def test_thresholds_are_checked(name):
    with pytest.raises(ValueError, match=name):
        Settings(environment="test", secret_key="x" * 40, **{name: -1})


def test_every_app_sets_the_thresholds_of_its_process(monkeypatch, tmp_path):
    # Each worker process builds its own app, so the app is where the thresholds are set.
    import app.main

    seen = []
    monkeypatch.setattr(app.main, "tune_allocator", seen.append)
    settings = Settings(environment="test", secret_key="x" * 40, database_url=f"sqlite:///{tmp_path / 'a.db'}",
                        allocator_mmap_threshold_bytes=2 << 20)
    app.main.create_app(settings).state.engine.dispose()
    assert seen == [settings]
