"""Each server process runs the integrator once as it starts (numba loads its compiled code
from the cache, or compiles it on an empty one), in a thread of its own: /healthz answers
meanwhile (the process is alive), /readyz answers 503 until it is done (the process would
make the first towing request wait)."""

from __future__ import annotations

import logging
import threading

logger = logging.getLogger(__name__)


class WarmUp:
    def __init__(self) -> None:
        self._done = threading.Event()
        self.seconds: float | None = None

    @property
    def done(self) -> bool:
        return self._done.is_set()

    def start(self) -> None:
        threading.Thread(target=self._run, name="rollover-warm-up", daemon=True).start()

    def skip(self) -> None:
        """Ready without warming (ROLLOVER_WARM_UP=false): the first towing request compiles."""
        self._done.set()

    def _run(self) -> None:
        from rollover_core.simulation.warm import warm_up

        try:
            self.seconds = warm_up()
        except Exception:  # a broken integrator: stay unready and say why
            logger.exception("the integrator's warm-up failed; /readyz stays 503")
            return
        logger.info("integrator ready in %.1f s", self.seconds)
        self._done.set()
