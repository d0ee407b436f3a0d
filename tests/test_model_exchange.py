"""Model Exchange (docs/model-exchange.md): fmpy's ME simulation of the test-only `events` FMU
(fmu-events: bouncing ball, stair) agrees with the master and with the analytic event times, and
the plant alone as Model Exchange in the master agrees with fmpy's CVode run.

The events FMU is packed by scripts/test.sh (`fmu-pack --only events`) into FMU_TEST_DIR
(default target/fmu-test); a missing FMU is a failure, never a skip.
"""
import csv
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT

FMU_TEST_DIR = pathlib.Path(os.environ.get("FMU_TEST_DIR", ROOT / "target" / "fmu-test"))
G, E, H0, V_MIN, STAIR = 9.81, 0.7, 1.0, 0.1, 0.2505


@pytest.fixture(scope="session")
def events_fmu() -> pathlib.Path:
    path = FMU_TEST_DIR / "events.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/test.sh (or `cargo run --release -p fmu-pack -- --only events {FMU_TEST_DIR}`)")
    return path


def analytic_bounces():
    """(time, upward speed after it) of each bounce from rest at H0, the last one resting."""
    out, v = [], math.sqrt(2 * G * H0)
    t = v / G
    while True:
        after = E * v
        if after < V_MIN:
            out.append((t, 0.0))
            return out
        out.append((t, after))
        t += 2 * after / G
        v = after


def bounces_of(times, counts, bounce_time, bounce_speed):
    """The bounces as the FMU recorded them, from the rows where the count grows."""
    out = []
    for k in range(1, len(times)):
        if counts[k] > counts[k - 1]:
            assert counts[k] == counts[k - 1] + 1, f"two bounces in one interval at t = {times[k]}"
            out.append((bounce_time[k], bounce_speed[k]))
    return out


def run_master(master_bin, tmp_path, system_text):
    system = tmp_path / "system.toml"
    system.write_text(system_text)
    out = tmp_path / "run.csv"
    subprocess.run([str(master_bin), "simulate", "--system", str(system), "--out", str(out), "--quiet"],
                   check=True, capture_output=True, timeout=600)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


RECORD = "".join(f'[[record]]\nvar = "ball.{v}"\ncolumn = "{v}"\n'
                 for v in ["h", "v", "bounces", "bounce_time", "bounce_speed", "stair", "stair_time"])


def test_fmpy_and_the_master_agree_with_the_analytic_event_times(events_fmu, master_bin, tmp_path):
    exact = analytic_bounces()
    assert len(exact) == 11
    fm = simulate_fmu(str(events_fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                      stop_time=4.0, output_interval=1e-3, start_values={"stair_period": STAIR},
                      output=["h", "v", "bounces", "bounce_time", "bounce_speed", "stair", "stair_time"])
    fmpy_bounces = bounces_of(fm["time"], fm["bounces"], fm["bounce_time"], fm["bounce_speed"])
    ms = run_master(master_bin, tmp_path, (
        f'stop_time = 4.0\nstep = 0.001\n\n[[fmu]]\nname = "ball"\npath = "{events_fmu}"\n'
        f'rtol = 1e-10\natol = 1e-10\n[fmu.parameters]\nstair_period = {STAIR}\n\n{RECORD}'))
    master_bounces = bounces_of(ms["time"], ms["bounces"], ms["bounce_time"], ms["bounce_speed"])
    assert len(fmpy_bounces) == len(exact)
    assert len(master_bounces) == len(exact)
    for (tf, vf), (tm, vm), (t, v) in zip(fmpy_bounces, master_bounces, exact):
        assert abs(tm - t) < 1e-9, (tm, t)
        assert abs(vm - v) < 1e-8, (vm, v)
        # fmpy locates the crossing with CVode's root finding and its own event handling.
        assert abs(tf - t) < 1e-6, (tf, t)
        assert abs(vf - v) < 1e-5, (vf, v)
        assert abs(tf - tm) < 1e-6
    # The stair's time events: every step at its exact time in both.
    for res in (fm, ms):
        last = res["stair"][-1]
        assert last == math.floor(4.0 / STAIR)
        assert abs(res["stair_time"][-1] - last * STAIR) < 1e-9
    # Between events both follow the same trajectory.
    assert np.max(np.abs(fm["h"] - ms["h"])) < 1e-5


def test_the_plant_alone_as_model_exchange_agrees_with_fmpys_cvode(plant_fmu, master_bin, tmp_path):
    start = {"tau_1": 4.8, "tau_2": 4.0, "tau_3": 5.2, "qd0_1": 0.2}
    stop = 1.0
    fm = simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-12,
                      stop_time=stop, output_interval=1e-3, start_values=start, output=["q_1", "q_2", "q_3"])
    params = "".join(f"{k} = {v}\n" for k, v in start.items())
    record = "".join(f'[[record]]\nvar = "plant.q_{i}"\ncolumn = "q_{i}"\n' for i in (1, 2, 3))
    ms = run_master(master_bin, tmp_path, (
        f'stop_time = {stop}\nstep = 0.001\n\n[[fmu]]\nname = "plant"\npath = "{plant_fmu}"\n'
        f'interface = "model-exchange"\nrtol = 1e-12\natol = 1e-12\n[fmu.parameters]\n{params}\n{record}'))
    assert len(fm["time"]) == len(ms["time"])
    d = max(np.max(np.abs(fm[f"q_{i}"] - ms[f"q_{i}"])) for i in (1, 2, 3))
    print(f"plant ME, master tsit45 vs fmpy CVode: {d:.3e} rad")
    assert d < 1e-7
    # Not a robot at rest: the joints move by far more than the tolerance.
    assert np.max(np.abs(ms["q_1"] - ms["q_1"][0])) > 1e-2
