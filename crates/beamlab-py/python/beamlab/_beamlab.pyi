"""Type stubs of beamlab's compiled module (crates/beamlab-py/src/). Units
are in the names: _hz in Hz, _s in seconds, _pct in % of the unshaped
move's residual, _mm_s in mm/s; arrays are float64."""

import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]
Progress = Callable[[int, Optional[int]], object]

__version__: str

class BeamlabError(ValueError):
    """A beamlab refusal, in the core's own words."""

class Mode:
    """One identified mode."""

    @property
    def mode(self) -> int: ...
    @property
    def f_hz(self) -> float: ...
    @property
    def zeta(self) -> float: ...
    @property
    def snr_db(self) -> float: ...
    @property
    def found_by(self) -> List[str]: ...
    @property
    def r2(self) -> Optional[float]: ...
    @property
    def coherence(self) -> Optional[float]: ...

class Identification:
    """A record's identification: its modes, and its report."""

    @property
    def modes(self) -> List[Mode]: ...
    @property
    def more_modes(self) -> List[Mode]: ...
    @property
    def report(self) -> Dict[str, Any]: ...
    @property
    def nrmse(self) -> float: ...
    @property
    def band_hz(self) -> Tuple[float, float]: ...
    @property
    def rate_hz(self) -> float: ...
    @property
    def poor(self) -> Optional[str]: ...

def identify(
    t: ArrayLike,
    y: ArrayLike,
    hub: Optional[ArrayLike] = None,
    *,
    units: Optional[str] = None,
    hub_units: Optional[str] = None,
    output_kind: Optional[str] = None,
    hub_kind: Optional[str] = None,
    modes: Optional[int] = None,
    band_hz: Optional[Tuple[float, float]] = None,
) -> Identification:
    """Identifies a beam's modes from arrays: times t (s), the tip's
    signal y and, if the hub moved, its position hub."""

def identify_file(
    path: PathLike,
    *,
    run: Optional[str] = None,
    axis: Optional[str] = None,
    time: Optional[str] = None,
    hub: Optional[str] = None,
    output: Optional[str] = None,
    time_units: Optional[str] = None,
    units: Optional[str] = None,
    output_units: Optional[str] = None,
    rate_hz: Optional[float] = None,
    output_kind: Optional[str] = None,
    hub_kind: Optional[str] = None,
    modes: Optional[int] = None,
    band_hz: Optional[Tuple[float, float]] = None,
    progress: Optional[Progress] = None,
    marker: Optional[str] = None,
    points: Optional[int] = None,
    roi: Optional[str] = None,
    pick: Optional[Sequence[str]] = None,
    scale_mm_per_px: Optional[float] = None,
    calibrate: Optional[str] = None,
    fps: Optional[float] = None,
    hub_marker: Optional[str] = None,
) -> Identification:
    """Identifies a beam's modes from a record file, a video or a folder
    of frames. A resonance test (a printer firmware's spectrum, or a raw
    record whose shaking sweeps) is refused with its modes as `tune`
    finds them: `tune` fits it."""

class Shaper:
    """An input shaper: impulses at times (s) with amplitudes summing to 1."""

    @property
    def kind(self) -> str: ...
    @property
    def freq_hz(self) -> float: ...
    @property
    def zeta(self) -> float: ...
    @property
    def times(self) -> Array: ...
    @property
    def amplitudes(self) -> Array: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def report(self) -> Dict[str, Any]: ...
    @overload
    def sensitivity(self, f_ratio: float) -> float: ...
    @overload
    def sensitivity(self, f_ratio: ArrayLike) -> Array: ...

def shaper(
    kind: str,
    freq_hz: float,
    zeta: float = 0.0,
    *,
    tolerance: Optional[float] = None,
    order: Optional[int] = None,
    negative: Optional[float] = None,
    si_range: Optional[Tuple[float, float]] = None,
    freq2_hz: Optional[float] = None,
    times: Optional[Sequence[float]] = None,
    amplitudes: Optional[Sequence[float]] = None,
    rounding_s: Optional[float] = None,
) -> Shaper:
    """Designs an input shaper of kind for a mode at freq_hz (Hz) with
    damping ratio zeta."""

def export(shaper: Shaper, firmware: str = "klipper", for_axis: str = "x") -> str:
    """The shaper's settings in a printer firmware's words (klipper, rrf,
    marlin, json)."""

def simulate(
    scene: Union[PathLike, Dict[str, Any]], *, set: Optional[Sequence[str]] = None
) -> Dict[str, Array]:
    """Runs a scene headless: its time series keyed by the CSV's column names."""

class RobustnessMap:
    """Each shaper's residual (%) over a grid of true beams."""

    @property
    def x_key(self) -> str: ...
    @property
    def y_key(self) -> str: ...
    @property
    def x(self) -> Array: ...
    @property
    def y(self) -> Array: ...
    @property
    def design(self) -> Tuple[float, float]: ...
    @property
    def method(self) -> str: ...
    @property
    def maps(self) -> Dict[str, Array]: ...
    @property
    def report(self) -> Dict[str, Any]: ...

def robustness(
    scene: Union[PathLike, Dict[str, Any]],
    shapers: Optional[Sequence[str]] = None,
    *,
    x: Optional[str] = None,
    y: Optional[str] = None,
    grid: Optional[Tuple[int, int]] = None,
    set: Optional[Sequence[str]] = None,
    progress: Optional[Progress] = None,
) -> RobustnessMap:
    """Robustness maps of the shapers designed for the scene's nominal beam."""

class Recommendation:
    """Every shaper kind ranked by delay among those within the tolerance."""

    @property
    def tolerance_pct(self) -> float: ...
    @property
    def fastest(self) -> Optional[str]: ...
    @property
    def most_robust(self) -> Optional[str]: ...
    @property
    def ranking(self) -> List[Dict[str, Any]]: ...
    @property
    def map(self) -> Optional[RobustnessMap]: ...

def recommend(
    scene: Union[PathLike, Dict[str, Any]],
    *,
    uncertainty: Optional[Sequence[str]] = None,
    tolerance_pct: float = 5.0,
    points: int = 41,
    max_delay_s: Optional[float] = None,
    set: Optional[Sequence[str]] = None,
    progress: Optional[Progress] = None,
) -> Recommendation:
    """Recommends a shaper for the scene's beam over an uncertainty box."""

class Spectra:
    """A resonance test's power spectral densities ((mm/s²)²/Hz)."""

    @property
    def freq_hz(self) -> Array: ...
    @property
    def psd(self) -> Dict[str, Array]: ...
    @property
    def source(self) -> str: ...
    @property
    def repairs(self) -> List[str]: ...
    @property
    def report(self) -> Dict[str, Any]: ...

def psd(path: PathLike) -> Spectra:
    """Reads a resonance test and returns its spectra as the firmware computes them."""

class Tuned:
    """A resonance test's fit: every family tried, and the one recommended."""

    @property
    def recommended(self) -> str: ...
    @property
    def freq_hz(self) -> float: ...
    @property
    def shapers(self) -> List[Dict[str, Any]]: ...
    @property
    def follows(self) -> str: ...
    @property
    def report(self) -> Dict[str, Any]: ...
    def shaper(self, name: Optional[str] = None) -> Shaper: ...

def tune(
    path: PathLike,
    firmware: str = "klipper",
    *,
    shapers: Optional[Sequence[str]] = None,
    max_smoothing: Optional[float] = None,
    scv_mm_s: float = 5.0,
    damping_ratio: Optional[float] = None,
    max_vibrations: Optional[float] = None,
) -> Tuned:
    """Fits shapers to a resonance test as the printer firmware's script does."""

class Track:
    """Markers followed through a clip."""

    @property
    def t_s(self) -> Array: ...
    @property
    def markers(self) -> List[Dict[str, Array]]: ...
    @property
    def deflection(self) -> Array: ...
    @property
    def hub_motion(self) -> Optional[Array]: ...
    @property
    def tip(self) -> int: ...
    @property
    def hub(self) -> Optional[int]: ...
    @property
    def report(self) -> Dict[str, Any]: ...
    def to_csv(self) -> str: ...

def track(
    path: PathLike,
    *,
    marker: Optional[str] = None,
    points: Optional[int] = None,
    roi: Optional[str] = None,
    pick: Optional[Sequence[str]] = None,
    scale_mm_per_px: Optional[float] = None,
    calibrate: Optional[str] = None,
    fps: Optional[float] = None,
    hub_marker: Optional[str] = None,
    progress: Optional[Progress] = None,
) -> Track:
    """Tracks the markers in a clip or a folder of frames."""

class Grades:
    """A class graded: a row per graded submission, and each refused one."""

    @property
    def class_name(self) -> str: ...
    @property
    def mode(self) -> str: ...
    @property
    def level(self) -> str: ...
    @property
    def rows(self) -> List[Dict[str, Any]]: ...
    @property
    def refused(self) -> List[str]: ...
    def markdown(self) -> str: ...
    def csv(self) -> str: ...

def grade(submissions: Sequence[PathLike], teacher: PathLike) -> Grades:
    """Grades a class's submissions against the teacher's folder."""
