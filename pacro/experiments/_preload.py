"""What the sweep's fork server does once, before any run is forked from it.

Every run is a fresh process forked from this server (:class:`~.executors.LocalExecutor`), so
whatever a run computes the first time in a process, it computes per run. Importing pacro's
run path and computing the record's provenance here (the git commit, library versions and the
source fingerprint: a git subprocess, package metadata and a hash of every source file, about
0.1-0.2 s) leaves each run only its own work. The provenance then names the code the server
loaded, which is the code the runs execute, even if the files change during a sweep.
"""

from __future__ import annotations

from .. import control  # noqa: F401  (the run path, imported once)
from .._provenance import provenance
from . import record  # noqa: F401

provenance()
