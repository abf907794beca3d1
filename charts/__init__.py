"""The data charts: one module, one style, drawn with matplotlib, returned as inline SVG.

Every data chart of the project comes from here — the tilt curve of an assessment
(``tilt_curve_chart``), its envelope under the operating conditions (``envelope_chart``),
the spread of ϕ2 under the CG tolerances (``phi2_histogram_chart``), towing over the
site's route (``speed_sweep_chart``, ``tilt_run_chart``) and the command line's sweeps
(``sweep_chart``) and the validation's two engines (``engine_runs_chart``) — so that they all
share one look (``style``) and one way out (``render``): an ``<svg>`` string with a title
and a description for screen readers, text kept as text, and nothing the pages' content
security policy would block (no ``<style>`` element, no ``style`` attribute, no external
reference).

A new chart (a histogram, a speed chart, a time series) is one function in a module of
its own that takes plain numbers, opens ``new_figure(size)``, draws on its axes with the
colours of ``style``, labels every axis with its unit (``label_axes``), and returns
``render(figure, title, description)``. Nothing else is needed.

matplotlib is imported only here, and the app and the physics command line import this
package only when they draw.
"""

from charts.drawing import mark, new_figure, render, write
from charts.envelope import Envelope, Scan, envelope_chart
from charts.style import PRINT, SCREEN, label_axes
from charts.sweep import sweep_chart
from charts.tilt_curve import TiltCurve, tilt_curve_chart
from charts.towing import SpeedSweep, TiltRun, speed_sweep_chart, tilt_run_chart
from charts.uncertainty import Phi2Spread, phi2_histogram_chart
from charts.validation import EngineRuns, engine_runs_chart

__all__ = [
    "PRINT",
    "SCREEN",
    "EngineRuns",
    "Envelope",
    "Phi2Spread",
    "Scan",
    "SpeedSweep",
    "TiltCurve",
    "TiltRun",
    "engine_runs_chart",
    "envelope_chart",
    "phi2_histogram_chart",
    "speed_sweep_chart",
    "tilt_run_chart",
    "label_axes",
    "mark",
    "new_figure",
    "render",
    "sweep_chart",
    "tilt_curve_chart",
    "write",
]
