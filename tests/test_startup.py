"""The command line starts at once: heavy dependencies load only where they are used.

Timing belongs in `benchmarks/startup.py`; this test pins the cause of a slow start (which
modules a fresh process imports), which is deterministic.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numba", "control", "matplotlib", "scipy.stats", "scipy.signal", "pandas")


def _loaded_after(code: str) -> set[str]:
    probe = (f"{code}\nimport sys, json\n"
             f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True).stdout
    return set(json.loads(out.strip().splitlines()[-1]))


def test_import_ridelab_loads_no_heavy_dependency():
    assert _loaded_after("import ridelab") == set()


@pytest.mark.parametrize("argv", [["--help"], ["simulate", "--help"], ["sweep", "--help"],
                                  ["compare", "--help"], ["loads", "sedan"],
                                  ["study", "--help"]])
def test_cli_help_loads_no_heavy_dependency(argv):
    code = ("import contextlib, io\nfrom ridelab.cli import main\n"
            f"with contextlib.redirect_stdout(io.StringIO()):\n    main({argv!r})")
    assert _loaded_after(code) == set()


def test_modes_needs_no_compiler_or_plotting():
    code = ("import contextlib, io\nfrom ridelab.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n    main(['modes', 'sedan'])")
    assert _loaded_after(code) == set()


def test_presets_and_budget_refusals_load_no_compiler():
    """``presets`` lists the controller families and a run over the memory budget is refused
    before the kernels load: neither needs numba (the law kinds live in
    `ridelab.law_kinds`, the step and byte counts in `ridelab.budget`)."""
    listing = ("import contextlib, io\nfrom ridelab.cli import main\n"
               "with contextlib.redirect_stdout(io.StringIO()):\n    main(['presets'])")
    assert _loaded_after(listing) == set()
    refusal = ("import contextlib, io\nfrom ridelab.cli import main\nerr = io.StringIO()\n"
               "with contextlib.redirect_stderr(err):\n"
               "    code = main(['simulate', 'sedan', '--duration', '1e7'])\n"
               "assert code == 2 and 'memory' in err.getvalue(), (code, err.getvalue())")
    assert "numba" not in _loaded_after(refusal)


def test_lazy_names_resolve_and_list():
    import ridelab
    import ridelab.simulation as sim

    assert set(ridelab.__all__) <= set(dir(ridelab))
    assert sim.simulate is sim.run.simulate
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = ridelab.nope
