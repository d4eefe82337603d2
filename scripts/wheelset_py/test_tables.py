"""The CSV reader, the normal-force helpers and the report's HTML, on small made-up inputs (no tool needed)."""
import numpy as np

from wheelset_py import report
from wheelset_py.tables import flange_normal_force, read_csv, wheel_normal_forces


def test_read_csv_columns_units_empty_and_text(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("# a comment\n# another\nside,t [s],N_left [N],gap [m]\nleft,0,1.5,\nright,0.25,-2e3,0.001\n")
    cols, units = read_csv(p)
    assert list(cols) == ["side", "t", "N_left", "gap"]
    assert units == {"side": "", "t": "s", "N_left": "N", "gap": "m"}
    assert cols["side"].tolist() == ["left", "right"]
    assert cols["t"].dtype == float and cols["t"].tolist() == [0.0, 0.25]
    assert cols["N_left"].tolist() == [1.5, -2000.0]
    assert np.isnan(cols["gap"][0]) and cols["gap"][1] == 0.001


def test_read_csv_header_only(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("amplitude [m],conicity [-]\n")
    cols, _ = read_csv(p)
    assert len(cols["amplitude"]) == 0


def test_wheel_normal_forces_add_the_tread_contact_in_two_point_contact():
    d = {"N_left": np.array([10.0, 20.0, 30.0]), "N_right": np.array([1.0, 2.0, 3.0]),
         "contact_mode": np.array([0.0, 1.0, 2.0]), "N_second": np.array([100.0, 200.0, 300.0])}
    left, right = wheel_normal_forces(d)
    assert left.tolist() == [10.0, 220.0, 30.0]
    assert right.tolist() == [1.0, 2.0, 303.0]
    assert flange_normal_force(d).tolist() == [0.0, 20.0, 3.0]


def test_html_embeds_figures_and_renders_tables(tmp_path):
    (tmp_path / "f.png").write_bytes(b"\x89PNG not really")
    md = "# T\n\n| a | b |\n|---|---|\n| 1 | **2** |\n\n![A figure](f.png)\n\n*caption*\n"
    html = report.html_text(md, str(tmp_path))
    assert "<h1>T</h1>" in html and "<td><strong>2</strong></td>" in html
    assert '<figure><img alt="A figure" src="data:image/png;base64,iVBORyBub3QgcmVhbGx5"' in html
    assert "<em>caption</em>" in html
