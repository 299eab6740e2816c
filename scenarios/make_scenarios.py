"""Regenerates the scenario input CSVs of this folder (run from anywhere:
``python scenarios/make_scenarios.py``). The CSVs are the data; this script only documents
how they were made. Every input change lies on the 0.1 s grid and ramps are staircases of
0.1 s steps (see README.md: communication-step independence)."""
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "python"))
from sim import Profile, write_input_csv  # noqa: E402


def idle():
    # Fig. 5: A system off, B on without pedals (engine spins up), C steady idle
    return Profile(ignition=0).hold(2).set(ignition=1).hold(8)


def acceleration():
    # Fig. 6: A idling, B accelerator ramp, C accelerator held (cruise)
    return Profile().hold(3).ramp(3, accelerator=0.45).hold(9)


def deceleration():
    # Fig. 7: get to a cruise first, then A, B brake pressed and released,
    # C brake held until the vehicle halts, D brake released: neutral, engine idles
    p = Profile().hold(1).ramp(4, accelerator=0.8).hold(3)      # cruise at about 2 rad/s
    p.set(accelerator=0).hold(1)                                  # foot off the accelerator
    p.ramp(0.5, brake=0.2).ramp(0.5, brake=0).hold(2)             # A
    p.ramp(0.5, brake=0.2).ramp(0.5, brake=0).hold(2)             # B
    p.ramp(1, brake=0.5).hold(6)                                  # C
    p.set(brake=0).hold(5)                                        # D
    return p


def reverse():
    # Fig. 8: reverse switch at standstill, then the accelerator pressed (twice, further)
    p = Profile().hold(2).set(reverse=1).hold(1)
    p.ramp(2, accelerator=0.4).hold(4)
    p.ramp(2, accelerator=0.8).hold(4)
    return p


def engine_failure():
    # driving on both machines, engine fails while moving, the DC motor alone
    # accelerates further, cruises, brakes and stops the vehicle
    p = Profile().hold(2).ramp(3, accelerator=0.5).hold(4)
    p.set(engine_failed=1).hold(5)
    p.ramp(3, accelerator=1.0).hold(8)
    p.set(accelerator=0).ramp(1, brake=0.5).hold(8)
    p.set(brake=0).hold(3)
    return p


def autonomous():
    # robot mode: speed_command steps and ramps, forward and backward
    p = Profile(autonomous=1).hold(2)
    p.set(speed_command=1.0).hold(6)
    p.ramp(3, speed_command=2.5).hold(5)
    p.set(speed_command=0.5).hold(6)
    p.set(speed_command=0.0).hold(3)
    p.set(speed_command=-0.8).hold(6)
    p.ramp(2, speed_command=-1.2).hold(4)
    p.set(speed_command=0.0).hold(4)
    return p


def drive_cycle():
    # about 120 s of mixed driving with an external load (hill up, hill down)
    p = Profile().hold(3)
    p.ramp(3, accelerator=0.5).hold(8)                            # to a low cruise
    p.set(load_torque=1.0).hold(12)                               # uphill
    p.set(load_torque=0.0).hold(6)
    p.ramp(3, accelerator=0.9).hold(10)                           # faster, DC motor helps
    p.set(load_torque=-0.5).hold(8)                               # downhill
    p.set(load_torque=0.0).hold(3)
    p.set(accelerator=0.0).ramp(1, brake=0.25).ramp(1, brake=0).hold(6)   # slow down
    p.ramp(2, accelerator=0.6).hold(6)                            # speed up again
    p.set(load_torque=0.5).hold(8).set(load_torque=0.0).hold(4)   # headwind
    p.set(accelerator=0.0).ramp(1, brake=0.5).hold(8)             # stop
    p.set(brake=0.0).hold(2)
    p.set(reverse=1).hold(1).ramp(2, accelerator=0.4).hold(5)     # back up
    p.set(accelerator=0.0).ramp(1, brake=0.5).hold(5)             # stop
    p.set(brake=0.0, reverse=0).hold(5)
    p.set(ignition=0).hold(6)                                     # switch off
    return p


SCENARIOS = {
    "idle": idle,
    "acceleration": acceleration,
    "deceleration": deceleration,
    "reverse": reverse,
    "engine_failure": engine_failure,
    "autonomous": autonomous,
    "drive_cycle": drive_cycle,
}

if __name__ == "__main__":
    for name, make in SCENARIOS.items():
        p = make()
        write_input_csv(HERE / f"{name}.csv", p.array())
        print(f"{name}.csv: {p.duration:g} s")
