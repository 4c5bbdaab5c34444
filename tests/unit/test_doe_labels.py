"""DOE plot labels in words with units, and the derived x axes of ``[doe.plot] x_axis``
(lvmdo.study.doe_labels): the altitude of the Vega performance map, the apogee and perigee of
the Delta III GTO, checked by hand against the numbers written in the study files."""
from pathlib import Path

import matplotlib
import matplotlib.figure
import pytest

from lvmdo.errors import StudyError
from lvmdo.reports.doe_report import _x_of, plot_spec, write_plots
from lvmdo.study import load_study
from lvmdo.study.doe_labels import axis_label, value_label

ROOT = Path(__file__).resolve().parents[2]
PERFMAP = ROOT / "studies" / "doe_vega_perfmap.toml"
APOGEE = ROOT / "studies" / "doe_delta3_apogee.toml"


def test_labels_in_words_with_units():
    assert value_label("target.inc", [5.4, "deg"]) == "target inclination 5.4°"
    assert value_label("vehicle.payload_mass", [4.5, "t"]) == "payload mass 4.5 t"  # the unit as written
    assert value_label("stages", 3) == "stages 3"  # a linked factor's own label
    assert value_label("design.approach", "coupled") == "design approach coupled"
    assert axis_label("target.a", "km") == "target semi-major axis [km]"
    assert axis_label("payload_mass") == "payload mass [kg]"  # a case-table number, SI kg
    assert axis_label("apogee_km") == "apogee [km]"  # a trailing unit of a linked factor's label
    assert axis_label("staging.isp.*", "s") == "specific impulse (every stage) [s]"
    assert axis_label("staging.structural_ratio.1") == "structural ratio of stage 2"
    assert axis_label("phases.3.segments") == "phases.3.segments"  # no name known: the key


def test_perfmap_plots_payload_against_altitude():
    study = load_study(PERFMAP)
    design = study.doe._design
    plot = plot_spec(design, dict(study.doe.plot), design.base_kind)
    assert plot["x"] == "target.a" and plot["x_axis"] == "altitude"
    records = {c.index: {"case": c.index, "status": "optimal", "factors": c.factors} for c in design.cases}
    x_of, label = _x_of(design, plot)
    assert label == "altitude a - R_E [km]"
    # by hand: the study's target.a = 6678.137 km is R_E + 300 km with R_E = 6378.137 km (WGS-84)
    first = records[0]
    assert first["factors"]["target.a"] == [6678.137, "km"]
    assert x_of(first) == pytest.approx(6678.137 - 6378.137, abs=1e-9)
    assert sorted({round(x_of(r), 9) for r in records.values()}) == [300.0, 600.0, 900.0, 1200.0]


def test_apogee_and_perigee_axes_of_the_delta3_gto():
    study = load_study(APOGEE, ['doe.plot.x_axis="apogee_altitude"'])
    design = study.doe._design
    case = next(c for c in design.cases if c.factors["apogee_km"] == 35000)
    rec = {"case": case.index, "factors": case.factors}
    x_of, label = _x_of(design, plot_spec(design, dict(study.doe.plot), design.base_kind))
    assert label == "apogee altitude [km]"
    # by hand: a (1 + e) - R_E = 23968.0779 km x 1.726385 - 6378.137 km = 34999.993 km, the case's
    # apogee_km label (35000) to the 6 digits of its e
    assert x_of(rec) == pytest.approx(23968.0779 * 1.726385 - 6378.137, abs=1e-6)
    assert x_of(rec) == pytest.approx(35000.0, abs=0.01)
    study = load_study(APOGEE, ['doe.plot.x_axis="perigee_altitude"'])
    design = study.doe._design
    x_of, _ = _x_of(design, plot_spec(design, dict(study.doe.plot), design.base_kind))
    # the thesis's GTO perigee radius 6558.02 km (Eqs 4.61-4.66, the study's comment) - R_E
    assert x_of(rec) == pytest.approx(6558.02 - 6378.137, abs=0.01)


def test_figure_text(tmp_path, monkeypatch):
    """The axis labels and the legend of the drawn performance map (captured when it is saved)."""
    study = load_study(PERFMAP)
    design = study.doe._design
    plot = plot_spec(design, dict(study.doe.plot), design.base_kind)
    plot["marks"] = [tuple(m) for m in study.doe.marks]
    records = {c.index: {"case": c.index, "status": "optimal", "factors": c.factors,
                         "payload_mass": 2000.0 - c.index} for c in design.cases}
    seen = {}
    original = matplotlib.figure.Figure.savefig

    def savefig(fig, *args, **kwargs):
        ax = fig.axes[0]
        seen.update(x=ax.get_xlabel(), y=ax.get_ylabel(), legend=[t.get_text() for t in ax.get_legend().get_texts()],
                    star=[tuple(line.get_xydata()[0]) for line in ax.get_lines() if line.get_marker() == "*"])
        return original(fig, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    (path,) = write_plots(design, records, plot, tmp_path)
    assert path.is_file()
    assert seen["x"] == "altitude a - R_E [km]" and seen["y"] == "payload mass [kg]"
    assert seen["legend"] == ["target inclination 5.4°", "target inclination 70°", "target inclination 98.5°"]
    assert seen["star"] == [(750.0, 1354.0)]  # the thesis's SSO point (Sec 4.3.6) on the altitude axis


@pytest.mark.parametrize("override, problem", [
    ('doe.plot.x_axis="height"', "unknown axis 'height'"),
    ('doe.plot.x_axis="apogee_altitude"', "needs target.a and target.e in every case"),  # circular: no e
])
def test_bad_x_axis_is_one_line(override, problem):
    with pytest.raises(StudyError) as info:
        load_study(PERFMAP, [override])
    e = info.value
    assert e.field == "doe.plot.x_axis" and problem in e.problem
    assert e.allowed == "value, altitude, perigee_altitude, apogee_altitude"
    assert "\n" not in e.one_line()
