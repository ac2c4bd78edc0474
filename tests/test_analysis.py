"""Analysis layer: probe files, spectra and the fundamental, delays, velocities, profiles,
convergence and Table 3, checked on synthetic signals with known answers (the measured errors
are printed), and the ``jetsph analyse`` subcommands end to end."""

from __future__ import annotations

import math

import h5py
import numpy as np
import pandas as pd
import pytest

from jetsph.analysis import (
    ProbeDataError,
    band_averaged_profile,
    compare_frequencies,
    compare_profiles,
    convective_velocity,
    csd_raw,
    csd_welch,
    dimotakis_velocity,
    find_fundamental,
    load_probes,
    spectrum,
    table3,
    time_delay,
    write_csv,
    write_probes,
)
from jetsph.cli import EXIT_INPUT, main
from jetsph.io import SnapshotWriter

DT = 2e-6  # sample interval [s]
N = 20000  # samples: 40 ms, as long as the paper's 45 ms records
T = np.arange(N) * DT
DURATION = N * DT
F0 = 755.0  # case B's fundamental [Hz]
SPEED = 3.8  # convective velocity [m/s]
X = np.array([0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3])  # probe positions (0.5 mm spacing)


def two_tone(t: np.ndarray) -> np.ndarray:
    """A smooth periodic signal with a fundamental F0 and a harmonic 2 F0."""
    return np.sin(2 * np.pi * F0 * t) + 0.5 * np.sin(4 * np.pi * F0 * t + 0.4)


def kh_signals(seed: int = 0, walk: float = 0.003, flips: float = 0.01) -> np.ndarray:
    """Liquid presence (T, 4) of waves convected at SPEED past the probes X: a duty-0.3
    square wave of frequency F0 with a random-walk phase and randomly flipped samples."""
    rng = np.random.default_rng(seed)
    phase = 2 * np.pi * F0 * T + np.cumsum(rng.normal(0.0, walk, N))
    s = np.empty((N, X.size))
    for k, x in enumerate(X):
        s[:, k] = np.sin(np.interp(T - x / SPEED, T, phase)) > 0.3
    flip = rng.random(s.shape) < flips
    s[flip] = 1 - s[flip]
    return s


def write_kh_probes(path, signals: np.ndarray | None = None):
    s = kh_signals() if signals is None else signals
    position = np.column_stack([X, np.full(X.size, 1e-3)])
    return write_probes(path, T, position, s, s, fields={"u": 2 * s})


# --- probe files ------------------------------------------------------------------------------


def test_probe_file_round_trip(tmp_path):
    path = write_kh_probes(tmp_path / "probes.h5")
    signals = load_probes(path)
    assert signals.names == ("P0", "P1", "P2", "P3") and signals.phase == "liquid"
    assert signals.sample_interval == pytest.approx(DT, rel=1e-12)
    assert signals.duration == pytest.approx(DURATION)
    np.testing.assert_array_equal(signals.signal("P2"), kh_signals()[:, 2])
    np.testing.assert_array_equal(signals.signal("P1", "u"), 2 * kh_signals()[:, 1])
    assert not list(tmp_path.glob(".*.tmp"))  # the temporary file was renamed
    with pytest.raises(ProbeDataError, match="no probe named 'P9'.*P0, P1"):
        signals.signal("P9")
    with pytest.raises(ProbeDataError, match="no probe quantity 'w'"):
        signals.signal("P0", "w")


def _corrupt(path, edit):
    with h5py.File(path, "r+") as f:
        edit(f["probes"])


def _set_nan(group):
    group["liquid"][17, 2] = np.nan


def _nonuniform(group):
    group["time"][100] += 0.3 * DT


def _decreasing(group):
    group["time"][50] = group["time"][49]


def _short_fraction(group):
    del group["liquid_fraction"]
    group["liquid_fraction"] = np.zeros((N - 1, X.size))


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (_set_nan, r"dataset 'liquid': nan at sample 17 of probe P2"),
        (lambda g: g.__delitem__("time"), r"missing dataset '/probes/time'"),
        (lambda g: g.attrs.__delitem__("sample_interval"), r"missing attribute 'sample_interval'"),
        (_nonuniform, r"dataset 'time': non-uniform at sample 100"),
        (_decreasing, r"dataset 'time': not increasing at sample 50"),
        (_short_fraction, r"dataset 'liquid_fraction': expected shape \(20000, 4\)"),
        (lambda g: g["liquid"].__setitem__((3, 1), 0.5), r"0.5 \(expected 0 or 1\) at sample 3"),
    ],
    ids=[
        "nan",
        "missing-dataset",
        "missing-attribute",
        "non-uniform",
        "decreasing",
        "shape",
        "0.5",
    ],
)
def test_probe_file_defects_are_named(tmp_path, edit, message):
    path = write_kh_probes(tmp_path / "probes.h5")
    _corrupt(path, edit)
    with pytest.raises(ProbeDataError, match=message) as info:
        load_probes(path)
    assert str(path) in str(info.value)
    print(f"\n{info.value}")


def test_missing_or_foreign_probe_file(tmp_path):
    with pytest.raises(ProbeDataError, match="no such probe file"):
        load_probes(tmp_path / "none.h5")
    (tmp_path / "text.h5").write_text("not hdf5")
    with pytest.raises(ProbeDataError, match="not a readable HDF5 file"):
        load_probes(tmp_path / "text.h5")


# --- spectra and the fundamental ---------------------------------------------------------------


def test_fundamental_and_harmonic_of_a_smooth_signal():
    freqs, csd = csd_raw(two_tone(T), two_tone(T - 131e-6), DT)
    peak = find_fundamental(freqs, csd, DURATION)
    err0, err1 = abs(peak.f0 - F0) / F0, abs(peak.f1 - 2 * F0) / (2 * F0)
    print(f"\nraw CSD: f0 error {err0:.2e}, f1 error {err1:.2e}, {peak.significance:.3g} x floor")
    assert peak.found and peak.resolution == pytest.approx(1 / DURATION)
    assert err0 < 0.01 and err1 < 0.01


@pytest.mark.parametrize(("method", "bound"), [("raw", 0.2), ("pad4", 0.02), ("welch", 0.02)])
def test_peak_location_within_the_claimed_fraction_of_a_bin(method, bound):
    n, dt = 4000, 1e-4
    t = np.arange(n) * dt
    worst = 0.0
    for offset in np.linspace(0.0, 1.0, 21):
        f = (160 + offset) / (n * dt)  # 160 bins of the raw spectrum, 40 of the Welch one
        s = np.sin(2 * np.pi * f * t + 0.3)
        if method == "welch":
            freqs, power = csd_welch(s, s, dt)
        else:
            freqs, power = csd_raw(s, s, dt, pad=4 if method == "pad4" else 1)
        bin_width = 1 / (n * dt) if method != "welch" else freqs[1]
        peak = find_fundamental(freqs, power, n * dt)
        worst = max(worst, abs(peak.f0 - f) / bin_width)
    print(f"\n{method}: largest peak error {worst:.3f} bins")
    assert worst < bound


def test_binary_square_wave():
    s = kh_signals(walk=0.0)
    for name, (freqs, csd) in {
        "raw": csd_raw(s[:, 0], s[:, 2], DT),
        "welch": csd_welch(s[:, 0], s[:, 2], DT),
    }.items():
        peak = find_fundamental(freqs, csd, DURATION)
        err0, err1 = abs(peak.f0 - F0) / F0, abs(peak.f1 - 2 * F0) / (2 * F0)
        print(f"\nbinary, {name} CSD: f0 error {err0:.2e}, f1 error {err1:.2e}")
        assert err0 < 0.01 and err1 < 0.01


def test_independent_noises_give_no_clear_peak():
    rng = np.random.default_rng(1)
    false_alarms = 0
    for _ in range(100):
        a, b = (rng.random((2, 4500)) < 0.5).astype(float)
        freqs, csd = csd_raw(a, b, DT)
        peak = find_fundamental(freqs, csd, 4500 * DT)
        false_alarms += peak.found
    print(f"\nraw |CSD| of independent binary noises: {false_alarms}/100 with a peak")
    assert false_alarms <= 2
    assert not peak.found and peak.f0 is None and peak.reason.startswith("no clear peak")
    print(peak.reason)


def test_too_short_record_gives_no_clear_peak():
    t = np.arange(3000) * DT
    s = np.sin(2 * np.pi * 3.0 / (3000 * DT) * t) > 0  # three periods
    freqs, power = spectrum(s, DT)
    peak = find_fundamental(freqs, np.abs(power) ** 2, 3000 * DT)
    print(f"\n{peak.reason}")
    assert not peak.found and "periods" in peak.reason


# --- delays and velocities ----------------------------------------------------------------------


def test_delay_of_a_smooth_signal():
    tau = 12.37 * DT
    result = time_delay(two_tone(T), two_tone(T - tau), DT)
    err = abs(result.delay - tau) / DT
    print(f"\nsmooth: delay error {err:.3f} samples, correlation {result.correlation:.3f}")
    assert result.found and err < 0.1
    assert time_delay(two_tone(T - tau), two_tone(T), DT).delay == pytest.approx(-result.delay)


def test_delay_of_binary_signals():
    s = kh_signals(walk=0.01, flips=0.02)
    for k in (1, 2, 3):
        tau = (X[k] - X[0]) / SPEED
        result = time_delay(s[:, 0], s[:, k], DT)
        err = abs(result.delay - tau) / DT
        print(f"\nbinary P0-P{k}: delay error {err:.3f} samples, corr {result.correlation:.3f}")
        assert err < 1.0


def test_no_clear_delay():
    rng = np.random.default_rng(2)
    a, b = (rng.random((2, N)) < 0.5).astype(float)
    result = time_delay(a, b, DT)
    print(f"\nindependent noises: {result.reason}")
    assert not result.found and result.delay is None
    s = kh_signals()
    edge = time_delay(s[:, 0], s[:, 3], DT, max_lag=100 * DT)  # the true delay is 197 samples
    assert not edge.found and "edge" in edge.reason
    assert not time_delay(np.ones(N), s[:, 0], DT).found


def test_convective_and_dimotakis_velocity():
    assert convective_velocity(0.5e-3, 283e-6) == pytest.approx(1.767, abs=1e-3)  # paper 1.77
    # case A by hand: (sqrt(1233) 0.86 + sqrt(1.2) 58.3) / (sqrt(1233) + sqrt(1.2))
    #               = (30.1981 + 63.8644) / (35.1141 + 1.0954) = 2.5977 m/s (paper 2.59)
    assert dimotakis_velocity(1233.0, 0.86, 1.2, 58.3) == pytest.approx(2.5977, abs=1e-4)
    assert dimotakis_velocity(1000.0, 1.0, 1000.0, 3.0) == pytest.approx(2.0)
    with pytest.raises(ValueError):
        convective_velocity(1e-3, 0.0)


# --- profiles and convergence ------------------------------------------------------------------


def _particles(shift: float = 0.0) -> dict[str, np.ndarray]:
    """Liquid (phase 1) particles with field 2 x in the band |y| < 1 mm, others outside it or
    of the gas phase with other values; x on a lattice symmetric about each 1 mm bin centre."""
    x, row = np.meshgrid((np.arange(100) + 0.5) * 1e-4, np.arange(-15, 16))
    x, row = x.ravel(), row.ravel()
    y = (row + shift) * 1e-4
    phase = np.where(row % 3 == 0, 0, 1)  # whole rows, so each bin stays symmetric
    pressure = np.where(phase == 1, 2.0 * x, -1.0)
    pressure[np.abs(y) >= 1e-3] = 100.0
    velocity = np.column_stack([pressure, np.zeros_like(x)])
    return {"position": np.column_stack([x, y]), "phase": phase, "pressure": pressure,
            "velocity": velocity}  # fmt: skip


def test_band_averaged_profile_recovers_the_field(tmp_path):
    path = SnapshotWriter(tmp_path).write(0, 0.0, _particles(0.3))
    profile = band_averaged_profile(
        [_particles(), path], "pressure", half_width=1e-3, phase=1, bins=10, x_range=(0, 1e-2)
    )
    err = np.max(np.abs(profile.mean - 2.0 * profile.x))
    print(f"\nband-averaged 2 x: max error {err:.2e}; samples per bin {profile.count[0]}")
    assert err < 1e-12 and (profile.count > 0).all()
    velocity = band_averaged_profile(
        [_particles()], "velocity", half_width=1e-3, phase=1, bins=np.linspace(0, 1e-2, 11),
        component=0,
    )  # fmt: skip
    np.testing.assert_allclose(velocity.mean, 2.0 * velocity.x, rtol=1e-12)
    with pytest.raises(ValueError, match="vector"):
        band_averaged_profile([_particles()], "velocity", half_width=1e-3)
    with pytest.raises(ValueError, match="no field 'viscosity'"):
        band_averaged_profile([_particles()], "viscosity", half_width=1e-3)
    with pytest.raises(ValueError, match="no particles"):
        band_averaged_profile([_particles()], "pressure", half_width=1e-3, y0=1.0)


def test_convergence_measures():
    assert compare_frequencies(1252.0, 1307.0) == pytest.approx(0.0439, abs=1e-4)  # case E
    x_fine, x_coarse = np.linspace(0, 6e-3, 61), np.linspace(0, 7e-3, 15)
    exact = compare_profiles(x_fine, x_fine + 1.0, x_fine, 1.01 * (x_fine + 1.0))
    assert exact == pytest.approx(0.01, rel=1e-12)
    err = compare_profiles(x_fine, np.sin(500 * x_fine), x_coarse, np.sin(500 * x_coarse))
    print(f"\nprofile of the same sine on 61 and 15 points: relative L2 difference {err:.2e}")
    assert 0 < err < 0.05
    gaps = np.where(x_coarse > 3e-3, np.nan, x_coarse)
    assert compare_profiles(x_fine, x_fine, x_coarse, gaps) == pytest.approx(0.0, abs=1e-12)


# --- Table 3 ------------------------------------------------------------------------------------

PAPER_SIMULATED = {"A": 251, "B": 755, "C": 958, "E": 1320}
PAPER_CORRECTED = {"B": 1486, "C": 1991}  # the paper's first harmonics, not 2 x simulated
PAPER_EXPERIMENT = {"A": 524, "B": 1479, "C": 2153, "D": 768}


def test_table3_reproduces_the_paper(tmp_path):
    table = table3(PAPER_SIMULATED, PAPER_EXPERIMENT, corrected=PAPER_CORRECTED)
    print(f"\n{table.round(2).T}")
    assert list(table.index) == ["A", "B", "C", "E", "D"]
    assert table.loc[["A", "B", "C", "E"], "corrected"].tolist() == [502, 1486, 1991, 2640]
    # the paper's printed deviations, to the digits it prints
    for case, deviation, corrected, digits in [("A", -52, -4.2, 1), ("B", -49, 0.47, 2),
                                               ("C", -56, -7.5, 1)]:  # fmt: skip
        assert round(table.loc[case, "deviation"]) == deviation
        assert round(table.loc[case, "deviation_corrected"], digits) == corrected
    assert math.isnan(table.loc["D", "simulated"]) and math.isnan(table.loc["E", "deviation"])
    back = pd.read_csv(write_csv(table, tmp_path / "table3.csv"), index_col="case")
    pd.testing.assert_frame_equal(back, table, check_dtype=False)
    plain = table3(PAPER_SIMULATED, PAPER_EXPERIMENT, correction=False)
    assert list(plain.columns) == ["simulated", "experiment", "deviation"]
    with pytest.raises(ValueError, match="correction is off"):
        table3(PAPER_SIMULATED, PAPER_EXPERIMENT, corrected=PAPER_CORRECTED, correction=False)


# --- command line -------------------------------------------------------------------------------


def test_cli_spectra_and_delays(tmp_path):
    probes = write_kh_probes(tmp_path / "probes.h5")
    out = tmp_path / "out"
    pairs = "P0:P1,P0:P2,P0:P3"
    assert main(["-q", "analyse", "spectra", str(probes), "--pairs", pairs, "--out", str(out)]) == 0
    spectra = pd.read_csv(out / "spectra.csv")
    err = (spectra["f0"] - F0).abs().max() / F0
    print(f"\nCLI spectra: largest f0 error {err:.2e}")
    assert err < 0.01 and (out / "csd.png").stat().st_size and (out / "csd.pdf").stat().st_size
    args = ["analyse", "delays", str(probes), "--pairs", pairs, "--out", str(out)]
    assert main(["-q", *args, "--dimotakis", "1233", "0.86", "8.43", "58.3"]) == 0
    delays = pd.read_csv(out / "delays.csv")
    err = (delays["velocity"] - SPEED).abs().max() / SPEED
    print(f"CLI delays: largest convective-velocity error {err:.2e}")
    assert err < 0.02 and delays["spacing"].tolist() == pytest.approx([0.5e-3, 1e-3, 1.5e-3])
    assert delays["dimotakis_velocity"].iloc[0] == pytest.approx(5.25, abs=0.01)  # SPEC: 5.25


def test_cli_table3_and_profile(tmp_path):
    out = tmp_path / "table3.csv"
    args = ["--simulated", "A=251,B=755", "--reference", "A=524,B=1479", "--out", str(out)]
    assert main(["-q", "analyse", "table3", *args, "--corrected", "B=1486"]) == 0
    table = pd.read_csv(out, index_col="case")
    assert table["deviation_corrected"].round(2).tolist() == [-4.2, 0.47]
    assert main(["-q", "analyse", "table3", *args, "--no-correction"]) == 0
    assert "corrected" not in pd.read_csv(out).columns
    writer = SnapshotWriter(tmp_path / "run")
    paths = [str(writer.write(step, 1e-3 * step, _particles())) for step in (0, 1)]
    args = ["--field", "pressure", "--phase", "1", "--half-width", "1e-3", "--bins", "10",
            "--x-range", "0", "1e-2"]  # fmt: skip
    assert main(["-q", "analyse", "profile", *paths, *args, "--out", str(tmp_path / "p")]) == 0
    profile = pd.read_csv(tmp_path / "p" / "profile_pressure.csv")
    np.testing.assert_allclose(profile["mean"], 2 * profile["x"], rtol=1e-12)
    assert (tmp_path / "p" / "profile_pressure.pdf").stat().st_size > 0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["spectra", "{missing}", "--pairs", "P0:P1"], "no such probe file"),
        (["spectra", "{probes}", "--pairs", "P0:P7"], "no probe named 'P7'"),
        (["delays", "{probes}", "--pairs", "P0-P1"], "bad probe pair 'P0-P1'"),
        (["delays", "{nan}", "--pairs", "P0:P1"], "nan at sample 5 of probe P1"),
        (["table3", "--simulated", "A=x", "--reference", "A=1"], "--simulated: bad entry 'A=x'"),
        (["profile", "{missing}", "--field", "p", "--half-width", "1"], "no such snapshot file"),
        (["snapshot", "{probes}"], "not a snapshot file"),
    ],
    ids=["missing-file", "bad-probe", "bad-pair", "nan", "bad-value", "no-snapshot", "not-snap"],
)
def test_cli_bad_input_returns_2_with_one_line(tmp_path, capsys, args, message):
    probes = write_kh_probes(tmp_path / "probes.h5")
    nan = write_kh_probes(tmp_path / "nan.h5")
    with h5py.File(nan, "r+") as f:
        f["probes/liquid"][5, 1] = np.nan
    names = {"missing": tmp_path / "none.h5", "probes": probes, "nan": nan}
    argv = [a.format(**names) for a in args] + ["--out", str(tmp_path / "out")]
    assert main(["analyse", *argv]) == EXIT_INPUT
    err = capsys.readouterr().err
    print(f"\n{err.strip()}")
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def _convergence_table(tmp_path, pairs, runs):
    """`analyse convergence` of a fine and a coarse directory, each written from its spectra
    f0 per pair and its viscosity profile (x, mean, count): runs = {name: (f0s, profile)}."""
    for name, (f0, profile) in runs.items():
        d = tmp_path / name
        d.mkdir()
        pd.DataFrame({"pair": pairs, "f0": f0}).to_csv(d / "spectra.csv", index=False)
        pd.DataFrame(profile).to_csv(d / "profile_viscosity.csv", index=False)
    out = tmp_path / "convergence.csv"
    args = ["-q", "analyse", "convergence", str(tmp_path / "fine"), str(tmp_path / "coarse")]
    assert main([*args, "--out", str(out)]) == 0
    table = pd.read_csv(out, index_col="quantity")
    print(f"\n{table}")
    return table, out


def test_cli_convergence_compares_two_resolutions(tmp_path, capsys):
    """f0 per pair and each profile of two analysis directories, e.g. of the paper's case E
    at 20 and 10 um (CSD peaks 1252 and 1307 Hz: 4.4 %)."""
    x = np.linspace(0.0, 1.0, 11)
    table, out = _convergence_table(tmp_path, ["P0:P5"], {
        "coarse": ([1252.0], {"x": x, "mean": 2.0 * x, "count": 5}),
        "fine": ([1307.0], {"x": x, "mean": 2.1 * x, "count": 5}),
    })  # fmt: skip
    assert table.loc["f0 P0:P5", "relative_difference"] == pytest.approx(1252 / 1307 - 1)
    assert table.loc["profile_viscosity", "relative_difference"] == pytest.approx(0.1 / 2.1)
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["-q", "analyse", "convergence", str(empty), str(empty), "--out", str(out)]) == 2
    assert "nothing to compare" in capsys.readouterr().err


def test_cli_snapshot_window_and_series(tmp_path, capsys):
    """--window keeps only the particles inside it (Fig. 12's close-up); `series` draws the
    frames in time order (Fig. 18); a reversed window is bad input."""
    from jetsph.plotting.figures import _particles as inside

    writer = SnapshotWriter(tmp_path / "run")
    paths = [str(writer.write(step, 1e-4 * step, _particles())) for step in (2, 0, 1)]
    window = ["0.002", "0.004", "-0.0005", "0.0005"]
    position, values = inside(_particles(), "pressure", [float(v) for v in window])
    print(f"\n{len(position)} of {len(_particles()['position'])} particles in the window")
    assert 0 < len(position) < len(_particles()["position"]) and len(values) == len(position)
    assert (position[:, 0] >= 2.0).all() and (position[:, 0] <= 4.0).all()  # mm
    out = tmp_path / "fig"
    args = ["-q", "analyse", "snapshot", paths[0], "--color", "pressure", "--window", *window]
    assert main([*args, "--out", str(out)]) == 0
    assert (out / "snapshot_00000002_pressure.png").stat().st_size > 0
    assert main(["-q", "analyse", "series", *paths, "--window", *window, "--out", str(out)]) == 0
    assert (out / "series.png").stat().st_size > 0 and (out / "series.pdf").stat().st_size > 0
    bad = ["-q", "analyse", "series", *paths, "--window", "0.004", "0.002", "0", "1"]
    assert main([*bad, "--out", str(out)]) == EXIT_INPUT
    assert "expected X0 < X1" in capsys.readouterr().err


def test_cli_convergence_keeps_pairs_without_a_peak_with_a_note(tmp_path):
    """A pair with no clear peak at one resolution, and a profile with no samples, are rows
    with a note (a result at a short record), not an error."""
    empty = {"x": [0.0, 1.0], "mean": [np.nan, np.nan], "count": 0}
    table, _ = _convergence_table(tmp_path, ["P8:P13", "P8:P18"], {
        "coarse": ([1252.0, None], empty), "fine": ([1307.0, 800.0], empty),
    })  # fmt: skip
    assert table.loc["f0 P8:P13", "relative_difference"] == pytest.approx(1252 / 1307 - 1)
    assert pd.isna(table.loc["f0 P8:P18", "relative_difference"])
    assert table.loc["f0 P8:P18", "note"] == "no clear peak at the other resolution"
    assert "at least two finite points" in table.loc["profile_viscosity", "note"]


def test_phase_compressibility_finds_the_largest_density_error_and_mach_number(tmp_path):
    """Two snapshots of a liquid (phase 0) and a gas (phase 1): the liquid's worst particle is
    3 % dense in the second, a buffer particle 50 % (not counted), the gas 1 % light."""
    from jetsph.analysis import phase_compressibility
    from jetsph.particles import BUFFER, FLUID

    phases = [{"name": "liquid", "density": 1000.0, "sound_speed": 20.0},
              {"name": "gas", "density": 1.0, "sound_speed": 600.0}]  # fmt: skip
    n = 200
    phase = np.repeat([0, 1], n // 2).astype(np.int8)
    kind = np.full(n, FLUID, dtype=np.int8)
    writer, paths = SnapshotWriter(tmp_path), []
    for step, (dense, fast) in enumerate(((1.01, 5.0), (1.03, 12.0))):
        density = np.where(phase == 0, 1000.0, 1.0)
        density[3], density[150] = 1000.0 * dense, 0.99
        density[4], kind[4] = 1500.0, FLUID | BUFFER
        velocity = np.zeros((n, 2))
        velocity[7, 1] = fast
        fields = {"position": np.zeros((n, 2)), "velocity": velocity, "density": density,
                  "kind": kind, "phase": phase}  # fmt: skip
        paths.append(writer.write(step, 1e-3 * step, fields))
    liquid, gas = phase_compressibility(paths, phases)
    print(f"\n{liquid}\n{gas}")
    assert (liquid.phase, gas.phase) == ("liquid", "gas")
    assert math.isclose(liquid.largest, 0.03, rel_tol=1e-9) and liquid.time_of_largest == 1e-3
    assert math.isclose(liquid.mach, 0.6) and gas.mach == 0.0
    assert math.isclose(gas.largest, 0.01, rel_tol=1e-9) and liquid.p99 < liquid.largest
