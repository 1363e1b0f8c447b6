"""The package's errors travel as other exceptions do: through pickle (a process pool, Dask) and copy."""

from __future__ import annotations

import copy
import json
import pickle
from concurrent.futures import ProcessPoolExecutor

import pytest

from paratrooper.errors import OutputError, ParameterError, WeatherError
from paratrooper.gekko.grid import GridTooFine
from paratrooper.planning.load import SeparationError
from paratrooper.scenario.jump import Jump

ERRORS = [
    ParameterError("mass", "must be a finite number >= 0.1 [kg], got -1"),
    WeatherError("weather", "'era5.nc' holds no wind"),
    OutputError("--json", "cannot write 'out.json': no space left on the device"),
    GridTooFine("approach_step", "lays the approach out in more than 100000 elements"),
    SeparationError("belly", "its nominal landing is 339 m from the target", "landing"),
]


def _same(a: ParameterError, b: ParameterError) -> None:
    assert type(b) is type(a)
    assert str(b) == str(a)
    assert vars(b) == vars(a)


@pytest.mark.parametrize("error", ERRORS, ids=lambda e: type(e).__name__)
def test_an_error_pickles_to_its_equal(error):
    # measured before: "ParameterError.__init__() missing 1 required positional argument: 'message'"
    _same(error, pickle.loads(pickle.dumps(error)))


@pytest.mark.parametrize("error", ERRORS, ids=lambda e: type(e).__name__)
def test_an_error_copies_to_its_equal(error):
    _same(error, copy.deepcopy(error))


def test_a_renamed_separation_error_keeps_its_group():
    # renamed called the class on (parameter, message), which a separation error's signature is not
    renamed = ERRORS[-1].renamed("--groups")
    assert type(renamed) is SeparationError
    assert renamed.group == "belly"
    assert str(renamed).startswith("--groups: group 'belly' cannot be separated on this pass")


def test_bad_input_in_a_process_pools_worker_comes_back_and_leaves_the_pool_usable():
    # measured before: BrokenProcessPool, the error lost and every later task of the pool failed
    with ProcessPoolExecutor(1) as pool:
        with pytest.raises(ParameterError) as refused:
            pool.submit(Jump().with_, mass=-1.0).result()
        assert refused.value.parameter == "mass"
        assert pool.submit(abs, -2).result() == 2


@pytest.mark.parametrize("way", [copy.copy, copy.deepcopy, lambda e: pickle.loads(pickle.dumps(e))])
def test_a_stopped_dispersion_travels_with_its_counts_and_cause(way):
    # measured before: "DispersionInterrupted.__init__() missing 1 required positional argument: 'total'"
    from paratrooper.planning.dispersion import DispersionIncomplete, DispersionInterrupted

    interrupted = DispersionInterrupted(3, 10)
    interrupted.add_note("at the third sample")
    stopped = way(interrupted)
    assert type(stopped) is DispersionInterrupted
    assert stopped.__notes__ == ["at the third sample"]  # a KeyboardInterrupt keeps its notes too
    assert (stopped.finished, stopped.total, stopped.result) == (3, 10, None)
    assert str(stopped) == "interrupted after 3 of 10 samples"
    failed = way(DispersionIncomplete(4, 10, None, RuntimeError("scheduler gone")))
    assert type(failed) is DispersionIncomplete
    assert (failed.finished, failed.total) == (4, 10)
    assert repr(failed.cause) == "RuntimeError('scheduler gone')"
    assert str(failed) == "the samples' executor failed after 4 of 10 samples (RuntimeError: scheduler gone)"


def test_a_stop_of_a_run_that_draws_no_sample_says_no_count():
    # measured before: a plan's sweep of forecast times with nothing varied ended "interrupted after 0 of 0 samples"
    from paratrooper.planning.dispersion import DispersionInterrupted

    assert str(DispersionInterrupted(0, 0)) == "interrupted"


@pytest.mark.parametrize(("key", "shown"), [("alt\nitude", "alt\\nitude"), ("alt\x00itude", "alt\\x00itude")])
def test_a_refusal_of_a_key_that_prints_nothing_is_one_line_with_its_escapes(tmp_path, key, shown):
    # measured before: "alt" / "itude in FILE: ..." on two lines, and a NUL byte sent to the terminal
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "s.toml"
    path.write_text(f"{json.dumps(key)} = 3000.0\n")
    with pytest.raises(ParameterError) as info:
        load_jump(path)
    assert str(info.value).startswith(f"{shown} in {path}: is not a jump parameter; did you mean altitude")
    assert str(info.value).isprintable()
