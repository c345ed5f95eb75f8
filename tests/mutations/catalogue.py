"""The planted single-point bugs of the mutation study (tests/MUTATIONS.md; replayed by tests/mutations/replay.py).

Each is one exact text of one module replaced by another, with the tests that should catch it (the
module's mirrored test file and its neighbours: a targeted selection, not the whole suite).
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Mutation:
    id: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]
    kind: str
    what: str
    workers: int = 1


def _m(id, path, old, new, tests, kind, what, workers=1):
    return Mutation(id, path, old, new, tuple(tests.split()), kind, what, workers)


ING = "tests/ingest/test_pipeline.py tests/ingest/test_layout.py"
MUTATIONS = (
    # --- ingest (9)
    _m("M01", "reachlab/ingest/layout.py", '"sem": sd / math.sqrt(n) if n >= 2', '"sem": sd / math.sqrt(n - 1) if n >= 2',
       "tests/ingest/test_layout.py", "quantity", "target_summary SEM over √(n−1)"),
    _m("M02", "reachlab/ingest/layout.py", "sd = float(np.std(x, ddof=1)) if n >= 2",
       "sd = float(np.std(x, ddof=0)) if n >= 2", "tests/ingest/test_layout.py",
       "quantity", "target_summary SD with ddof 0"),
    _m("M03", "reachlab/ingest/pipeline.py", '"onset_s": float(t[events.onset] - t[0])',
       '"onset_s": float(t[events.onset])', ING, "quantity", "onset_s not relative to the trial's first sample"),
    _m("M04", "reachlab/ingest/pipeline.py", "    if window > trial.n_samples:", "    if window >= trial.n_samples:",
       ING, "boundary", "a trial of exactly the window length refused"),
    _m("M05", "reachlab/ingest/pipeline.py", "    if cfg.order >= window:", "    if cfg.order > window:", ING,
       "boundary", "order equal to the window accepted"),
    _m("M06", "reachlab/ingest/plausibility.py", "        if per_kg > bound:", "        if per_kg > 1.5 * bound:",
       "tests/ingest/test_plausibility.py", "constant", "moment bound 1.5× too loose"),
    _m("M07", "reachlab/ingest/layout.py", "            x = x[np.isfinite(x)]\n", "",
       "tests/ingest/test_layout.py", "count", "n counts the NaN subject means too"),
    _m("M08", "reachlab/settings/ingest.py", "return n + 1 if n % 2 == 0 else n", "return n - 1 if n % 2 == 0 else n",
       "tests/settings/test_ingest.py tests/ingest/test_pipeline.py", "boundary", "window_s rounded down to odd"),
    _m("M09", "reachlab/io/sensor_trial.py", "    if len(rows) < min_samples:", "    if len(rows) <= min_samples:",
       "tests/io/test_sensor_trial.py", "boundary", "a file of exactly min_samples rows refused"),
    # --- synth (7)
    _m("M10", "reachlab/synth/sensors.py", "ORIENTATION_NOISE_RAD = float(deg_to_rad(0.5))",
       "ORIENTATION_NOISE_RAD = float(deg_to_rad(5.0))", "tests/synth/test_sensors.py tests/synth/test_cohort.py",
       "constant", "orientation noise 5° not 0.5°"),
    _m("M11", "reachlab/synth/sensors.py", "POSITION_NOISE_M = float(mm_to_m(1.8))",
       "POSITION_NOISE_M = float(mm_to_m(0.18))", "tests/synth/test_sensors.py tests/synth/test_cohort.py",
       "constant", "position noise 0.18 mm not 1.8 mm"),
    _m("M12", "reachlab/synth/cohort.py", "styles[k], children[k + 1],", "styles[k], children[1],",
       "tests/synth/test_cohort.py", "stream", "every subject drawn from subject 1's stream"),
    _m("M13", "reachlab/synth/cohort.py",
       "rng, noise_rng = np.random.default_rng(motion_seq), np.random.default_rng(noise_seq)",
       "rng, noise_rng = np.random.default_rng(motion_seq), np.random.default_rng(motion_seq)",
       "tests/synth/test_cohort.py", "stream", "the noise stream is the motion stream"),
    _m("M14", "reachlab/synth/subject_style.py", '{"high": (58.7, 17.9 * 15**0.5)', '{"high": (85.7, 17.9 * 15**0.5)',
       "tests/synth/test_subject_style.py", "constant", "Table 3 COM AP mean of the high target mistyped"),
    _m("M15", "reachlab/synth/subject_style.py", "z = (z - z.mean(axis=0)) / z.std(axis=0, ddof=1)",
       "z = (z - z.mean(axis=0)) / z.std(axis=0, ddof=0)", "tests/synth/test_subject_style.py", "quantity",
       "style scores standardised with ddof 0"),
    _m("M16", "reachlab/synth/cohort.py", "lo, hi = body.lower[i] * 0.9, body.upper[i] * 0.9",
       "lo, hi = body.lower[i] * 0.9, body.upper[i] * 1.1", "tests/synth/test_cohort.py", "boundary",
       "synthetic postures allowed beyond the upper limit"),
    # --- report (6)
    _m("M17", "reachlab/report/cells.py", 'return "∞" if x > 0 else "-∞"', 'return "∞"', "tests/report/test_cells.py",
       "format", "−∞ printed as ∞"),
    _m("M18", "reachlab/report/cells.py", "if x != 0 and not 1e-3 <= abs(x) < 1e6:",
       "if x != 0 and not 1e-3 < abs(x) < 1e6:", "tests/report/test_cells.py", "boundary",
       "0.001 printed in scientific notation"),
    _m("M19", "reachlab/report/summary.py", "sum(bool(x) for x in h if not pd.isna(x))",
       "sum(1 for x in h if not pd.isna(x))", "tests/report/test_summary.py", "count",
       "claims held counts every evaluated variant"),
    _m("M20", "reachlab/report/summary.py", "        if len(bad) > MAX_LISTED:", "        if len(bad) >= MAX_LISTED:",
       "tests/report/test_summary.py", "boundary", "exactly MAX_LISTED problems cut short"),
    _m("M21", "reachlab/report/cells.py", "        return \"\"\n    if math.isinf(x):",
       "        return \"nan\"\n    if math.isinf(x):", "tests/report/test_cells.py", "format", "NaN printed as 'nan'"),
    _m("M22", "reachlab/stats/textfmt.py", '''        return "" if math.isnan(float(x)) else fmt(float(x))''',
       '''        return "nan" if math.isnan(float(x)) else fmt(float(x))''', "tests/stats/test_textfmt.py",
       "format", "NaN cells of the CSV/Markdown/LaTeX tables printed as 'nan'"),
    # --- simulation (9)
    _m("M23", "reachlab/simulation/costs.py", '"power": {"high": 1e-8 * 1e6,', '"power": {"high": 1e-7 * 1e6,',
       "tests/simulation/test_costs.py", "constant", "λ₀ preset of power, high target, ×10"),
    _m("M24", "reachlab/simulation/costs.py", '"com": {"high": 7e3, "middle": 1e3, "low": 1e2}',
       '"com": {"high": 7e3, "middle": 1e4, "low": 1e2}', "tests/simulation/test_costs.py", "constant",
       "λ₀ preset of COM, middle target, ×10"),
    _m("M25", "reachlab/simulation/costs.py", 'return {"tau": ev.qd, "qd": ev.tau}  # diagonal partials (N, 36)\n\n\n',
       'return {"tau": ev.qd, "qd": ev.qd}  # diagonal partials (N, 36)\n\n\n', "tests/simulation/test_costs.py",
       "sign", "power's partial with respect to θ̇ wrong"),
    _m("M26", "reachlab/simulation/runner.py", '"initial_posture": self.initial_posture, "start": self.start,',
       '"initial_posture": self.initial_posture, "start": 0,', "tests/simulation/test_runner.py", "cache key",
       "the start missing from the run key"),
    _m("M27", "reachlab/simulation/runner.py", '"cost": self.cost.text, "initial_posture": self.initial_posture,',
       '"cost": self.cost.text, "initial_posture": None,', "tests/simulation/test_runner.py", "cache key",
       "the start posture missing from the run key"),
    _m("M28", "reachlab/simulation/runner.py", '"plugins": self.cost.digest,', '"plugins": "",',
       "tests/simulation/test_runner.py", "cache key", "the plug-in's code missing from the run key"),
    _m("M29", "reachlab/simulation/outcome.py", "ok = err_m <= tol_m and violation <= 1e-9",
       "ok = err_m < tol_m and violation <= 1e-9", "tests/simulation/test_outcome.py", "boundary",
       "a final error of exactly the tolerance not converged"),
    _m("M30", "reachlab/simulation/runner.py", '"mass_kg": self.mass_kg, "height_m": self.height_m, "sex": self.sex,',
       '"mass_kg": self.mass_kg, "height_m": self.height_m,', "tests/simulation/test_runner.py", "cache key",
       "the sex missing from the run key"),
    _m("M31", "reachlab/body/anthropometry.py", 'MIXED_WEIGHTS = {"male": 7 / 15, "female": 8 / 15}',
       'MIXED_WEIGHTS = {"male": 8 / 15, "female": 7 / 15}', "tests/body/test_anthropometry.py", "constant",
       "the paper's 7 men / 8 women swapped"),
    # --- stats (4)
    _m("M32", "reachlab/stats/ttest.py", "return _Summary(float(x.mean()), s, s / math.sqrt(x.size), int(x.size)",
       "return _Summary(float(x.mean()), s, s / math.sqrt(x.size - 1), int(x.size)", "tests/stats/test_ttest.py",
       "quantity", "sample SEM over √(n−1)"),
    _m("M33", "reachlab/stats/agreement.py", "nrmse = rmse / span if span > 0 else math.nan",
       "nrmse = rmse / (2 * span) if span > 0 else math.nan", "tests/stats/test_agreement.py", "constant",
       "NRMSE over twice the range"),
    _m("M34", "reachlab/stats/ttest.py", "    return _Summary(m, e * math.sqrt(k), e, k, \"sem\", None)",
       "    return _Summary(m, e * math.sqrt(k - 1), e, k, \"sem\", None)", "tests/stats/test_ttest.py", "quantity",
       "SD from a published SEM over √(n−1)"),
    _m("M35", "reachlab/stats/corrections.py", 'METHODS = {"holm": "holm", "fdr": "fdr_bh", "none": None}',
       'METHODS = {"holm": "bonferroni", "fdr": "fdr_bh", "none": None}', "tests/stats/test_corrections.py",
       "constant", "Holm replaced by Bonferroni"),
    # --- io (4)
    _m("M36", "reachlab/io/c3d.py", "    if 0 < declared and last < 0xFFFF and n < declared:",
       "    if 0 < declared and last < 0xFFFF and n < declared - 1:", "tests/io/test_c3d.py", "boundary",
       "a C3D one frame short taken as complete"),
    _m("M37", "reachlab/units.py", "MM_PER_M = 1000.0", "MM_PER_M = 100.0", "tests/io/test_trc.py tests/io/test_c3d.py",
       "constant", "mm per m"),
    _m("M38", "reachlab/io/atomic.py", "os.fchmod(fd, FILE_MODE & ~current_umask())", "os.fchmod(fd, 0o644)",
       "tests/io/test_atomic.py", "constant", "the umask ignored"),
    _m("M39", "reachlab/io/mot.py", '(("nRows", n_rows, "data rows"), ("nColumns", n_cols, "columns"))',
       '(("nColumns", n_cols, "columns"),)', "tests/io/test_mot.py", "dropped", "nRows never checked"),
    # --- signals (2), dynamics/body (2), inverse (1), kinematics (1), study (2)
    _m("M40", "reachlab/signals/events.py", "    after = np.flatnonzero(v[peak:] < level)",
       "    after = np.flatnonzero(v[peak:] <= level)", "tests/signals/test_events.py", "boundary",
       "contact on a sample equal to the threshold (a tie)"),
    _m("M41", "reachlab/signals/events.py", "MIN_PEAK_SPEED_M_S = 0.05", "MIN_PEAK_SPEED_M_S = 0.5",
       "tests/signals/test_events.py", "constant", "the quiet-standing floor ×10"),
    _m("M42", "reachlab/body/model.py", "GRAVITY_M_S2 = 9.81", "GRAVITY_M_S2 = 9.80665",
       "tests/body/test_model.py tests/dynamics/test_inverse.py", "constant", "standard gravity instead of the "
                                                                                "paper's 9.81"),
    _m("M43", "reachlab/inverse/discrepancy.py", "    a = float(np.sqrt(np.mean(dq * dq)))",
       "    a = float(np.mean(np.abs(dq)))", "tests/inverse/test_discrepancy.py", "quantity",
       "angle discrepancy as a mean absolute value"),
    _m("M44", "reachlab/study/fit_subjects.py", 'return [seed, int(hashlib.sha256(f"{subject}\\0{target}".encode()).hexdigest()[:8], 16)]',
       'return [seed, int(hashlib.sha256(f"{target}".encode()).hexdigest()[:8], 16)]', "tests/study/test_fit_subjects.py",
       "stream", "every subject's bootstrap drawn from one stream"),
    _m("M45", "reachlab/study/export.py", "TO_OPENSIM = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])",
       "TO_OPENSIM = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])", "tests/study/test_export.py",
       "sign", "OpenSim's z left instead of right"),
    _m("M46", "reachlab/stats/agreement.py", "rmse = float(np.sqrt(np.mean((a - b) ** 2)))",
       "rmse = float(np.sqrt(np.sum((a - b) ** 2)))", "tests/stats/test_agreement.py", "quantity",
       "RMSE without the mean"),
)
