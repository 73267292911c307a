#!/usr/bin/env python3
"""The seed's controller flown in RotorPy's Crazyflie: the figures tests/rotorpy_crosscheck_test.cc
holds quadtune's `--plant crazyflie` to (tests/data/rotorpy_crazyflie.csv).

RotorPy (github.com/spencerfolk/rotorpy) is a second, independent simulator of the vehicle that
plants/crazyflie.ini describes. This script flies, in RotorPy's Multirotor dynamics with its
crazyflie_params, the controller of the seed paper written here from its equations (the course
handout's reference sheet, shared/reference/crazyflie.md), not from quadtune's code:
  - outer loop: F = m (-kp e - kd e_dot + p_dd_d), theta_d = asin(Fx / u1), phi_d = asin(-Fy / u1),
    u1 taken as at least half the model's weight there, arguments clamped to [-1, 1];
  - sliding surfaces s = e_dot + lambda e (angle errors wrapped), sat(s) = clamp(s / b, -1, 1);
  - laws, eqs (10)-(13): u1 = m / (cos phi cos theta) (g + z_dd_d - lambda1 e_z_dot - k1 sat(s1)),
    u2 = -(Iy - Iz) theta_dot psi_dot + Ip Omega theta_dot - Ix lambda2 phi_dot - Ix k2 sat(s2),
    u3 = -(Iz - Ix) phi_dot psi_dot - Ip Omega phi_dot - Iy lambda3 theta_dot - Iy k3 sat(s3),
    u4 = -(Ix - Iy) phi_dot theta_dot - Iz lambda4 psi_dot - Iz k4 sat(s4),
    Omega from the rotor speeds commanded the period before;
  - allocation: the inverse of the handout's mixer, w^2 clamped at 0, w at [w_min, w_max];
  - the controller's model: the handout's vehicle (quadtune's default, no --model-file);
  - odometry: ZYX Euler angles from the rotation, their rates by the ZYX map, world velocity.
It runs at 1 kHz with each command held over one 1 ms step of RotorPy's Multirotor.step (its
scipy solve_ivp, tolerances below), the rotors' first-order lag inside RotorPy's ODE.

Where quadtune's flight differs from RotorPy's vehicle, quadtune's is flown, since the figures
are of quadtune's flight: the vehicle starts at rest on the ground at the first waypoint with its
rotors stopped and stays there until the net vertical force lifts it (RotorPy's own ground model
clamps and damps differently; it is off here); the flight fails as quadtune's does (position error
over 2 m, tilt over 80 deg, all rotors at a limit for 1 s, touchdown in the air). RotorPy has no
rotor gyroscopic term, quadtune's crazyflie plant has the handout's Ip: on the handout trajectory
the net rotor speed Omega stays near 0. Measured when the data were written, quadtune's
`--plant crazyflie` against these flights, k_z on and off alike: RMS equal to 8 digits, the same
failure at the same control step, the sampled positions within 4.2e-10 m and angles within
5.6e-9 rad (the published set, up to 0.3 s before it diverges) and 6e-14 m, 5e-13 rad (the stable
set, 70 s).

usage: rotorpy_crosscheck.py ROTORPY_SOURCE [--commit SHA] [--out FILE] [--flights NAME,...]
Prints one CSV (the test data) on stdout or into FILE. The data of tests/data/rotorpy_crazyflie.csv:
  git --git-dir=ROTORPY.git archive COMMIT | tar -x -C /tmp/rotorpy
  python3 tests/data/rotorpy_crosscheck.py /tmp/rotorpy --commit COMMIT \
      --out tests/data/rotorpy_crazyflie.csv
(numpy and scipy needed: apt-get install python3-scipy; about 8 minutes.)
"""
import argparse
import math
import subprocess
import sys
import time

import numpy as np

# The handout's Crazyflie: the controller's model (reference sheet, "Vehicle").
MODEL = dict(m=0.027, l=0.046, Ix=16.571710e-6, Iy=16.571710e-6, Iz=29.261652e-6,
             Ip=12.65625e-8, kF=1.28192e-8, kM=5.964552e-3, w_min=0.0, w_max=2618.0, g=9.81)
# The course handout's waypoints (t, x, y, z), then 5 s of hold.
WAYPOINTS = [(0, 0, 0, 0), (5, 0, 0, 1), (20, 1, 0, 1), (35, 1, 1, 1), (50, 0, 1, 1), (65, 0, 0, 1)]
HOLD_S = 5.0
STEP_S = 1e-3
# The gain sets flown: the seed's published set, and a stable set from another public
# implementation (reference sheet: 90/10, lambda 7, 12, 12, 8, k 10, 120, 120, 10, b 1).
GAINS = {
    "published": dict(kp=40, kd=1, k=(15, 100, 100, 10), lam=(7, 15, 15, 5), b=(1, 1, 1, 1)),
    "kp90_kd10": dict(kp=90, kd=10, k=(10, 120, 120, 10), lam=(7, 12, 12, 8), b=(1, 1, 1, 1)),
}
# The quadtune command line of each set (the test flies the same).
GAIN_ARGUMENTS = {
    "published": "--gains published",
    "kp90_kd10": "--kp 90 --kd 10 --k1 10 --k2 120 --k3 120 --k4 10 --lambda1 7 --lambda2 12 "
                 "--lambda3 12 --lambda4 8",
}
INTEGRATOR = {"method": "DOP853", "rtol": 1e-11, "atol": 1e-12}
SAMPLE_TIMES = (1.0, 3.0, 6.0, 10.0, 14.0, 20.0, 30.0, 45.0, 60.0, 69.0)
MAX_POSITION_ERROR_M = 2.0
MAX_TILT_RAD = math.radians(80.0)
MAX_RUNAWAY_S = 1.0
MAX_TOUCHDOWN_HEIGHT_M = 0.1
MAX_IMPACT_SPEED_M_S = 1.0
MAX_GROUNDED_S = 1.0


def quintic(t):
    """Position, velocity, acceleration of the reference at t (rest at every waypoint)."""
    w = WAYPOINTS
    if t <= w[0][0]:
        return np.array(w[0][1:], float), np.zeros(3), np.zeros(3)
    if t >= w[-1][0]:
        return np.array(w[-1][1:], float), np.zeros(3), np.zeros(3)
    for (t0, *p0), (t1, *p1) in zip(w, w[1:]):
        if t0 <= t < t1:
            d, tau = t1 - t0, (t - t0) / (t1 - t0)
            dp = np.array(p1, float) - np.array(p0, float)
            shape = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
            rate = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / d
            accel = (60 * tau - 180 * tau**2 + 120 * tau**3) / d**2
            return np.array(p0, float) + dp * shape, dp * rate, dp * accel
    raise ValueError(t)


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def sat(x):
    return min(1.0, max(-1.0, x))


class SeedController:
    """The seed's PD outer loop and four boundary-layer sliding-mode laws, eqs (10)-(13)."""

    def __init__(self, gains, model):
        self.g, self.m = gains, model
        a = model["l"] / math.sqrt(2.0)
        kF, kM = model["kF"], model["kM"]
        # The handout's mixer (rotors 1..4 at (+a,-a), (-a,-a), (-a,+a), (+a,+a); 1 and 3 ccw).
        mixer = np.array([[kF, kF, kF, kF],
                          [-kF * a, -kF * a, kF * a, kF * a],
                          [-kF * a, kF * a, kF * a, -kF * a],
                          [-kF * kM, kF * kM, -kF * kM, kF * kM]])
        self.allocation = np.linalg.inv(mixer)
        self.omega = 0.0  # w1 - w2 + w3 - w4 of the last command.

    def update(self, pos, vel, euler, rates, tilt_cosine, t):
        g, m = self.g, self.m
        ref_p, ref_v, ref_a = quintic(t)
        e, e_dot = pos - ref_p, vel - ref_v
        phi, theta, psi = euler
        phi_dot, theta_dot, psi_dot = rates
        s1 = e_dot[2] + g["lam"][0] * e[2]
        c = max(tilt_cosine, 1e-6) if tilt_cosine >= 0 else min(tilt_cosine, -1e-6)
        u1 = m["m"] / c * (m["g"] + ref_a[2] - g["lam"][0] * e_dot[2]
                           - g["k"][0] * sat(s1 / g["b"][0]))
        fx = m["m"] * (-g["kp"] * e[0] - g["kd"] * e_dot[0] + ref_a[0])
        fy = m["m"] * (-g["kp"] * e[1] - g["kd"] * e_dot[1] + ref_a[1])
        thrust = max(u1, 0.5 * m["m"] * m["g"])
        theta_d = math.asin(sat(fx / thrust))
        phi_d = math.asin(sat(-fy / thrust))
        s2 = phi_dot + g["lam"][1] * wrap(phi - phi_d)
        s3 = theta_dot + g["lam"][2] * wrap(theta - theta_d)
        s4 = psi_dot + g["lam"][3] * wrap(psi)
        ix, iy, iz, ip = m["Ix"], m["Iy"], m["Iz"], m["Ip"]
        u2 = (-(iy - iz) * theta_dot * psi_dot + ip * self.omega * theta_dot
              - ix * g["lam"][1] * phi_dot - ix * g["k"][1] * sat(s2 / g["b"][1]))
        u3 = (-(iz - ix) * phi_dot * psi_dot - ip * self.omega * phi_dot
              - iy * g["lam"][2] * theta_dot - iy * g["k"][2] * sat(s3 / g["b"][2]))
        u4 = (-(ix - iy) * phi_dot * theta_dot - iz * g["lam"][3] * psi_dot
              - iz * g["k"][3] * sat(s4 / g["b"][3]))
        squared = self.allocation @ np.array([u1, u2, u3, u4])
        w = np.clip(np.sqrt(np.maximum(squared, 0.0)), m["w_min"], m["w_max"])
        self.omega = w[0] - w[1] + w[2] - w[3]
        return w, ref_p


# quadtune's rotor i (1..4 at (+a,-a), (-a,-a), (-a,+a), (+a,+a)) is RotorPy's r2, r3, r4, r1
# (r1 at (+,+)); the spins agree (RotorPy's rotor_directions [1,-1,1,-1] on r1..r4).
TO_ROTORPY = [3, 0, 1, 2]  # RotorPy rotor j gets quadtune rotor TO_ROTORPY[j].


def odometry(state):
    from scipy.spatial.transform import Rotation
    r = Rotation.from_quat(state["q"]).as_matrix()
    cos_pitch = math.hypot(r[2, 1], r[2, 2])
    phi = math.atan2(r[2, 1], r[2, 2])
    theta = math.atan2(-r[2, 0], cos_pitch)
    psi = math.atan2(r[1, 0], r[0, 0])
    p, q, rr = state["w"]
    sp, cp = math.sin(phi), math.cos(phi)
    yz = q * sp + rr * cp
    rates = (p + yz * math.tan(theta), q * cp - rr * sp, yz / math.cos(theta))
    return np.array((phi, theta, psi)), np.array(rates), r[2, 2]


def fly(gains_name, k_z, rotorpy_source):
    sys.path.insert(0, rotorpy_source)
    from rotorpy.vehicles.crazyflie_params import quad_params
    from rotorpy.vehicles.multirotor import Multirotor
    params = dict(quad_params)
    params["k_z"] = k_z
    start = {"x": np.zeros(3), "v": np.zeros(3), "q": np.array([0.0, 0.0, 0.0, 1.0]),
             "w": np.zeros(3), "wind": np.zeros(3), "rotor_speeds": np.zeros(4)}
    vehicle = Multirotor(params, initial_state=start, control_abstraction="cmd_motor_speeds",
                         aero=True, enable_ground=False, integrator_kwargs=INTEGRATOR)
    controller = SeedController(GAINS[gains_name], MODEL)
    state = {k: np.array(v, float) for k, v in start.items()}
    on_ground = True
    duration = WAYPOINTS[-1][0] + HOLD_S
    steps = int(round(duration / STEP_S))
    sum_sq, flown, failure, samples = 0.0, 0, None, {}
    at_limit_s = grounded_s = 0.0
    for k in range(steps):
        t = k * STEP_S
        ref_p = quintic(t)[0]
        err = state["x"] - ref_p
        euler, rates, tilt_cosine = odometry(state)
        grounded_s = grounded_s + STEP_S if on_ground and ref_p[2] > MAX_TOUCHDOWN_HEIGHT_M else 0.0
        if not np.all(np.isfinite(np.concatenate([state[n] for n in state]))):
            failure = ("non_finite", t)
        elif np.dot(err, err) > MAX_POSITION_ERROR_M**2:
            failure = ("position_error", t)
        elif tilt_cosine < math.cos(MAX_TILT_RAD):
            failure = ("tilt", t)
        elif grounded_s > MAX_GROUNDED_S:
            failure = ("landed", t)
        if failure:
            break
        for at in SAMPLE_TIMES:
            if abs(t - at) < 0.5 * STEP_S:
                samples[at] = np.concatenate([state["x"], euler])
        command, _ = controller.update(state["x"], state["v"], euler, rates, tilt_cosine, t)
        sum_sq += float(np.dot(err, err))
        flown += 1
        limited = np.all((command <= MODEL["w_min"]) | (command >= MODEL["w_max"]))
        at_limit_s = at_limit_s + STEP_S if limited else 0.0
        if at_limit_s > MAX_RUNAWAY_S:
            failure = ("rotor_runaway", t)
            break
        control = {"cmd_motor_speeds": command[TO_ROTORPY]}
        if on_ground:
            # quadtune's ground: held at rest until the net vertical force is upward.
            lifting = vehicle.statedot(state, control, STEP_S)["vdot"][2] > 0.0
            if not lifting:
                rotors = vehicle.step(state, control, STEP_S)["rotor_speeds"]
                state["rotor_speeds"] = rotors
                continue
            on_ground = False
        state = vehicle.step(state, control, STEP_S)
        if state["x"][2] < 0.0:
            touchdown = t + STEP_S
            reference_z = quintic(touchdown)[0][2]
            if -state["v"][2] > MAX_IMPACT_SPEED_M_S:
                failure = ("ground_impact", touchdown)
                break
            if reference_z > MAX_TOUCHDOWN_HEIGHT_M:
                failure = ("landed", touchdown)
                break
            raise RuntimeError(f"a touchdown at {touchdown} s that quadtune would survive: "
                               "not modelled here")
    rms = math.sqrt(sum_sq / flown) if flown else float("nan")
    return {"rms": rms, "failure": failure, "flown_s": round(flown * STEP_S, 9),
            "samples": samples}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("rotorpy", help="RotorPy's source tree (the folder holding rotorpy/)")
    parser.add_argument("--out", help="write the CSV here (default: stdout)")
    parser.add_argument("--flights", default="published,kp90_kd10",
                        help="gain sets to fly, each with k_z on and off")
    parser.add_argument("--commit", help="RotorPy's commit, for the header, when ROTORPY_SOURCE "
                        "is not a git checkout (an export: git archive COMMIT | tar -x)")
    args = parser.parse_args()
    commit = args.commit
    if commit is None:
        try:
            commit = subprocess.run(["git", "-C", args.rotorpy, "rev-parse", "HEAD"], check=True,
                                    capture_output=True, text=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            sys.exit("rotorpy_crosscheck.py: ROTORPY_SOURCE is not a git checkout: name its "
                     "commit with --commit")
    sys.path.insert(0, args.rotorpy)
    from rotorpy.vehicles.crazyflie_params import quad_params
    k_z = quad_params["k_z"]
    lines = [
        "# RotorPy's Crazyflie flown by the seed's controller: tests/data/rotorpy_crosscheck.py",
        f"# RotorPy commit {commit} (github.com/spencerfolk/rotorpy), rotorpy/vehicles/"
        "multirotor.py Multirotor with crazyflie_params (k_z as the column says), "
        f"solve_ivp {INTEGRATOR}, 1 ms steps, controller at 1 kHz",
        f"# command: {' '.join(['python3', 'tests/data/rotorpy_crosscheck.py'] + sys.argv[1:])}",
        f"# numpy {np.__version__}, python {sys.version.split()[0]}",
        "# quadtune flies each as: quadtune simulate GAINS --plant crazyflie (k_z on; k_z off: the "
        "same plant with inflow-drag-coefficient = 0), GAINS: "
        + "; ".join(f"{name}: {GAIN_ARGUMENTS[name]}" for name in GAINS),
        "# summary rows: time_s is when the flight failed (failure: quadtune's reason) or its "
        "duration (failure: none), rms over the control steps flown; sample rows: the true state "
        "at the control step at time_s",
        "flight,gains,k_z_kg_per_rad,kind,time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,"
        "rms_position_error_m,failure",
    ]
    for name in args.flights.split(","):
        for kz in (k_z, 0.0):
            began = time.time()
            r = fly(name, kz, args.rotorpy)
            print(f"{name} k_z={kz}: rms {r['rms']:.9g} m, failure {r['failure']}, "
                  f"{time.time() - began:.0f} s", file=sys.stderr)
            head = f"{name}_kz_{'on' if kz else 'off'},{name},{kz!r}"
            reason, end_s = r["failure"] if r["failure"] else ("none", r["flown_s"])
            lines.append(f"{head},summary,{end_s!r},,,,,,,{r['rms']!r},{reason}")
            for at, sample in sorted(r["samples"].items()):
                values = ",".join(repr(float(v)) for v in sample)
                lines.append(f"{head},sample,{at!r},{values},,")
    text = "\n".join(lines) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
