"""The viewer in a real headless browser (Debian's chromium driven by Playwright): it loads without console
errors, plays, the scrubber and the strategy picker change the drawn body, and a screenshot shows the hand
where the trajectory table puts it (the projection computed here in Python from the camera the page reports)."""
from __future__ import annotations

import io
import shutil
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread

from reachlab.figures.strategy_style import DEFAULT_STYLES
from reachlab.ingest.layout import load_trajectory, load_trials
from reachlab.simulation.runner import read_run_trajectory
from reachlab.io.force_plates import read_grf_mot
from reachlab.viewer.clips import POINTS, Clip, table_points
from reachlab.viewer.pack import POINT_STEP_M
from reachlab.viewer.page import GRF_COLOR, GRF_M_PER_N, write_page
from reachlab.viewer.study import read_run_records

sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
if not Path(CHROMIUM).is_file():
    pytest.skip("no chromium on this machine (Debian: apt-get install -y chromium; .ci/run installs it)",
                allow_module_level=True)
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


@pytest.fixture(scope="module")
def page_file(view_study, tmp_path_factory):
    raw, processed, sims = view_study
    out = tmp_path_factory.mktemp("view_browser") / "viewer.html"
    # a comparison-like view: the processed folder's trial with the simulations folder's runs
    from reachlab.viewer.page import write_page
    from reachlab.viewer.source import Source, study_clips

    write_page(study_clips(Source("comparison", processed, sims)), out, title="test", synthetic=True)
    return out


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


def _open(browser, path):
    """A 1200 × 900 page of ``path``, ready, collecting console errors/warnings in ``.problems``."""
    pg = browser.new_page(viewport={"width": 1200, "height": 900}, device_scale_factor=1)
    pg.problems = []
    pg.on("console", lambda m: pg.problems.append(f"{m.type}: {m.text}") if m.type in ("error", "warning") else None)
    pg.on("pageerror", lambda e: pg.problems.append(f"pageerror: {e}"))
    pg.goto(path.as_uri())
    pg.wait_for_function("window.rlViewer && window.rlViewer.ready", timeout=30000)
    return pg


@pytest.fixture
def page(browser, page_file):
    pg = _open(browser, page_file)
    yield pg
    pg.close()


def _pick(pg, selector: str, value: str) -> None:
    """Choose ``value`` in a picker and wait until the page has drawn that selection."""
    pg.select_option(selector, value)
    pg.evaluate("rlViewer.settled()")


def _screen(pg) -> np.ndarray:
    return imread(io.BytesIO(pg.screenshot()), format="png")[..., :3]


def _canvas_origin(pg) -> tuple[float, float]:
    return tuple(pg.evaluate("(() => { const c = document.getElementById('scene'), r = c.getBoundingClientRect();"
                             " return [r.left + c.clientLeft, r.top + c.clientTop]; })()"))


def _project(cam: dict, p) -> tuple[float, float]:
    """The page's orthographic camera, written out here: screen = centre ± scale · ((p − c)·right, (p − c)·up)."""
    q = np.asarray(p, float) - np.asarray(cam["center"])
    return (cam["width"] / 2 + cam["scale"] * q @ np.asarray(cam["right"]),
            cam["height"] / 2 - cam["scale"] * q @ np.asarray(cam["up"]))


def _colour_at(img, xy, origin) -> np.ndarray:
    x, y = int(round(origin[0] + xy[0])), int(round(origin[1] + xy[1]))
    return img[y - 1:y + 2, x - 1:x + 2].reshape(-1, 3)


def _has_colour(img, xy, origin, colour, tol=0.08) -> bool:
    return bool(np.min(np.abs(_colour_at(img, xy, origin) - np.asarray(to_rgb(colour))).max(axis=1)) < tol)


def _fingertip(table, t_s) -> np.ndarray:
    """The end effector (the fingertip) at ``t_s``: the table's hand columns (min jerk has no landmarks)."""
    f = int(round(t_s / float(np.median(np.diff(table["time_s"])))))
    f = min(max(f, 0), len(table) - 1)
    return table[[f"hand_{a}_m" for a in "xyz"]].to_numpy()[f]


def test_loads_without_console_errors(page):
    assert page.evaluate("rlViewer.visible().map(v => v.kind)") == ["sim", "sim", "trial"]
    assert page.evaluate("rlViewer.frames") >= 1
    assert page.problems == []


def test_the_page_decodes_the_data_as_written(page, view_study):
    """Every coordinate and curve the page draws, for every frame, is the trajectory table's to the quantisation."""
    _, processed, _ = view_study
    table = load_trajectory(processed, "S01_middle_1")
    got = page.evaluate("rlViewer.clipData('S01_middle_1')")
    pts = np.reshape(got["points"], (len(table), len(POINTS), 3))
    np.testing.assert_allclose(pts, table_points(table), atol=POINT_STEP_M / 2 + 1e-6)
    np.testing.assert_allclose(got["curves"]["knee_flex"], np.degrees(table["q_knee_flex"]), atol=0.01)
    np.testing.assert_allclose(got["curves"]["power"], table["total_abs_power_W"],
                               atol=float(table["total_abs_power_W"].abs().max()) / 30000)


def test_the_page_decodes_swings_over_the_whole_int16_range(browser, tmp_path):
    """A curve that jumps from −max to +max in one sample (a difference beyond int16, wrapped) decodes exactly."""
    n = 50
    square = np.where(np.arange(n) % 2 == 0, -1.0, 1.0) * 250.0
    pts = np.zeros((n, len(POINTS), 3)) + np.linspace(0, 1, len(POINTS) * 3).reshape(1, len(POINTS), 3)
    pts[::2, 0, 0], pts[1::2, 0, 0] = -3.2, 3.2  # ±3.2 m: a 6.4 m jump per frame
    clip = Clip(pts, {"power": square}, 0.01, {"kind": "trial", "id": "square", "subject": "S", "target": "high",
                                               "trial": 1, "onset_idx": 0, "contact_idx": n - 1, "bos": None})
    path = write_page([clip], tmp_path / "square.html", title="square")
    pg = browser.new_page()
    pg.goto(path.as_uri())
    pg.wait_for_function("window.rlViewer && window.rlViewer.ready", timeout=30000)
    got = pg.evaluate("rlViewer.clipData('square')")
    pg.close()
    np.testing.assert_allclose(np.reshape(got["points"], pts.shape), pts, atol=POINT_STEP_M / 2 + 1e-6)
    np.testing.assert_allclose(got["curves"]["power"], square, atol=250.0 / 32000)


def test_playing_advances_the_animation(page):
    t0, n0 = page.evaluate("rlViewer.time()"), page.evaluate("rlViewer.frames")
    page.click("#play")
    page.wait_for_function(f"rlViewer.time() > {t0} + 0.2", timeout=10000)
    page.click("#play")
    assert page.evaluate("rlViewer.frames") > n0 + 3
    assert page.problems == []


def test_scrubber_moves_the_body(page):
    before = page.evaluate("rlViewer.handScreen()")
    page.eval_on_selector("#scrub", "(el) => { el.value = String(Math.round(rlViewer.duration() * 700)); "
                          "el.dispatchEvent(new Event('input')); }")
    assert page.evaluate("rlViewer.time()") == pytest.approx(0.7 * page.evaluate("rlViewer.duration()"), abs=2e-3)
    after = page.evaluate("rlViewer.handScreen()")
    assert np.max(np.abs(np.subtract(after, before))) > 20  # px: every hand has moved


def test_screenshot_shows_the_hand_where_the_data_puts_it(page, view_study):
    raw, processed, _ = view_study
    table = load_trajectory(processed, "S01_middle_1")
    row = load_trials(processed).set_index("trial_id").loc["S01_middle_1"]
    _pick(page, "#strategy", "none")
    assert [v["kind"] for v in page.evaluate("rlViewer.visible()")] == ["trial"]
    black = DEFAULT_STYLES.style("experiment").color
    at = {}
    for name in ("onset_s", "contact_s"):
        page.evaluate(f"rlViewer.setTime({float(row[name])})")
        cam, origin, img = page.evaluate("rlViewer.camera()"), _canvas_origin(page), _screen(page)
        at[name] = (img, origin, _project(cam, _fingertip(table, float(row[name]))))
        assert _has_colour(img, at[name][2], origin, black), name
    (img, origin, start), (_, _, end) = at["onset_s"], at["contact_s"]
    assert np.hypot(start[0] - end[0], start[1] - end[1]) > 15  # the check can tell the two times apart
    assert not _has_colour(img, end, origin, black)  # at onset, nothing is drawn where the hand will be
    # the ground reaction at the COP, from the plate file: 60 % along its shaft is drawn in its colour
    plate = read_grf_mot(next((raw / "plates").glob(f"{row['source'][:-4]}_grf.mot")))
    cam = page.evaluate("rlViewer.camera()")
    i = int(np.argmin(np.abs(plate[0].time_s - float(row["onset_s"]))))
    force = sum(p.grf_N[i] for p in plate)
    cop = sum(p.grf_N[i, 2] * p.cop_m[i] for p in plate) / force[2]
    mid = _project(cam, np.r_[cop[:2], 0.0] + 0.6 * GRF_M_PER_N * force)
    assert _has_colour(img, mid, origin, GRF_COLOR, tol=0.15)


def test_changing_the_strategy_changes_the_drawn_body(page, view_study):
    _, processed, sims = view_study
    recs = {r["spec"]["cost"]: r for r in read_run_records(sims)}
    onset_s = float(load_trials(processed).set_index("trial_id").loc["S01_middle_1", "onset_s"])
    _pick(page, "#trial", "1")
    shots = {}
    for cost in ("error", "min-jerk"):
        _pick(page, "#strategy", cost)
        vis = page.evaluate("rlViewer.visible()")
        assert [v["cost"] for v in vis if v["kind"] == "sim"] == [cost]
        t = onset_s + 0.3  # 0.3 s into the simulated reach, which starts at the trial's onset
        page.evaluate(f"rlViewer.setTime({t})")
        cam, origin, img = page.evaluate("rlViewer.camera()"), _canvas_origin(page), _screen(page)
        sim = read_run_trajectory(Path(sims) / recs[cost]["trajectory"])
        hand = _project(cam, _fingertip(sim, 0.3))
        assert _has_colour(img, hand, origin, DEFAULT_STYLES.style(cost).color), cost
        shots[cost] = img
    assert np.abs(shots["error"] - shots["min-jerk"]).max() > 0.5
    assert page.problems == []


def test_camera_presets_change_the_projection(page):
    page.click("#cam-top")
    top = page.evaluate("rlViewer.camera()")
    assert top["up"] == pytest.approx([0, 1, 0], abs=1e-9) and top["right"] == pytest.approx([1, 0, 0], abs=1e-9)
    page.click("#cam-frontal")
    front = page.evaluate("rlViewer.camera()")
    assert front["right"] == pytest.approx([0, 1, 0], abs=1e-9) and front["up"] == pytest.approx([0, 0, 1], abs=1e-9)


@pytest.fixture(scope="module")
def marker_page(browser, marker_study, tmp_path_factory):
    from reachlab.viewer.study import trial_clips

    raw, processed = marker_study
    clips = trial_clips(processed, subjects_csv=raw / "subjects.csv")
    path = write_page(clips, tmp_path_factory.mktemp("view_markers") / "viewer.html", title="markers", synthetic=True)
    pg = _open(browser, path)
    yield pg, next(c for c in clips if c.info["id"] == "S01_middle_1")
    pg.close()


def _isolated(screen: np.ndarray) -> int:
    """The marker whose screen position is furthest from every other marker's (of either set)."""
    others = np.concatenate([screen, screen])                     # measured then model, (2M, 2)
    d = np.linalg.norm(screen[:, None] - others[None], axis=2)
    m = len(screen)
    d[np.arange(m), np.arange(m)] = d[np.arange(m), m + np.arange(m)] = np.inf   # itself and its model twin
    return int(np.argmax(d.min(axis=1)))


def test_a_measured_marker_is_drawn_where_the_data_puts_it(marker_page):
    from reachlab.viewer.page import MARKER_PX, MEASURED_MARKER_COLOR, MODEL_MARKER_COLOR

    pg, clip = marker_page
    f = clip.info["onset_idx"] + 40                               # mid-reach: the arm away from the trunk
    pg.evaluate(f"rlViewer.setTime({f * clip.dt_s})")
    assert pg.evaluate("rlViewer.visible()")[0]["frame"] == f
    cam, origin, img = pg.evaluate("rlViewer.camera()"), _canvas_origin(pg), _screen(pg)
    measured = np.array([_project(cam, p) for p in clip.markers["measured"][f]])
    model = np.array([_project(cam, p) for p in clip.markers["model"][f]])
    k = _isolated(measured)
    others = np.delete(np.concatenate([measured, model]), [k, len(measured) + k], axis=0)
    assert np.linalg.norm(others - measured[k], axis=1).min() > 4 * MARKER_PX + 8   # its ring is its own
    ring = [measured[k] + (MARKER_PX + 1) * np.array(u) for u in ((1, 0), (-1, 0), (0, 1), (0, -1))]
    drawn = sum(_has_colour(img, xy, origin, MEASURED_MARKER_COLOR, tol=0.2) for xy in ring)
    assert drawn >= 3, clip.markers["labels"][k]
    assert _has_colour(img, model[k], origin, MODEL_MARKER_COLOR, tol=0.1)     # the model's disc at its own place
    far = measured[k] + np.array([3 * MARKER_PX + 6, 0.0])          # beyond the ring: not its colour
    assert not _has_colour(img, far, origin, MEASURED_MARKER_COLOR, tol=0.2)
    assert "marker RMSE" in pg.inner_text("#info") and pg.problems == []


def test_the_page_decodes_the_markers_as_written(marker_page):
    pg, clip = marker_page
    got = pg.evaluate("rlViewer.clipData('S01_middle_1')")["markers"]
    for kind in ("measured", "model"):
        np.testing.assert_allclose(np.reshape(got[kind], clip.markers[kind].shape), clip.markers[kind],
                                   atol=POINT_STEP_M / 2 + 1e-6)
