"""beamlab from Python: identify a beam's modes from a record, design and
analyse input shapers, simulate scenes, map a shaper's robustness, fit a
printer's resonance test as its firmware does, track a clip, grade a
class. Arrays go in and come out as numpy arrays; a refusal is a
``BeamlabError`` (a ``ValueError``) in the core's own words.

The guide's page "beamlab from Python" (docs/guide/python.md) walks
through each call.
"""

from . import challenge
from ._beamlab import (
    BeamlabError,
    Grades,
    Identification,
    Mode,
    Recommendation,
    RobustnessMap,
    Shaper,
    Spectra,
    Track,
    Tuned,
    __version__,
    export,
    identify,
    identify_file,
    psd,
    recommend,
    robustness,
    shaper,
    simulate,
    track,
    tune,
)

__all__ = [
    "BeamlabError",
    "Grades",
    "Identification",
    "Mode",
    "Recommendation",
    "RobustnessMap",
    "Shaper",
    "Spectra",
    "Track",
    "Tuned",
    "__version__",
    "challenge",
    "export",
    "identify",
    "identify_file",
    "psd",
    "recommend",
    "robustness",
    "shaper",
    "simulate",
    "track",
    "tune",
]
