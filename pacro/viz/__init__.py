"""Seeing runs: videos from saved runs, a self-contained run page, MuJoCo Studio's viewer."""

from .page import write_run_page
from .rerun import write_rerun
from .video import FORMATS, RunData, VideoSettings, load_run, render_run

__all__ = ["FORMATS", "RunData", "VideoSettings", "load_run", "render_run", "write_rerun",
           "write_run_page"]
