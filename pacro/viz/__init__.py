"""Seeing runs: videos from saved runs, MuJoCo Studio's viewer, Rerun recordings.

The run page and the run folder's reader live in :mod:`pacro.runs` (re-exported here).
"""

from ..runs import RunData, load_run, write_run_page
from .rerun import write_rerun
from .video import FORMATS, VideoSettings, render_run

__all__ = ["FORMATS", "RunData", "VideoSettings", "load_run", "render_run", "write_rerun",
           "write_run_page"]
