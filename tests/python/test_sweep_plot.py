"""sweep.png draws every variant (surfctl.sweeps.plot): passed claims as green dots, failed claims as
red crosses at their value (or at the top edge labelled "no value" when they have none), refused and
crashed variants labelled at the bottom edge, and a title and legend with the counts. The rows are
made by hand, as results.csv holds them (read back through pandas): no simulation runs."""
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from surfctl.sweeps.plot import plot_sweep, sweep_figure  # noqa: E402

pd = pytest.importorskip("pandas")

KEY = "task.desired_force"
CLAIMS = ["max_normal_force", "task_complete"]


def _row(i, force, status, passed=False, **claims):
    row = {"id": f"v{i}", KEY: force, "status": status, "passed": passed, "error": None,
           "max_normal_force": None, "task_complete": None}
    for name, (value, claim_status) in claims.items():
        row[name] = value
        row[f"claim.{name}"] = claim_status
    return row


def _rows():
    rows = [
        _row(0, 2.0, "ran", True, max_normal_force=(2.4, "pass"), task_complete=(None, "pass")),
        _row(1, 3.0, "ran", max_normal_force=(5.1, "fail"), task_complete=(None, "fail")),
        _row(2, 4.0, "ran", max_normal_force=(None, "fail"), task_complete=(None, "fail")),
        _row(3, 5.0, "refused"),
        _row(4, 6.0, "refused"),
        _row(5, 7.0, "crashed"),
    ]
    rows[3]["error"] = rows[4]["error"] = "omega*h too large"
    # Through a DataFrame, as results.csv reads back: missing values become NaN.
    return pd.DataFrame(rows).to_dict("records")


def _markers(ax):
    """(marker label, x, y) for every point drawn: scatter offsets and edge-line points."""
    pts = []
    for c in ax.collections:
        for x, y in c.get_offsets():
            pts.append((c.get_label(), float(x), float(y)))
    for line in ax.get_lines():
        for x, y in zip(line.get_xdata(), line.get_ydata()):
            pts.append((line.get_label(), float(x), float(y)))
    return pts


@pytest.fixture()
def fig():
    f = sweep_figure(_rows(), [KEY], CLAIMS)
    yield f
    plt.close(f)


def test_failed_claims_are_drawn_at_their_value_or_labelled_no_value(fig):
    force_ax, complete_ax = fig.axes[0], fig.axes[1]
    pts = _markers(force_ax)
    assert ("claim passed", 2.0, 2.4) in pts
    assert ("claim failed", 3.0, 5.1) in pts
    assert [p[1] for p in pts if p[0] == "claim failed, no value"] == [4.0]
    assert "no value" in [t.get_text() for t in force_ax.texts]
    assert force_ax.get_title() == "max_normal_force: 1 pass, 2 fail"
    # task_complete has no value column: its pass and its failures are all at the top edge.
    complete = _markers(complete_ax)
    assert sorted(p[1] for p in complete if p[0] == "claim failed, no value") == [3.0, 4.0]
    assert [p[1] for p in complete if p[0] == "claim passed, no value"] == [2.0]
    assert [t.get_text() for t in complete_ax.texts].count("no value") == 2
    assert complete_ax.get_title() == "task_complete: 1 pass, 2 fail"


def test_refused_and_crashed_variants_are_labelled_in_every_panel(fig):
    for ax in fig.axes:
        pts = _markers(ax)
        assert sorted(p[1] for p in pts if p[0] == "variant refused") == [5.0, 6.0]
        assert [p[1] for p in pts if p[0] == "variant crashed"] == [7.0]
        texts = [t.get_text() for t in ax.texts]
        assert texts.count("refused") == 2 and texts.count("crashed") == 1
        assert ax.get_xlim()[0] <= 2.0 and ax.get_xlim()[1] >= 7.0  # every variant inside the panel


def test_the_title_and_legend_count_and_name_everything(fig):
    assert fig._suptitle.get_text() == ("6 variants: 3 ran, 1 of them passed every claim, 2 refused, 1 crashed")
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        "claim passed", "claim failed", "claim failed, no value", "claim passed, no value", "variant refused",
        "variant crashed"]


def test_a_sweep_in_which_no_run_passed_shows_only_failures(tmp_path):
    rows = [_row(i, float(i), "ran", max_normal_force=(None, "fail"), task_complete=(None, "fail"))
            for i in range(9)]
    f = sweep_figure(rows, [KEY], CLAIMS)
    try:
        labels = {p[0] for ax in f.axes for p in _markers(ax)}
        assert labels == {"claim failed, no value"}
        assert f._suptitle.get_text().startswith("9 variants: 9 ran, 0 of them passed")
    finally:
        plt.close(f)
    assert plot_sweep(rows, [KEY], CLAIMS, tmp_path / "sweep.png").stat().st_size > 5_000


def test_only_refused_variants_and_a_categorical_key(tmp_path):
    rows = [{"id": "a", "plant.type": "ode", "status": "refused", "passed": False},
            {"id": "b", "plant.type": "ideal", "status": "crashed", "passed": False}]
    f = sweep_figure(rows, ["plant.type"], CLAIMS)
    try:
        (ax,) = f.axes
        assert [t.get_text() for t in ax.get_xticklabels()] == ["ode", "ideal"]
        assert {(p[0], p[1]) for p in _markers(ax)} == {("variant refused", 0.0), ("variant crashed", 1.0)}
        assert "no run produced claim values" in [t.get_text() for t in ax.texts]
    finally:
        plt.close(f)
    assert np.isfinite(plot_sweep(rows, ["plant.type"], CLAIMS, tmp_path / "s.png").stat().st_size)
