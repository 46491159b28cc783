"""Seeing runs: video frames, the run page in headless Chromium, Studio's web viewer, env render."""

import re
import shutil
import subprocess
import threading
import time

import numpy as np
import pytest
from click.testing import CliRunner

from pacro.cli import main

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed "
                                    "(Debian package 'chromium'; .ci/run installs it)")


def _can_render() -> bool:
    import mujoco

    from pacro.models import load_mujoco

    try:
        mujoco.Renderer(load_mujoco(scene=True), 64, 64).close()
    except Exception:  # any GL failure: no backend on this machine
        return False
    return True


needs_gl = pytest.mark.skipif(not _can_render(), reason="no offscreen OpenGL (MUJOCO_GL=egl "
                              "needs libEGL, osmesa needs libOSMesa)")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    if not _can_render():
        pytest.skip("no offscreen OpenGL")
    out = tmp_path_factory.mktemp("run") / "d"
    result = CliRunner().invoke(main, ["run-setpoint", "--duration", "0.4", "--out", str(out),
                                       "--video"])  # fmt: skip
    assert result.exit_code == 0, result.output
    return out


def _chromium(*args: str, timeout: float = 90) -> subprocess.CompletedProcess:
    return subprocess.run([CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu",
                           "--no-first-run", *args], capture_output=True, text=True,
                          timeout=timeout, check=False)  # fmt: skip


@needs_gl
def test_video_has_one_frame_per_period_and_shows_motion(run_dir):
    import imageio.v3 as iio

    frames = iio.imread(run_dir / "run.mp4")
    assert frames.shape == (20, 480, 640, 3)  # 0.4 s x 50 fps
    assert all(f.std() > 10 for f in frames)  # none blank
    assert all(np.abs(a.astype(int) - b).max() > 0 for a, b in zip(frames[:-1], frames[1:],
                                                                     strict=True))  # fmt: skip
    # the robot itself moves: compare the picture below the overlay line
    assert np.abs(frames[0][40:].astype(int) - frames[-1][40:]).mean() > 0.05


@needs_gl
def test_render_command_writes_a_gif_and_rejects_bad_input(run_dir, tmp_path):
    gif = tmp_path / "v.gif"
    result = CliRunner().invoke(main, ["render", str(run_dir), "--out", str(gif), "--fps", "10",
                                       "--size", "320x240", "--camera", "side"])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "MUJOCO_GL=" in result.output and "frames/s" in result.output
    import imageio.v3 as iio

    assert iio.imread(gif).shape[:3] == (4, 240, 320)
    for args, message in ((["--camera", "top"], "front, side, free"),
                          (["--size", "640"], "WIDTHxHEIGHT"),
                          (["--out", str(tmp_path / "v.avi")], ".mp4 or .gif")):  # fmt: skip
        bad = CliRunner().invoke(main, ["render", str(run_dir), *args])
        assert bad.exit_code == 2 and message in bad.output, bad.output
    empty = CliRunner().invoke(main, ["render", str(tmp_path)])
    assert empty.exit_code == 2 and "not a run folder" in empty.output


def test_every_out_dir_gets_a_self_contained_page(tmp_path):
    out = tmp_path / "d"
    result = CliRunner().invoke(main, ["run-setpoint", "--duration", "0.2", "--no-plots",
                                       "--out", str(out)])  # fmt: skip
    assert result.exit_code == 0, result.output
    page = (out / "index.html").read_text()
    assert "position error [m]" in page and "<video" not in page
    assert not re.search(r'src="(?!data:)', page)  # everything embedded


@needs_gl
@needs_chromium
def test_run_page_in_headless_chromium(run_dir, tmp_path):
    page = run_dir / "index.html"
    dom = _chromium("--autoplay-policy=no-user-gesture-required", "--virtual-time-budget=6000",
                    "--dump-dom", page.as_uri())  # fmt: skip
    body = re.search(r"<body[^>]*>", dom.stdout)
    assert body, dom.stderr[-2000:]
    assert 'data-video="playing"' in body[0], body[0]
    assert 'data-errors="0"' in body[0], body[0]
    shot = tmp_path / "page.png"
    _chromium("--window-size=1100,900", "--virtual-time-budget=3000",
              f"--screenshot={shot}", page.as_uri())  # fmt: skip
    import imageio.v3 as iio

    image = iio.imread(shot)
    assert image.std() > 20  # text, table and video: not a blank page


@needs_chromium
def test_studio_web_viewer_serves_a_run_on_localhost(tmp_path):
    from pacro.viz.view import view

    out = tmp_path / "d"
    assert CliRunner().invoke(main, ["run-setpoint", "--duration", "0.2", "--no-plots", "--out",
                                     str(out)]).exit_code == 0  # fmt: skip
    urls: list[str] = []
    stop = threading.Event()
    thread = threading.Thread(target=view, args=(str(out),), daemon=True,
                              kwargs={"web": True, "on_url": urls.append, "stop": stop})
    thread.start()
    try:
        for _ in range(100):
            if urls:
                break
            time.sleep(0.1)
        assert urls and urls[0].startswith("http://127.0.0.1:")
        import imageio.v3 as iio

        shot = tmp_path / "studio.png"
        # The viewer's first frames take seconds on a loaded machine (software GL in a
        # headless browser): retry for up to 90 s; a viewer that never draws still fails.
        give_up = time.monotonic() + 90
        while time.monotonic() < give_up:
            time.sleep(3)
            _chromium("--use-gl=swiftshader", "--enable-unsafe-swiftshader",
                      "--window-size=800,600", "--virtual-time-budget=8000",
                      f"--screenshot={shot}", urls[0])  # fmt: skip
            if shot.exists() and iio.imread(shot).std() > 10:
                break
        assert iio.imread(shot).std() > 10, "the viewer page is blank"
    finally:
        stop.set()
        thread.join(timeout=10)


@needs_gl
def test_env_renders_rgb_arrays():
    from pacro.envs import WamPendulumEnv

    env = WamPendulumEnv(render_mode="rgb_array", width=160, height=128, duration=0.1)
    env.reset(seed=0)
    image = env.render()
    assert image.shape == (128, 160, 3) and image.std() > 5
    env.close()


@needs_gl
def test_render_puts_the_new_video_on_the_run_page(tmp_path):
    out = tmp_path / "r"
    result = CliRunner().invoke(main, ["run-setpoint", "--duration", "0.1", "--out", str(out),
                                       "--no-plots"])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "<video" not in (out / "index.html").read_text()
    result = CliRunner().invoke(main, ["render", str(out), "--fps", "10", "--size", "160x128"])
    assert result.exit_code == 0, result.output
    assert "<video" in (out / "index.html").read_text() and "index.html" in result.output
    gif = CliRunner().invoke(main, ["render", str(out), "--out", str(tmp_path / "v.gif")])
    assert gif.exit_code == 0 and "index.html" not in gif.output  # not the page's video
