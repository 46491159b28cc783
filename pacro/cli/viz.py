"""``pacro render`` and ``pacro view``: thin commands over :mod:`pacro.viz`."""

from __future__ import annotations

from pathlib import Path

import click

from ._errors import _handle_errors


def _size(value: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in value.lower().split("x"))
    except ValueError:
        raise click.BadParameter(f"{value!r}: give WIDTHxHEIGHT, e.g. 640x480",
                                 param_hint="--size") from None  # fmt: skip
    return w, h


@click.command("render")
@click.argument("run_dir", type=click.Path(file_okay=False, path_type=Path))
@click.option("--out", "out_file", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="Video file (.mp4 or .gif) [default: RUN_DIR/run.mp4].")
@click.option("--fps", type=click.IntRange(1, 500), default=50, show_default=True)
@click.option("--camera", default="front", show_default=True,
              help="Scene camera: front, side or free.")
@click.option("--size", default="640x480", show_default=True, help="WIDTHxHEIGHT [px].")
@_handle_errors
def render(run_dir: Path, out_file: Path | None, fps: int, camera: str, size: str) -> None:
    """Render a saved run (pacro run-* --out) to a video, offscreen."""
    import time

    from .._gl import backend
    from ..viz import VideoSettings, load_run, render_run, write_run_page
    from ._progress import progress_bar

    w, h = _size(size)
    settings = VideoSettings(fps=fps, camera=camera, width=w, height=h)
    run = load_run(run_dir)
    start = time.perf_counter()
    with progress_bar("rendering", "frame") as progress:
        out = render_run(run_dir, out_file, settings, progress)
    frames = int(round(run.duration * fps))
    elapsed = time.perf_counter() - start
    click.echo(f"wrote {out} ({frames} frames, {frames / elapsed:.1f} frames/s, "
               f"MUJOCO_GL={backend()})")  # fmt: skip
    page = run.folder / "index.html"
    if page.is_file() and out.resolve() == (run.folder / "run.mp4").resolve():
        # the page embeds this video: write it again with it
        click.echo(f"wrote {write_run_page(run_dir)}")


@click.command("view")
@click.argument("target")
@click.option("--config", "configuration", default=None,
              help="Named configuration when TARGET is a mount.")
@click.option("--web/--desktop", default=None,
              help="Studio's web viewer or its desktop window [default: web without a display].")
@click.option("--port", type=click.IntRange(0, 65535), default=0,
              help="Web viewer port [default: a free one].")
@click.option("--host", default=None, metavar="ADDR",
              help="Interface the web viewer listens on [default: 127.0.0.1, this machine "
                   "only]; 0.0.0.0 or :: opens it to the network.")
@_handle_errors
def view(target: str, configuration: str | None, web: bool | None, port: int,
         host: str | None) -> None:  # fmt: skip
    """Replay a run folder, or show a model, in MuJoCo Studio (Ctrl-C quits).

    TARGET: a run folder (pacro run-* --out), standard, rotated, a configuration or an MJCF file.
    """
    from ..viz.view import LOOPBACK, check_host, is_loopback
    from ..viz.view import view as run_view

    address = check_host(host or LOOPBACK)

    def announce(url: str) -> None:
        click.echo(f"MuJoCo Studio web viewer: {url}  (Ctrl-C quits)", err=True)
        if not is_loopback(address):
            click.echo(f"warning: the viewer listens on {address} without authentication or "
                       "encryption: anyone who can reach this port sees the model, the run "
                       "and file paths", err=True)

    try:
        run_view(target, configuration=configuration, web=web, port=port, host=address,
                 on_url=announce)  # fmt: skip
    except KeyboardInterrupt:
        pass
