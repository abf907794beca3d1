import csv
import io
import json
import math
import subprocess
import sys

import pytest

from rollover_core.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_bump_json_has_the_documented_keys(capsys):
    code, out, _ = run(capsys, "bump", "--json")
    data = json.loads(out)
    assert code == 0
    assert set(data) == {"phi0_deg", "phi1_deg", "phi2_deg", "rollover", "critical_dz_m", "formulation"}
    assert data["phi2_deg"] == pytest.approx(76.385, abs=0.0005)
    assert data["critical_dz_m"] == pytest.approx(0.1096, abs=0.00005)


def test_bump_takes_variables_and_formulation(capsys):
    code, out, _ = run(capsys, "bump", "--json", "--formulation", "thesis", "dz=0.2")
    data = json.loads(out)
    assert data["rollover"] is True and data["formulation"] == "thesis"


def test_bump_text_output(capsys):
    code, out, _ = run(capsys, "bump", "rG_z=1.0")
    assert code == 0 and "phi2" in out and "critical dz" in out


@pytest.mark.parametrize("argv, words", [
    (["bump", "height=2"], "unknown variable 'height'"),
    (["bump", "rG_z=tall"], "not a number"),
    (["bump", "rG_z"], "NAME=VALUE"),
    (["bump", "load_m=-5"], "load_m"),
    (["bump", "rG_z=nan"], "finite"),
    (["bump", "--formulation", "guess"], "formulation"),
    (["sweep", "height", "0", "1", "3"], "unknown variable"),
    (["sweep", "dz", "0", "1", "1"], "at least 2"),
    (["frobnicate"], "invalid choice"),
])
def test_bad_input_gets_one_line_and_status_2(capsys, argv, words):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1
    assert words in err


def test_sweep_prints_csv_and_draws_svg(capsys, tmp_path):
    svg = tmp_path / "sweep.svg"
    code, out, _ = run(capsys, "sweep", "dz", "0", "0.12", "7", "rG_z=1.5", "--svg", str(svg))
    rows = list(csv.DictReader(io.StringIO(out)))
    assert code == 0 and len(rows) == 7
    assert list(rows[0]) == ["dz", "phi1_deg", "phi2_deg", "rollover"]
    assert float(rows[0]["phi2_deg"]) == pytest.approx(71.385, abs=1e-3)
    assert rows[-1]["rollover"] == "true"
    text = svg.read_text()
    assert text.lstrip().startswith("<?xml") and "<svg" in text
    # Every axis names its unit; the title is the chart's own, wrapped to fit.
    assert ">drop height d [m]<" in text and ">tilt angle [°]<" in text
    assert "Tilt against the drop height d" in text


def test_critical_finds_the_highest_cg(capsys):
    code, out, _ = run(capsys, "critical", "--json", "rG_z", "0.2", "5")
    data = json.loads(out)
    assert code == 0 and 2.0 < data["critical_value"] < 4.0


def test_module_entry_point():
    done = subprocess.run([sys.executable, "-m", "rollover_core", "bump", "--json"], capture_output=True, text=True,
                          check=True)
    assert json.loads(done.stdout)["formulation"] == "impulse"


def test_bump_takes_the_operating_conditions_and_the_side(capsys):
    _, out, _ = run(capsys, "bump", "--json", "heel_deg=2")
    heeled = json.loads(out)
    assert set(heeled) == {"phi0_deg", "phi1_deg", "phi2_deg", "rollover", "critical_dz_m", "formulation"}
    assert heeled["critical_dz_m"] == pytest.approx(0.0889, abs=0.00005)  # docs/model.md, 2° toward the bump
    _, out, _ = run(capsys, "bump", "--json", "heel_deg=2", "--side", "A")
    away = json.loads(out)
    _, out, _ = run(capsys, "bump", "--json", "heel_deg=-2")
    mirrored = json.loads(out)
    assert away["phi2_deg"] == pytest.approx(mirrored["phi2_deg"], abs=1e-9)
    assert away["phi2_deg"] < heeled["phi2_deg"]
    _, out, _ = run(capsys, "bump", "--json", f"lat_g={math.tan(math.radians(2.0))}")
    assert json.loads(out)["phi2_deg"] == pytest.approx(heeled["phi2_deg"], abs=1e-9)


def test_sweep_and_critical_over_a_condition(capsys, tmp_path):
    import csv
    import io

    svg = tmp_path / "heel.svg"
    code, out, _ = run(capsys, "sweep", "heel_deg", "-3", "3", "7", "--svg", str(svg))
    rows = list(csv.DictReader(io.StringIO(out)))
    assert code == 0 and [float(r["heel_deg"]) for r in rows] == [-3, -2, -1, 0, 1, 2, 3]
    phi2 = [float(r["phi2_deg"]) for r in rows]
    assert phi2 == sorted(phi2) and phi2[3] == pytest.approx(76.385, abs=0.0005)
    assert svg.read_text().startswith("<?xml")
    code, out, _ = run(capsys, "critical", "heel_deg", "0", "10", "--json")
    assert json.loads(out)["critical_value"] == pytest.approx(6.435, abs=0.001)


def test_conditions_out_of_range_name_the_variable(capsys):
    code, _, err = run(capsys, "bump", "heel_deg=45")
    assert code == 2 and err.startswith("error: heel_deg: must be finite and within ±30°")
    code, _, err = run(capsys, "bump", "lat_g=2")
    assert code == 2 and err.startswith("error: lat_g: must be finite and within ±1 g")
