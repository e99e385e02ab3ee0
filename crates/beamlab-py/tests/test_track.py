"""track: frames drawn here (a still sticker and one that swings in closed
form, anti-aliased), followed to a fraction of a pixel, held to the
program's report, and progress told to a callback."""

import math
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

import beamlab
from conftest import cli_json

W, H, FPS, N = 120, 90, 120.0, 240
F_HZ, AMP_PX = 6.0, 6.0


def png(path: Path, rgb: np.ndarray) -> None:
    """An 8-bit RGB PNG, written by hand (no imaging library)."""
    raw = b"".join(b"\x00" + row.tobytes() for row in rgb.astype(np.uint8))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    head = struct.pack(">IIBBBBB", rgb.shape[1], rgb.shape[0], 8, 2, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def tip_x(t: float) -> float:
    """The swinging sticker's centre (px)."""
    return 80.0 + AMP_PX * math.exp(-0.4 * t) * math.sin(2 * math.pi * F_HZ * t)


def frames(folder: Path) -> Path:
    """N frames at FPS: a red sticker held at (25, 45), one swinging about
    (80, 45), radius 4 px, drawn with 4 × 4 samples a pixel (pixel k
    spans k to k + 1)."""
    folder.mkdir()
    ys, xs = np.mgrid[0:H * 4, 0:W * 4]
    xs = (xs + 0.5) / 4
    ys = (ys + 0.5) / 4
    for k in range(N):
        t = k / FPS
        cover = np.zeros((H * 4, W * 4))
        for cx in (25.0, tip_x(t)):
            cover = np.maximum(cover, ((xs - cx) ** 2 + (ys - 45.0) ** 2 <= 16.0).astype(float))
        c = cover.reshape(H, 4, W, 4).mean(axis=(1, 3))
        img = np.empty((H, W, 3))
        img[..., 0] = 245 * (1 - c) + 215 * c
        img[..., 1] = 245 * (1 - c) + 30 * c
        img[..., 2] = 245 * (1 - c) + 35 * c
        png(folder / f"frame_{k:04d}.png", np.round(img))
    return folder


@pytest.fixture(scope="module")
def clip(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return frames(tmp_path_factory.mktemp("track") / "frames")


def test_the_swinging_sticker_is_followed_to_a_fraction_of_a_pixel(clip: Path) -> None:
    told: "list[tuple[int, int | None]]" = []
    tr = beamlab.track(clip, fps=FPS, progress=lambda done, total: told.append((done, total)))
    assert len(tr.markers) == 2
    np.testing.assert_allclose(tr.t_s, np.arange(N) / FPS, atol=1e-12)
    swinging = tr.markers[tr.tip]
    truth = np.array([tip_x(k / FPS) for k in range(N)])
    err = np.abs(swinging["x_px"] - truth)
    assert err.max() < 0.15, err.max()
    assert tr.hub is not None and tr.hub != tr.tip
    still = tr.markers[tr.hub]
    assert np.ptp(still["x_px"]) < 0.05
    assert told and told[-1][0] == N
    assert [d for d, _ in told] == sorted(d for d, _ in told)


def test_the_report_is_the_programs(clip: Path, tmp_path: Path) -> None:
    tr = beamlab.track(clip, fps=FPS, scale_mm_per_px=0.5)
    theirs = cli_json("track", str(clip), "--fps", "120", "--scale", "0.5", "--json")
    assert theirs.pop("csv") is None, "the program names the CSV it wrote, here none"
    assert tr.report == theirs
    # its record, read back, identifies the sticker's own swing
    record = tmp_path / "track.csv"
    record.write_text(tr.to_csv())
    r = beamlab.identify_file(record, modes=1)
    assert r.modes[0].f_hz == pytest.approx(F_HZ, rel=0.01)


def test_identify_file_tracks_a_folder(clip: Path) -> None:
    r = beamlab.identify_file(clip, fps=FPS, modes=1)
    assert r.modes[0].f_hz == pytest.approx(F_HZ, rel=0.01)
    assert r.report["track"] == cli_json("identify", str(clip), "--fps", "120", "--modes", "1", "--json")["track"]


def test_what_the_callback_raises_is_raised(clip: Path) -> None:
    def stop(done: int, total: "int | None") -> None:
        raise KeyboardInterrupt("enough")

    with pytest.raises(KeyboardInterrupt, match="enough"):
        beamlab.track(clip, fps=FPS, progress=stop)


def test_track_refusals(clip: Path) -> None:
    with pytest.raises(beamlab.BeamlabError, match=r"^roi 1,2: expected X,Y,W,H"):
        beamlab.track(clip, fps=FPS, roi="1,2")
    with pytest.raises(beamlab.BeamlabError, match=r"^hub_marker left: expected auto, none"):
        beamlab.track(clip, fps=FPS, hub_marker="left")
    with pytest.raises(beamlab.BeamlabError, match="capture rate: fps=FPS$"):
        beamlab.track(clip)
