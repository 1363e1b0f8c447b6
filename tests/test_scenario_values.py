"""A scenario's values at the ends of their kinds: each refused in one line naming its key and file, or flown."""

from __future__ import annotations

import pytest

from paratrooper.cli.main import main

PRESET = (
    'altitude = 1500.0\ndeploy_altitude = 1000.0\ndeploy_time = false\nduration = inf\n[glide_canopy]\npreset = "mc6"\n'
)


def refusal(tmp_path, capsys, text, *options):
    path = tmp_path / "s.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out.json"
    status = main(["simulate", "--scenario", str(path), "--fidelity", "fast", "--json", str(out), *options])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert not out.exists()
    assert len(err) == 1
    return err[0], path


def test_a_subnormal_reference_mass_is_refused_not_an_internal_error(tmp_path, capsys):
    # measured before: "internal error: ValueError: math domain error", in saying the masses it flies
    line, _ = refusal(tmp_path, capsys, PRESET + "reference_mass = 5e-324\n")
    assert "internal error" not in line
    assert line.startswith("paratrooper: error: ")


@pytest.mark.parametrize("density", ["5e-324", "1e-300"])
def test_a_reference_density_no_air_has_is_refused_naming_it(tmp_path, capsys, density):
    # measured before: "glide_ratio: must be a finite number > 0 [m²], got inf", and "--canopy-diameter: the
    # descent at 5.79e-150 m/s would take ..."
    line, path = refusal(tmp_path, capsys, PRESET + f"reference_density = {density}\n")
    assert line == (
        f"paratrooper: error: glide_canopy.reference_density in {path}: must be a finite number >= 0.001 and <= 2 "
        f"[kg/m³], got {density}"
    )


@pytest.mark.parametrize(
    ("source", "said"), [("2020-01-01T00:00:00Z", "2020-01-01T00:00:00Z"), ("nan", "nan"), ("5", "5")]
)
@pytest.mark.parametrize(
    ("table", "columns"),
    [
        ("wind_table", "altitude = [0.0, 6000.0]\nwind_x = [1.0, 2.0]\nwind_z = [0.0, 0.0]\n"),
        (
            "atmosphere_table",
            "altitudes = [0.0, 6000.0]\ntemperatures = [288.15, 249.15]\npressures = [101325.0, 47181.0]\n"
            "densities = [1.225, 0.6597]\n",
        ),
    ],
)
def test_an_inline_tables_source_is_a_text(tmp_path, capsys, table, columns, source, said):
    # measured before: "internal error: TypeError: cannot write datetime as JSON", after the solve; 5 written as 5
    text = f'drag_law = "vector"\n[{table}]\n{columns}source = {source}\n'
    line, path = refusal(tmp_path, capsys, text)
    assert line == (
        f"paratrooper: error: {table} in {path}: its source must be a text (where the table came from), got {said}"
    )


def test_a_wrong_kind_of_atmosphere_table_names_the_inline_tables_own_keys(tmp_path, capsys):
    # measured before: "... a [atmosphere_table] table of altitude, temperature, ..." whose keys were then refused
    line, _ = refusal(tmp_path, capsys, "atmosphere_table = 7\n")
    assert "[atmosphere_table] table of altitudes, temperatures, pressures, densities arrays" in line


@pytest.mark.parametrize("key", ["atmosphere", "drag_law", "wind_profile"])
def test_a_date_for_a_choice_is_echoed_as_the_file_writes_it(tmp_path, capsys, key):
    # measured before: "got datetime.datetime(2020, 1, 1, 0, 0, tzinfo=datetime.timezone.utc)"
    line, path = refusal(tmp_path, capsys, f"{key} = 2020-01-01T00:00:00Z\n")
    assert line.startswith(f"paratrooper: error: {key} in {path}: must be one of ")
    assert line.endswith("got 2020-01-01T00:00:00Z")


@pytest.mark.parametrize(
    ("value", "said"),
    [
        ("[1979-05-27T07:32:00Z]", "[1979-05-27T07:32:00Z]"),
        ("1979-05-27T07:32:00.5Z", "1979-05-27T07:32:00.5Z"),
        ("{ at = 07:32:00.25 }", "{'at': 07:32:00.25}"),
    ],
)
def test_dates_in_an_array_or_a_table_are_echoed_as_the_file_writes_them(tmp_path, capsys, value, said):
    # measured before: "got [datetime.datetime(1979, 5, 27, 7, 32..." and "1979-05-27T07:32:00.500000Z"
    line, path = refusal(tmp_path, capsys, f"mass = {value}\n")
    assert line.startswith(f"paratrooper: error: mass in {path}: must be a finite number")
    assert line.endswith(f"got {said}")


@pytest.mark.parametrize(
    ("key", "words"),
    [
        ("wind_scale = 7", "acts on the wind, and the jump has none"),
        ("wind_reference_height = 7", "applies to a power- or log-law wind profile"),
        ("air_density = 1.5", "applies to drag given as areas"),
    ],
)
def test_load_jump_refuses_a_key_that_changes_nothing_as_the_command_line_does(tmp_path, key, words):
    # measured before: load_jump returned the jump, where simulate --scenario refused the file
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "s.toml"
    path.write_text(key + "\n", encoding="utf-8")
    name = key.split(" ")[0]
    with pytest.raises(ParameterError, match=rf"^{name} in .*s\.toml: {words}.*: it changes nothing in this jump$"):
        load_jump(path)


def test_load_jump_takes_a_wind_parameter_its_uncertainty_makes_act(tmp_path):
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "s.toml"
    path.write_text('drag_law = "vector"\nwind_scale = 1.5\n[uncertainty]\nwind_x = "normal:2:1"\n', encoding="utf-8")
    assert load_jump(path).flat["wind_scale"] == 1.5


@pytest.mark.parametrize("override", [("--wind-x", "3"), ("--wind-table", "{other}")])
def test_a_missing_table_file_a_typed_wind_replaces_is_refused_as_the_file_is_wrong(tmp_path, capsys, override):
    # measured before: taken under --wind-x, and refused by the next run without it
    other = tmp_path / "other.csv"
    other.write_text("altitude,wind_x,wind_z\n0,1,0\n6000,2,0\n", encoding="utf-8")
    option = [override[0], override[1].format(other=other)]
    line, path = refusal(tmp_path, capsys, 'drag_law = "vector"\nwind_table = "nonexist.csv"\n', *option)
    from paratrooper.io.files import shown

    assert line == f"paratrooper: error: wind_table in {path}: file {shown(tmp_path / 'nonexist.csv')} does not exist"


@pytest.mark.parametrize(
    "wind", ["wind_z = 2.0\n", "[wind_table]\naltitude = [0.0, 6000.0]\nwind_x = [1.0, 2.0]\nwind_z = [0.0, 0.0]\n"]
)
def test_a_scenarios_wind_under_the_default_law_is_named_by_the_wind_given(tmp_path, capsys, wind):
    # measured before: "--drag-law: wind needs the 'vector' law ...", an option nobody typed
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    line, path = refusal(tmp_path, capsys, "heading = 10.0\n" + wind)
    key = "wind_z" if wind.startswith("wind_z") else "wind_table"
    assert line.startswith(f"paratrooper: error: {key} in {path}: wind needs the 'vector' law")
    assert line.endswith(': give --drag-law vector, or drag_law = "vector" in the scenario')
    with pytest.raises(ParameterError, match=rf'^{key} in .*: give drag_law = "vector" in the scenario$'):
        load_jump(path)


def test_a_typed_wind_under_the_default_law_is_named_by_the_option(capsys):
    assert main(["simulate", "--wind-x", "7"]) == 2
    line = capsys.readouterr().err.strip()
    assert line.startswith("paratrooper: error: --wind-x: wind needs the 'vector' law")
    assert line.endswith(": give --drag-law vector")


def _write_later(fifo, text):
    import threading

    def write() -> None:
        with open(fifo, "w", encoding="utf-8") as f:
            f.write(text)

    writer = threading.Thread(target=write)
    writer.start()
    return writer


COMPONENTS = "altitude,wind_x,wind_z\n0,3,1\n6000,8,2\n"


def test_a_fifo_wind_table_beside_a_scenarios_heading_is_read_once(tmp_path, capsys):
    # measured before: "wind_table in FILE: 'fifo.csv' is a FIFO nothing was written to in 10 s": its layout and its
    # frame were looked at first, each opening the FIFO, and the read found the writer gone
    import os

    from paratrooper.scenario.file import load_jump

    os.mkfifo(tmp_path / "fifo.csv")
    path = tmp_path / "s.toml"
    path.write_text('drag_law = "vector"\nheading = 30.0\nwind_table = "fifo.csv"\n', encoding="utf-8")
    writer = _write_later(tmp_path / "fifo.csv", COMPONENTS)
    status = main(["simulate", "--scenario", str(path), "--fidelity", "fast", "--quiet"])
    writer.join()
    assert status == 0, capsys.readouterr().err
    writer = _write_later(tmp_path / "fifo.csv", COMPONENTS)
    assert load_jump(path).wind.wind_x == (3.0, 8.0)
    writer.join()


def test_a_fifo_read_twice_outside_a_run_gives_each_writers_text(tmp_path):
    import os

    from paratrooper.physics.wind import read_wind_table

    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    seen = []
    for text in (COMPONENTS, COMPONENTS.replace("0,3,1", "0,4,1")):
        writer = _write_later(fifo, text)
        seen.append(read_wind_table(fifo).wind_x[0])
        writer.join()
    assert seen == [3.0, 4.0]


def test_a_reference_mass_that_rules_out_the_default_mass_is_the_files(tmp_path, capsys):
    # measured before: "--mass: must be from 3.778e-07 to 0.3777 kg for the glide canopy 'MC-6', got 80 kg", an
    # option nobody typed; the 80 kg is the default
    line, path = refusal(tmp_path, capsys, PRESET + "reference_mass = 0.001\n")
    assert line.startswith(
        f"paratrooper: error: glide_canopy.reference_mass in {path}: 0.001 leaves the mass out of range (must be "
        "from 3.778e-07 to 0.3777 kg for the glide canopy 'MC-6', got 80 kg"
    )


@pytest.mark.parametrize(
    ("text", "options", "named"),
    [
        ("wind_x = 0.0\nwind_z = 3.0\n", (), "wind_z in {path}"),  # measured before: "wind_x in FILE", the calm one
        ("wind_z = 3.0\n", ("--wind-x", "0"), "wind_z in {path}"),  # measured before: "--wind-x"
        ("", ("--wind-x", "0", "--wind-z", "3"), "--wind-z"),
    ],
)
def test_a_wind_under_the_default_law_is_named_by_the_component_that_blows(tmp_path, capsys, text, options, named):
    line, path = refusal(tmp_path, capsys, text, *options)
    assert line.startswith(f"paratrooper: error: {named.format(path=path)}: wind needs the 'vector' law")


def test_a_scenarios_weather_under_the_default_law_is_named_as_the_weather(tmp_path, capsys):
    # measured before: "--drag-law: wind needs the 'vector' law", an option nobody typed
    from pathlib import Path

    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    era5 = Path(__file__).parent / "data" / "era5-bella-lui-excerpt.nc"
    text = (
        "heading = 30.0\naltitude = 3000.0\ndeploy_altitude = 1000.0\nground_elevation = 500.0\nduration = inf\n"
        f"canopy_diameter = 7.0\ncanopy_cd = 0.8\n[weather]\nfile = '{era5}'\ntime = '2020-02-22T12:00Z'\n"
    )
    line, path = refusal(tmp_path, capsys, text, "--at", "46.5", "8.75")
    assert line.startswith(f"paratrooper: error: [weather] of {path}: wind needs the 'vector' law")
    with pytest.raises(ParameterError, match=r"^\[weather\] of .*: wind needs the 'vector' law"):
        load_jump(path, at=(46.5, 8.75))
    typed = ["--weather", str(era5), "--time", "2020-02-22T12:00Z", "--at", "46.5", "8.75", "--heading", "30"]
    status = main(["simulate", "--altitude", "3000", "--ground-elevation", "500", *typed])
    assert status == 2
    assert capsys.readouterr().err.startswith("paratrooper: error: --weather: wind needs the 'vector' law")


def test_a_table_file_that_is_a_folder_is_refused_under_a_typed_wind(tmp_path, capsys):
    (tmp_path / "sub").mkdir()
    line, path = refusal(tmp_path, capsys, 'drag_law = "vector"\nwind_table = "sub"\n', "--wind-x", "3")
    assert line.endswith(": file " + repr(str(tmp_path / "sub")) + " is a folder, expected a file")


@pytest.mark.parametrize("key", ["heading", "deploy_altitude", "canopy_diameter", "freefall_drag_area", "wind_x"])
def test_an_optional_key_said_absent_flies_the_jump_without_it(tmp_path, key):
    # measured before: `heading = false` was "must be a finite number >= 0 and <= 360 [degrees], got False", and
    # `deploy_altitude = false` cleared the report's 60-s pull: "deploy_time in FILE: give a deploy trigger"
    from paratrooper.scenario.file import load_jump
    from paratrooper.scenario.jump import REPORT_JUMP

    path = tmp_path / "s.toml"
    path.write_text(f"{key} = false\n", encoding="utf-8")
    jump = load_jump(path)
    assert jump.to_dict() == REPORT_JUMP.with_(name="s").to_dict()


def test_a_glide_canopys_speeds_that_rule_out_the_default_mass_are_the_files(tmp_path, capsys):
    # measured before: "--mass: must be from 7.998e-05 to 79.97 kg for the glide canopy 'glide', got 80 kg", an option
    # nobody typed, of a mass the file does not give
    text = 'altitude = 3000.0\ndeploy_altitude = 1000.0\nduration = inf\ndrag_law = "vector"\n'
    text += "[glide_canopy]\nairspeed = 100.0\nglide_ratio = 0.01\nmax_turn_rate = 30.0\n"
    line, path = refusal(tmp_path, capsys, text)
    assert line.startswith(
        f"paratrooper: error: glide_canopy in {path}: leaves the default mass out of range (must be from 7.998e-05 to "
        "79.97 kg for the glide canopy 'glide', got 80 kg"
    )
    assert line.endswith("): give mass too")


def test_a_scenario_named_by_bytes_is_refused_as_every_reader_refuses_it():
    # measured before: pathlib's "argument should be a str object or an os.PathLike object returning str, not
    # <class 'bytes'>", a TypeError naming no parameter, where read_track names its path
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    with pytest.raises(ParameterError, match=r"^scenario: must be a file name \(a str or a path\), got bytes$"):
        load_jump(b"s.toml")


@pytest.mark.parametrize(
    ("options", "named"),
    [
        (["--canopy", "sport", "--canopy-airspeed", "100", "--drag-law", "vector"], "--canopy-airspeed"),
        (
            ["--canopy", "glide", "--canopy-airspeed", "100", "--glide-ratio", "3", "--max-turn-rate", "20"],
            "--canopy-airspeed",
        ),
    ],
)
def test_typed_canopy_speeds_that_rule_out_the_default_mass_are_named_by_the_option(capsys, options, named):
    # measured before: "--mass: must be from 7.998e-05 to 79.97 kg for the glide canopy", an option nobody typed
    assert main(["simulate", "--fidelity", "fast", "--deploy-altitude", "1000", *options]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"paratrooper: error: {named}: leaves the default mass out of range (must be from ")
    assert line.endswith("): give --mass too")


BRAKED = ["--canopy", "sport", "--brakes", "1", "--brake-airspeed", "0.5", "--brake-glide-ratio", "1"]


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        # measured before: "--max-turn-rate: leaves the default mass out of range" (the first canopy option typed),
        # "--glide-ratio", "--brakes": options the bound does not depend on; under 9.81 m/s² the braked sport
        # canopy flies 3.2 kg and more, and under 0.1 m/s² 314 kg and more
        (["simulate", *BRAKED, "--max-turn-rate", "30", "--gravity", "0.1"], "--gravity"),
        (["simulate", *BRAKED, "--glide-ratio", "2.5", "--gravity", "0.1"], "--gravity"),
        (["simulate", "--canopy", "sport", "--canopy-airspeed", "60", "--gravity", "30"], "--canopy-airspeed"),
        # guide's own flight was "--mass: must be from ...", an option nobody typed
        (["guide", *BRAKED, "--gravity", "0.1", "--open-altitude", "500", "--target", "0", "0"], "--gravity"),
        (
            [
                "guide",
                "--canopy",
                "sport",
                "--airspeed",
                "60",
                "--gravity",
                "30",
                "--open-altitude",
                "500",
                "--target",
                "0",
                "0",
            ],
            "--airspeed",
        ),
    ],
)
def test_the_default_mass_ruled_out_is_named_by_the_typed_option_without_which_it_flies(capsys, argv, named):
    assert main([*argv, "--quiet"] if argv[0] == "guide" else argv) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"paratrooper: error: {named}: leaves the default mass out of range (must be from ")
    assert line.endswith("): give --mass too")


def test_an_override_that_rules_out_the_default_mass_is_the_overrides_not_the_files(tmp_path):
    # measured before: "glide_canopy in FILE: leaves the default mass out of range", of a file whose own canopy flies
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "s.toml"
    path.write_text('drag_law = "vector"\ndeploy_altitude = 1000.0\n[glide_canopy]\npreset = "mc6"\n', encoding="utf-8")
    load_jump(path)  # the file's own canopy flies the default mass
    with pytest.raises(ParameterError, match=r"^glide_canopy: leaves the default mass out of range \(must be from "):
        load_jump(path, glide_canopy={"preset": "sport", "airspeed": 100.0})


#: A braked sport canopy whose brake point flies 80 kg under 9.81 m/s² and only 314 kg and more under 0.1 m/s².
BRAKED_TABLE = '[glide_canopy]\npreset = "sport"\nbrakes = 1.0\nbrake_airspeed = 0.5\nbrake_glide_ratio = 1.0\n'


def braked_scenario(tmp_path, head: str):
    """A scenario of `head`'s keys under a gravity of 0.1 m/s², with :data:`BRAKED_TABLE`."""
    path = tmp_path / "g.toml"
    path.write_text(f'{head}drag_law = "vector"\ngravity = 0.1\n{BRAKED_TABLE}', encoding="utf-8")
    return path


def test_a_default_mass_the_files_own_gravity_rules_out_is_the_files_gravity(tmp_path, capsys):
    # measured before: "--max-turn-rate: leaves the default mass out of range" (an option the bound does not depend
    # on) and, with nothing typed, "glide_canopy in FILE": the same canopy flies 80 kg under the default gravity
    path = braked_scenario(
        tmp_path, "altitude = 1500.0\ndeploy_altitude = 1000.0\ndeploy_time = false\nduration = inf\n"
    )
    for typed in ([], ["--max-turn-rate", "30"]):
        assert main(["simulate", "--scenario", str(path), *typed]) == 2
        (line,) = capsys.readouterr().err.strip().splitlines()
        assert line.startswith(
            f"paratrooper: error: gravity in {path}: 0.1 leaves the mass out of range (must be from "
        )
    from paratrooper.scenario.file import load_jump

    assert load_jump(path, gravity=9.81).jumper.mass == 80.0  # the file's canopy carries the mass under 9.81 m/s²


def test_a_gliding_canopys_descent_too_slow_to_simulate_is_its_sink_named_by_the_option(capsys):
    # measured before: "--canopy-diameter: the descent at 0.0766 m/s ...": an option nobody typed, and the drag-only
    # rate of the canopy's drag area, where its lift carries the weight. The sport preset's trim at the typed
    # reference density, loaded to 80 kg under 0.1 m/s² and flown in the report's 1.225 kg/m³:
    import math

    from paratrooper.physics.glide import PRESETS

    sport = PRESETS["sport"]
    sink = sport.airspeed / sport.glide_ratio * math.sqrt(80.0 * 0.1 / (sport.reference_mass * 9.80665))
    sink *= math.sqrt(0.001 / 1.225)
    argv = ["simulate", "--canopy", "sport", "--gravity", "0.1", "--reference-density", "0.001", "--duration", "ground"]
    assert main(argv) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"paratrooper: error: --reference-density: the descent at {sink:.3g} m/s would take about ")


def test_a_gliding_canopys_bound_an_override_set_is_the_overrides(tmp_path):
    # measured before: "glide_canopy in FILE: the descent at 0.0164 m/s ..." of a file that flies alone, under the
    # override gravity=0.1 (and mass=0.5); and "glide_canopy: leaves the default mass out of range" of an override
    # equal to the file's canopy, where the file's gravity 0.1 rules the mass out
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    slow = tmp_path / "slow.toml"
    slow.write_text(
        'altitude = 1500.0\ndeploy_altitude = 1000.0\ndeploy_time = false\nduration = inf\ndrag_law = "vector"\n'
        '[glide_canopy]\npreset = "sport"\nreference_density = 0.001\n',
        encoding="utf-8",
    )
    load_jump(slow)
    for key, value in (("gravity", 0.1), ("mass", 0.5)):
        with pytest.raises(ParameterError, match=rf"^{key}: the descent at "):
            load_jump(slow, **{key: value})
    braked = {"preset": "sport", "brakes": 1.0, "brake_airspeed": 0.5, "brake_glide_ratio": 1.0}
    heavy = tmp_path / "g.toml"
    heavy.write_text(
        'deploy_altitude = 1000.0\ndeploy_time = false\ndrag_law = "vector"\ngravity = 0.1\n[glide_canopy]\n'
        + "".join(f"{k} = {v!r}\n".replace("'", '"') for k, v in braked.items()),
        encoding="utf-8",
    )
    with pytest.raises(ParameterError) as info:
        load_jump(heavy, glide_canopy=braked)
    assert str(info.value).startswith(f"gravity in {heavy}: 0.1 leaves the mass out of range (must be from 313.9 ")


def test_a_files_gravity_is_named_whatever_canopy_options_equal_to_its_canopy_are_typed(tmp_path, capsys):
    # measured before: "--mass: must be from 313.9 to 98060 kg", an option nobody typed
    path = braked_scenario(tmp_path, "deploy_altitude = 1000.0\ndeploy_time = false\n")
    typed = ["--canopy", "sport", "--brakes", "1", "--brake-airspeed", "0.5", "--brake-glide-ratio", "1"]
    assert main(["simulate", "--scenario", str(path), *typed]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"paratrooper: error: gravity in {path}: 0.1 leaves the mass out of range (must be from ")
    assert line.endswith("): give --mass too")


SPORT_LIGHT = 'gravity = 0.1\nmass = 0.1\nduration = 100.0\ndrag_law = "vector"\n[glide_canopy]\npreset = "sport"\n'


def test_a_mass_the_file_gives_out_of_its_canopys_range_is_the_files_mass(tmp_path, capsys):
    # measured before: "gravity in FILE: 0.1 leaves the mass out of range ...: give --mass too", of a file that
    # gives its mass (the one out of range): its own mass is named, as before the gravity was
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "light.toml"
    path.write_text(SPORT_LIGHT, encoding="utf-8")
    assert main(["simulate", "--scenario", str(path), "--quiet"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"paratrooper: error: mass in {path}: must be from 0.3568 to 98060 kg for the glide canopy ")
    with pytest.raises(ParameterError, match=rf"^mass in {path}: must be from 0.3568 to 98060 kg "):
        load_jump(path)


def test_guide_of_a_scenario_names_its_gravity_and_an_overrides_table_is_the_overrides(tmp_path, capsys):
    # measured before: guide --scenario said "glide_canopy in FILE: leaves the default mass out of range" where the
    # file's gravity set the bound (simulate named it); an override's glide_canopy.airspeed was "... in FILE"
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    path = braked_scenario(tmp_path, "duration = 100.0\n")
    assert main(["guide", "--scenario", str(path), "--target", "100", "0", "--quiet"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"paratrooper: error: gravity in {path}: 0.1 leaves the mass out of range (must be from ")
    with pytest.raises(ParameterError, match=r"^glide_canopy\.airspeed: must be a finite number"):
        load_jump(path, glide_canopy={"preset": "sport", "airspeed": 1000.0})


def test_a_preset_with_typed_canopy_options_is_checked_as_it_flies(capsys):
    # measured before: "the descent at 0.0454 m/s", the bare preset's sink at 0.5 kg under 0.1 m/s², where the typed
    # --reference-density 0.001 slows it by sqrt(0.001/1.225); and --canopy-airspeed 100 at 0.1 kg was refused by the
    # bare preset's range (its 14.83 m/s) before the typed airspeed was laid over it
    import math

    from paratrooper.physics.glide import PRESETS

    sport = PRESETS["sport"]
    sink = sport.airspeed / sport.glide_ratio * math.sqrt(0.5 * 0.1 / (sport.reference_mass * 9.80665))
    sink *= math.sqrt(0.001 / 1.225)
    argv = ["simulate", "--canopy", "sport", "--duration", "ground", "--mass", "0.5", "--gravity", "0.1"]
    assert main([*argv, "--reference-density", "0.001", "--quiet"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"paratrooper: error: --reference-density: the descent at {sink:.2g} m/s would take about ")


def test_a_scenarios_preset_by_name_takes_the_typed_canopy_options_as_a_table_does(tmp_path, capsys):
    # measured before: glide_canopy = "sport" under --canopy-airspeed 100 was checked as the bare preset ("--mass:
    # must be from 0.3568 kg ... its speeds (14.83 m/s"), where [glide_canopy] preset = "sport" flew it
    from paratrooper.cli.main import main as run
    from paratrooper.physics.glide import PRESETS

    sport = PRESETS["sport"]
    path = tmp_path / "s.toml"
    path.write_text('duration = 100.0\ndrag_law = "vector"\nglide_canopy = "sport"\n', encoding="utf-8")
    argv = ["simulate", "--scenario", str(path), "--mass", "0.5", "--gravity", "0.1", "--reference-density", "0.001"]
    assert run([*argv, "--duration", "ground", "--quiet"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    sink = sport.airspeed / sport.glide_ratio * (0.5 * 0.1 / (sport.reference_mass * 9.80665)) ** 0.5
    sink *= (0.001 / 1.225) ** 0.5  # the typed reference density, laid over the file's preset
    assert f"the descent at {sink:.2g} m/s would take about " in line
    with pytest.raises(TypeError, match=r"^argv must be a list of str"):
        run(["simulate", "--mass", 80])


def test_an_override_that_takes_the_files_canopy_away_is_named(tmp_path):
    # measured before: "drag_open in FILE: give exactly one of drag_open ...", a key the file does not give, where
    # the override glide_canopy=None took its canopy away
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "s.toml"
    path.write_text('drag_law = "vector"\nduration = 100.0\n[glide_canopy]\npreset = "sport"\n', encoding="utf-8")
    with pytest.raises(ParameterError, match=r"^glide_canopy: give exactly one of drag_open "):
        load_jump(path, glide_canopy=None)
