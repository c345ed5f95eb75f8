"""Benchmark: the study viewer's file size, build time, load-to-first-frame and frame rate, with the candidate
renderers side by side (the measurement behind the choice of renderer, docs/viewer.md).

For a demo workspace (``reachlab demo``: 15 synthetic subjects, 135 trials, 15 simulations) it builds
``viewer.html`` (the build's wall time is what ``reachlab report`` spends on it), then in headless Debian
chromium (Playwright) measures, median of ``--rounds`` fresh pages:

* load → first frame: the page's ``performance.now()`` when its first frame is drawn (0 = navigation start);
* ms per frame for a 600-frame trial: the trial and its five strategies drawn frame by frame (draw calls
  issued and finished in JS; the canvas-2D and WebGL work is flushed by reading one pixel back);
* rAF frame rate: frames actually shown while playing for 2 s (capped by the display refresh, 60 Hz).

Candidates, on the same 600-frame trial (body and five simulated bodies, 13 segments each):
``canvas-2D`` (reachlab's hand-written projection, no library), ``three.js`` (WebGL, ``LineSegments``;
``three.min.js`` of npm ``three@0.159``, the last release with a one-file build) and ``plotly.js`` (``scatter3d``,
``Plotly.restyle`` per frame; npm ``plotly.js-dist-min``).  Their library files are fetched with ``npm pack``
into a temporary folder (or taken from ``--libs DIR``); the page size of a candidate is its library plus the
same inlined data as reachlab's page.  Aim: ≤ 10 MB and ≤ 2 s to the first frame for the demo.

``--marker-subjects N`` (default 3; 0: skip) also measures a marker study: ``synth --markers plug-in-gait``
(N subjects × 3 targets × 1 trial, noise-free, their two force plates in the lab), ingested with the folder's
settings, and its viewer with the measured vs model markers and the lab-frame plates' GRF at the COP (the
marker trials are solved again from the raw files, so this build is the expensive one): size, build time,
first frame and ms per frame, in the same table.

    python benchmarks/bench_viewer.py --workspace /path/to/demo-workspace [--marker-subjects 3]
"""
from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import tarfile
import tempfile
import time
from pathlib import Path

from reachlab.viewer import build_viewer
from reachlab.viewer.pack import unpack

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
PACKAGES = {"three.js": ("three@0.159.0", "build/three.min.js", "MIT"),
            "plotly.js": ("plotly.js-dist-min@4.3.1", "plotly.min.js", "MIT")}

STEP_JS = """async (n) => {
  const v = window.rlViewer, T = v.duration(), t0 = performance.now();
  for (let k = 0; k < n; k++) { v.setTime(T * k / (n - 1)); }
  document.getElementById('scene').getContext('2d').getImageData(0, 0, 1, 1);
  return (performance.now() - t0) / n;
}"""
RAF_JS = """async () => {
  const v = window.rlViewer, n0 = v.frames; v.play(true);
  await new Promise(r => setTimeout(r, 2000)); v.play(false);
  return (v.frames - n0) / 2;
}"""

THREE_PAGE = """<!DOCTYPE html><html><body><canvas id="c" width="640" height="560"></canvas>
<script>%(lib)s</script><script>
const F = %(frames)s, SEG = %(segments)s, NB = F.length;
const r = new THREE.WebGLRenderer({canvas: document.getElementById('c'), antialias: true});
const scene = new THREE.Scene(), cam = new THREE.OrthographicCamera(-1.2, 1.2, 1.05, -1.05, -10, 10);
cam.position.set(0.3, -3, 1); cam.up.set(0, 0, 1); cam.lookAt(0.3, 0, 1);
const geos = F.map(() => { const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(SEG.length * 6), 3));
  scene.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({color: 0x000000}))); return g; });
function frame(f) { F.forEach((clip, b) => { const fr = clip[Math.min(f, clip.length - 1)], a = geos[b].attributes.position.array;
  SEG.forEach(([i, j], s) => { for (let k = 0; k < 3; k++) { a[s * 6 + k] = fr[i * 3 + k]; a[s * 6 + 3 + k] = fr[j * 3 + k]; } });
  geos[b].attributes.position.needsUpdate = true; }); r.render(scene, cam); }
frame(0); window.firstFrameMs = performance.now();
window.step = (n) => { const gl = r.getContext(), px = new Uint8Array(4), t0 = performance.now();
  for (let f = 0; f < n; f++) frame(f); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); return (performance.now() - t0) / n; };
</script></body></html>"""

PLOTLY_PAGE = """<!DOCTYPE html><html><body><div id="c" style="width:640px;height:560px"></div>
<script>%(lib)s</script><script>
const F = %(frames)s, SEG = %(segments)s;
function xyz(fr) { const x = [], y = [], z = []; SEG.forEach(([i, j]) => { x.push(fr[i*3], fr[j*3], null);
  y.push(fr[i*3+1], fr[j*3+1], null); z.push(fr[i*3+2], fr[j*3+2], null); }); return [x, y, z]; }
const traces = F.map(c => { const [x, y, z] = xyz(c[0]); return {type: 'scatter3d', mode: 'lines', x, y, z}; });
Plotly.newPlot('c', traces, {showlegend: false}).then(() => { window.firstFrameMs = performance.now(); });
window.step = async (n) => { const t0 = performance.now();
  for (let f = 0; f < n; f++) { const d = F.map(c => xyz(c[Math.min(f, c.length - 1)]));
    await Plotly.restyle('c', {x: d.map(v => v[0]), y: d.map(v => v[1]), z: d.map(v => v[2])}); }
  return (performance.now() - t0) / n; };
</script></body></html>"""


def fetch_libs(dest: Path) -> dict[str, Path]:
    """The candidates' library files, from ``npm pack`` (the registry's tarballs) into ``dest``."""
    out = {}
    for name, (spec, inner, _) in PACKAGES.items():
        found = list(dest.glob(f"{name}*.js"))
        if found:
            out[name] = found[0]
            continue
        tgz = subprocess.run(["npm", "pack", spec, "--silent"], cwd=dest, check=True, capture_output=True,
                             text=True).stdout.strip().splitlines()[-1]
        with tarfile.open(dest / tgz) as tar:
            member = tar.extractfile(f"package/{inner}")
            (dest / f"{name}.js").write_bytes(member.read())
        out[name] = dest / f"{name}.js"
    return out


def trial_frames(html: Path, trial_id: str, n_sims: int = 5) -> tuple[list, list]:
    """The body points of ``trial_id`` and of the first ``n_sims`` simulations of its target, per frame, from
    the viewer's own data (so every candidate draws the same thing)."""
    text = html.read_text(encoding="utf-8")
    meta = json.loads(text.split('id="rl-meta">', 1)[1].split("</script>", 1)[0].replace("<\\/", "</"))
    data = text.split('id="rl-data">', 1)[1].split("</script>", 1)[0]
    clips = meta["clips"]
    trial = next(i for i, m in enumerate(clips) if m.get("id") == trial_id)
    sims = [i for i, m in enumerate(clips) if m["kind"] == "sim" and m["target"] == clips[trial]["target"]][:n_sims]
    decoded = unpack(meta["clips"], data)
    frames = [[[round(float(x), 4) for x in p.ravel()] for p in decoded[i][0]] for i in [trial, *sims]]
    return frames, list(meta["segments"].values())


def measure_page(browser, url: str, *, viewer: bool, rounds: int, n_frames: int) -> dict:
    first, per_frame, raf = [], [], []
    for _ in range(rounds):
        pg = browser.new_page(viewport={"width": 1200, "height": 900})
        errors = []
        pg.on("pageerror", lambda e: errors.append(str(e)))
        pg.goto(url, wait_until="commit", timeout=120000)
        if viewer:
            pg.wait_for_function("window.rlViewer && window.rlViewer.firstFrameMs !== null", timeout=120000)
            first.append(pg.evaluate("rlViewer.firstFrameMs"))
            pg.select_option("#trial", "1")
            pg.evaluate("rlViewer.settled()")
            per_frame.append(pg.evaluate(STEP_JS, n_frames))
            raf.append(pg.evaluate(RAF_JS))
        else:
            try:
                pg.wait_for_function("window.firstFrameMs !== undefined", timeout=120000)
            except Exception:  # noqa: BLE001 — a renderer that cannot start here (e.g. no WebGL) is a result
                pg.close()
                return {"error": "; ".join(errors) or "no first frame within 120 s"}
            first.append(pg.evaluate("window.firstFrameMs"))
            per_frame.append(pg.evaluate("(n) => window.step(n)", n_frames))
        pg.close()
    med = statistics.median
    return {"first_ms": med(first), "ms_per_frame": med(per_frame), "raf_fps": med(raf) if raf else None}


def marker_study(root: Path, subjects: int) -> tuple[Path, Path]:
    """``(processed, subjects.csv)`` of a synthetic marker study with lab-frame plates (module docstring)."""
    from reachlab.ingest import ingest
    from reachlab.settings import IngestSettings
    from reachlab.synth import synth_cohort
    from reachlab.synth.marker_cohort import MarkerOptions

    synth_cohort(root / "cohort", subjects=subjects, seed=4, trials=1, markers=MarkerOptions())
    raw = root / "cohort" / "markers" / "c3d"
    cfg = IngestSettings(kind="markers", static_file="{subject}_static.c3d", force_plates="{stem}_grf.mot")
    failed = ingest(raw, root / "processed", settings=cfg).failed
    if failed:
        raise SystemExit(f"marker study: ingest failed for {failed}")
    return root / "processed", raw / "subjects.csv"


def marker_row(browser, tmp: Path, subjects: int, rounds: int) -> tuple[str, tuple]:
    """The table row of the marker study's viewer, and what it shows (trials with markers, with the GRF)."""
    processed, subjects_csv = marker_study(tmp / "markers", subjects)
    t0 = time.perf_counter()
    html = build_viewer(processed, tmp / "markers.html", subjects_csv=subjects_csv)
    build_s = time.perf_counter() - t0
    text = html.read_text(encoding="utf-8")
    meta = json.loads(text.split('id="rl-meta">', 1)[1].split("</script>", 1)[0].replace("<\\/", "</"))
    trials = [c for c in meta["clips"] if c.get("kind") == "trial"]
    with_markers = sum(bool(c.get("markers")) for c in trials)
    with_grf = sum("grf_z_N" in (c.get("curves") or {}) for c in trials)
    frames, _ = trial_frames(html, trials[0]["id"], n_sims=0)
    m = measure_page(browser, html.as_uri(), viewer=True, rounds=rounds, n_frames=len(frames[0]))
    label = (f"marker study: {len(trials)} trials ({with_markers} with markers, {with_grf} with the GRF), built in "
             f"{build_s:.1f} s ({build_s / max(len(trials), 1):.2f} s per trial)")
    return label, (0, html.stat().st_size, m)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--workspace", type=Path, required=True, help="a 'reachlab demo' workspace")
    ap.add_argument("--libs", type=Path, default=None, help="folder with three.js.js / plotly.js.js (else npm pack)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--trial", default="S01_high_1", help="the 600-frame trial drawn by every candidate")
    ap.add_argument("--marker-subjects", type=int, default=3, help="subjects of the marker study (0: skip it)")
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        t0 = time.perf_counter()
        html = build_viewer(args.workspace, tmp / "viewer.html")
        build_s = time.perf_counter() - t0
        size = html.stat().st_size
        libs = fetch_libs(args.libs or tmp) if (args.libs or shutil.which("npm")) else {}
        frames, segments = trial_frames(html, args.trial)
        n_frames = len(frames[0])
        data_bytes = len(html.read_text(encoding="utf-8").split('id="rl-data">', 1)[1].split("</script>", 1)[0])
        pages = {}
        for name, lib in libs.items():
            page = (THREE_PAGE if name == "three.js" else PLOTLY_PAGE) % {
                "lib": lib.read_text(encoding="utf-8"), "frames": json.dumps(frames), "segments": json.dumps(segments)}
            (tmp / f"{name}.html").write_text(page, encoding="utf-8")
            pages[name] = (tmp / f"{name}.html", lib.stat().st_size)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=shutil.which("chromium") or "/usr/bin/chromium", args=ARGS)
            rows = {"canvas-2D (reachlab)": (0, size, measure_page(browser, html.as_uri(), viewer=True,
                                                                    rounds=args.rounds, n_frames=n_frames))}
            # before the candidates: a closed plotly.js page can keep the browser busy for seconds
            marker = marker_row(browser, tmp, args.marker_subjects, args.rounds) if args.marker_subjects else None
            for name, (path, lib_size) in pages.items():
                rows[name] = (lib_size, lib_size + size, measure_page(browser, path.as_uri(), viewer=False,
                                                                     rounds=args.rounds, n_frames=n_frames))
            browser.close()
    print(f"viewer of {args.workspace}: {size / 1e6:.2f} MB (data {data_bytes / 1e6:.2f} MB), built in {build_s:.1f} s; "
          f"{n_frames}-frame trial {args.trial} with {len(frames) - 1} simulations; median of {args.rounds}")
    print(f"{'renderer':<22}{'licence':>9}{'library MB':>12}{'page MB':>9}{'first frame ms':>16}"
          f"{'ms/frame':>10}{'fps ceiling':>13}{'rAF fps':>9}")
    for name, (lib_size, page_size, m) in rows.items():
        lic = PACKAGES.get(name, (None, None, "(ours)"))[2]
        if "error" in m:
            print(f"{name:<22}{lic:>9}{lib_size / 1e6:>12.2f}{page_size / 1e6:>9.2f}  failed: {m['error'][:80]}")
            continue
        raf = "–" if m["raf_fps"] is None else f"{m['raf_fps']:.0f}"
        print(f"{name:<22}{lic:>9}{lib_size / 1e6:>12.2f}{page_size / 1e6:>9.2f}{m['first_ms']:>16.0f}"
              f"{m['ms_per_frame']:>10.2f}{1000 / m['ms_per_frame']:>13.0f}{raf:>9}")
    if marker is not None:
        label, (_, page_size, m) = marker
        print(f"{'canvas-2D, markers':<22}{'(ours)':>9}{0:>12.2f}{page_size / 1e6:>9.2f}{m['first_ms']:>16.0f}"
              f"{m['ms_per_frame']:>10.2f}{1000 / m['ms_per_frame']:>13.0f}{m['raf_fps']:>9.0f}   {label}")
    ref = rows["canvas-2D (reachlab)"][2]
    for name, (_, _, m) in rows.items():
        if "error" not in m and name != "canvas-2D (reachlab)":
            print(f"ratio {name} / canvas-2D: first frame {m['first_ms'] / ref['first_ms']:.2f}×, "
                  f"ms/frame {m['ms_per_frame'] / ref['ms_per_frame']:.2f}×")


if __name__ == "__main__":
    main()
