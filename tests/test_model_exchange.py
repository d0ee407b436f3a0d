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
    subprocess.run([str(master_bin), "simulate", "--system", str(system), "--out", str(out)],
                   check=True, capture_output=True, timeout=600)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


OUTPUTS = ["h", "v", "bounces", "bounce_time", "bounce_speed", "stair", "stair_time"]
RECORD = "".join(f'[[record]]\nvar = "ball.{v}"\ncolumn = "{v}"\n' for v in OUTPUTS)


#: fmpy's CVode tolerance for the events FMU, and the bound of its event-time errors per unit of it.
#: CVode (BDF, fmpy's atol = rtol x nominal = rtol here) bounds the *local* error of each step by
#: rtol, not the global one: the error of the speed at impact carries into every later flight, and
#: each bounce restarts CVode (CVodeReInit) at order 1 with small steps; the root itself is
#: located to CVode's 100 eps (|t| + |h|), about 1e-13 s. Measured (fmpy 0.3.32), the largest
#: bounce-time error over the 11 bounces is 284, 329, 354, 387 x rtol at rtol 1e-6, 1e-8, 1e-10,
#: 1e-12 (the speed after a bounce: 247, 322, 283, 311 x rtol), growing with the bounce's number
#: (table in docs/model-exchange.md 6). So the bound is 1000 x rtol: 1e-9 s at rtol 1e-12, the
#: issue's 1e-9 s for event times.
FMPY_RTOL = 1e-12
FMPY_ERROR_PER_RTOL = 1000.0


def fmpy_events(events_fmu, rtol):
    # record_events=False: the rows on the output grid only, as the master's.
    return simulate_fmu(str(events_fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                        stop_time=4.0, output_interval=1e-3, start_values={"stair_period": STAIR},
                        record_events=False, output=[*OUTPUTS, "apexes"])


def largest_errors(bounces, exact):
    """The largest (time, speed) errors of recorded bounces against the analytic ones."""
    assert len(bounces) == len(exact), (len(bounces), len(exact))
    return (max(abs(tb - t) for (tb, _), (t, _) in zip(bounces, exact)),
            max(abs(vb - v) for (_, vb), (_, v) in zip(bounces, exact)))


def test_fmpy_and_the_master_agree_with_the_analytic_event_times(events_fmu, master_bin, tmp_path):
    exact = analytic_bounces()
    assert len(exact) == 11
    fm = fmpy_events(events_fmu, FMPY_RTOL)
    fmpy_bounces = bounces_of(fm["time"], fm["bounces"], fm["bounce_time"], fm["bounce_speed"])
    ms = run_master(master_bin, tmp_path, (
        f'stop_time = 4.0\nstep = 0.001\n\n[[fmu]]\nname = "ball"\npath = "{events_fmu}"\n'
        f'rtol = 1e-10\natol = 1e-10\n[fmu.parameters]\nstair_period = {STAIR}\n\n{RECORD}'
        '[[record]]\nvar = "ball.apexes"\ncolumn = "apexes"\n'))
    master_bounces = bounces_of(ms["time"], ms["bounces"], ms["bounce_time"], ms["bounce_speed"])
    # The master (tsit45, rtol 1e-10): the 1e-9 s (measured 6.7e-13 s); a bounce time off
    # by dt moves the speed after it by e g dt < 7e-9 m/s, hence 1e-8 m/s (measured 4.1e-13).
    master_dt, master_dv = largest_errors(master_bounces, exact)
    fmpy_dt, fmpy_dv = largest_errors(fmpy_bounces, exact)
    bound = FMPY_ERROR_PER_RTOL * FMPY_RTOL
    print(f"bounce times against analytic: master {master_dt:.2e} s ({master_dv:.2e} m/s), "
          f"fmpy CVode rtol {FMPY_RTOL:g} {fmpy_dt:.2e} s ({fmpy_dv:.2e} m/s)")
    assert master_dt < 1e-9 and master_dv < 1e-8, (master_dt, master_dv)
    assert fmpy_dt < bound and fmpy_dv < bound, (fmpy_dt, fmpy_dv)
    assert max(abs(tf - tm) for (tf, _), (tm, _) in zip(fmpy_bounces, master_bounces)) < bound + 1e-9
    # fmpy's errors are CVode's tolerance and nothing else (not its event handling): 100 x the
    # rtol gives about 100 x the error (measured 91 x).
    coarse_dt, _ = largest_errors(
        bounces_of(*(fmpy_events(events_fmu, 100 * FMPY_RTOL)[k]
                     for k in ("time", "bounces", "bounce_time", "bounce_speed"))), exact)
    assert coarse_dt > 30 * fmpy_dt, (coarse_dt, fmpy_dt)
    # The stair's time events at their exact times in both (both hand the FMU its nextEventTime),
    # and the apexes' step events: one between two bounces.
    for res in (fm, ms):
        last = res["stair"][-1]
        assert last == math.floor(4.0 / STAIR)
        assert res["stair_time"][-1] == last * STAIR
        assert res["apexes"][-1] == len(exact) - 1
    # The same grid, each bounce in the same row, and the same trajectory between events: a
    # bounce time off by dt (< bound) moves h by at most |v| dt (|v| <= 4.43 m/s) plus the speed
    # error over the rest of the run (< 4 s bound), v by (1 + e) g dt plus the speed error;
    # measured 6.9e-11 m and 3.2e-9 m/s.
    assert np.array_equal(fm["time"], ms["time"])
    assert np.array_equal(fm["bounces"], ms["bounces"])
    assert np.max(np.abs(fm["h"] - ms["h"])) < (4.43 + 4.0) * (bound + 1e-9)
    assert np.max(np.abs(fm["v"] - ms["v"])) < ((1 + E) * G + 1.0) * (bound + 1e-9)


def test_the_plant_alone_as_model_exchange_agrees_with_fmpys_cvode(plant_fmu, master_bin, tmp_path):
    start = {"tau_1": 4.8, "tau_2": 4.0, "tau_3": 5.2, "qd0_1": 0.2}
    stop = 1.0
    fm = simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-12,
                      stop_time=stop, output_interval=1e-3, start_values=start, record_events=False,
                      output=["q_1", "q_2", "q_3"])
    params = "".join(f"{k} = {v}\n" for k, v in start.items())
    record = "".join(f'[[record]]\nvar = "plant.q_{i}"\ncolumn = "q_{i}"\n' for i in (1, 2, 3))
    ms = run_master(master_bin, tmp_path, (
        f'stop_time = {stop}\nstep = 0.001\n\n[[fmu]]\nname = "plant"\npath = "{plant_fmu}"\n'
        f'interface = "model-exchange"\nrtol = 1e-12\natol = 1e-12\n[fmu.parameters]\n{params}\n{record}'))
    assert len(fm["time"]) == len(ms["time"])
    d = max(np.max(np.abs(fm[f"q_{i}"] - ms[f"q_{i}"])) for i in (1, 2, 3))
    print(f"plant ME, master tsit45 vs fmpy CVode: {d:.3e} rad")
    # The 1e-7 rad; measured 9.0e-10 rad (both at rtol 1e-12, docs/model-exchange.md 6).
    assert d < 1e-7
    # Not a robot at rest: the joints move by far more than the tolerance.
    assert np.max(np.abs(ms["q_1"] - ms["q_1"][0])) > 1e-2
