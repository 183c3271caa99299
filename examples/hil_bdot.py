#!/usr/bin/env python3
"""A B-dot detumble of a 1U CubeSat, closed through the cage by `helmcal hil` (docs/hil.md).

The satellite tumbles; each control step this program sends the field in its body frame (the
fixture frame: the satellite sits in the fixture as mounted) to `helmcal hil`, which sets it in the
coils; the satellite's own magnetometer reads it and helmcal streams the readings back; the B-dot
law commands the magnetorquers from the rate of change of those readings (m = -k dB/dt, each axis
saturated); the rigid-body attitude is integrated over the step in small sub-steps with the torque
m x B; and the next field goes out. Python standard library only.

In a fixed field the torque m x B is perpendicular to B, so the angular momentum along B stays:
no magnetorquer removes it. The default tumble is about an axis nearly perpendicular to the field,
so B-dot brings the rate down in seconds; `--field orbit` turns the field as a dipole's along a
polar orbit (its period shortened with --orbit-period-s) for the general case, which takes orbits.
The inertia and dipole defaults are tuned so that the detumble takes seconds, not the hours of a
real 1U (about 0.002 kg m^2 and 0.2 A m^2).

Usage: hil_bdot.py HOST:PORT TOKEN [--rate-hz 25] [--duration-s 60] [--until-deg-s 1.0] ...
Prints one line per second and at the end a JSON line with the outcome; exit 0 when the rate fell
below --until-deg-s, 1 when it did not within --duration-s, 2 on bad usage or a refused field.
"""

import argparse
import json
import math
import socket
import sys
import time


# --- small vector and quaternion helpers (tuples of floats) ---------------------------------

def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, k):
    return (a[0] * k, a[1] * k, a[2] * k)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def q_mul(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return (pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw)


def q_normalized(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def inertial_to_body(q, v):
    """v (inertial) in the body frame, q rotating body vectors into the inertial frame."""
    w, x, y, z = q
    conj = (w, -x, -y, -z)
    r = q_mul(q_mul(conj, (0.0, v[0], v[1], v[2])), q)
    return (r[1], r[2], r[3])


# --- the satellite --------------------------------------------------------------------------

class Satellite:
    def __init__(self, inertia_kgm2, rate_deg_s, axis):
        self.j = inertia_kgm2
        a = scale(axis, 1.0 / norm(axis))
        self.w = scale(a, math.radians(rate_deg_s))  # rad/s, body frame
        self.q = (1.0, 0.0, 0.0, 0.0)

    def step(self, torque_nm, dt_s):
        # Euler's equations J w' = tau - w x (J w), and q' = q (0, w) / 2.
        jw = (self.j[0] * self.w[0], self.j[1] * self.w[1], self.j[2] * self.w[2])
        gyro = cross(self.w, jw)
        dw = tuple((torque_nm[i] - gyro[i]) / self.j[i] for i in range(3))
        self.w = add(self.w, scale(dw, dt_s))
        dq = q_mul(self.q, (0.0, self.w[0], self.w[1], self.w[2]))
        self.q = q_normalized(tuple(self.q[i] + 0.5 * dq[i] * dt_s for i in range(4)))

    def rate_deg_s(self):
        return math.degrees(norm(self.w))


def inertial_field_ut(kind, t_s, fixed_ut, b0_ut, period_s):
    if kind == "fixed":
        return fixed_ut
    # A dipole's field along a polar orbit (the orbit plane x-z), at argument of latitude theta.
    theta = 2.0 * math.pi * t_s / period_s
    s, c = math.sin(theta), math.cos(theta)
    return (-3.0 * b0_ut * s * c, 0.0, b0_ut * (1.0 - 3.0 * s * s))


# --- the protocol ---------------------------------------------------------------------------

class Link:
    def __init__(self, host, port):
        self.sock = socket.create_connection((host, port), timeout=5.0)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buffer = b""
        self.samples = []  # the sensor's samples pushed since last taken: (t_s, (x, y, z))

    def send(self, message):
        self.sock.sendall((json.dumps(message) + "\n").encode())

    def next_message(self, timeout_s):
        self.sock.settimeout(timeout_s)
        while b"\n" not in self.buffer:
            chunk = self.sock.recv(65536)
            if not chunk:
                raise ConnectionError("helmcal hil closed the connection")
            self.buffer += chunk
        line, self.buffer = self.buffer.split(b"\n", 1)
        return json.loads(line)

    def reply(self, kind, timeout_s=5.0):
        """The next reply of `kind` (or an error), keeping the sensor samples pushed before it."""
        deadline = time.monotonic() + timeout_s
        while True:
            m = self.next_message(max(0.001, deadline - time.monotonic()))
            if m.get("type") == "sample":
                if m.get("instrument") == "sensor":
                    self.samples.append((m["t_s"], tuple(m["field_ut"])))
                continue
            if m.get("type") in (kind, "error"):
                return m

    def drain(self):
        """Takes the sensor samples already received, without waiting."""
        self.sock.setblocking(False)
        try:
            while True:
                chunk = self.sock.recv(65536)
                if not chunk:
                    raise ConnectionError("helmcal hil closed the connection")
                self.buffer += chunk
        except BlockingIOError:
            pass
        finally:
            self.sock.setblocking(True)
        while b"\n" in self.buffer:
            line, self.buffer = self.buffer.split(b"\n", 1)
            m = json.loads(line)
            if m.get("type") == "sample" and m.get("instrument") == "sensor":
                self.samples.append((m["t_s"], tuple(m["field_ut"])))
        taken, self.samples = self.samples, []
        return taken


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("address", help="HOST:PORT that `helmcal hil` prints")
    p.add_argument("token", help="the run's token that `helmcal hil` prints")
    p.add_argument("--rate-hz", type=float, default=25.0, help="control steps per second")
    p.add_argument("--duration-s", type=float, default=60.0, help="give up after this long")
    p.add_argument("--until-deg-s", type=float, default=1.0, help="stop once the rate is below this")
    p.add_argument("--tumble-deg-s", type=float, default=10.0, help="initial rate")
    p.add_argument("--axis", type=float, nargs=3, default=[0.8, 0.1, -0.59],
                   help="initial spin axis, body frame (default nearly perpendicular to the fixed field)")
    p.add_argument("--inertia-kgm2", type=float, nargs=3, default=[0.0020, 0.0022, 0.0018])
    p.add_argument("--dipole-am2", type=float, default=1.0, help="each magnetorquer's largest dipole")
    p.add_argument("--gain", type=float, default=6.0e5, help="B-dot gain k, A m^2 per T/s")
    p.add_argument("--filter-s", type=float, default=0.15, help="time constant of the readings' low-pass")
    p.add_argument("--field", choices=["fixed", "orbit"], default="fixed")
    p.add_argument("--fixed-ut", type=float, nargs=3, default=[24.0, 0.0, 32.0], help="inertial field, --field fixed")
    p.add_argument("--orbit-b0-ut", type=float, default=25.0, help="the dipole's field at the equator, --field orbit")
    p.add_argument("--orbit-period-s", type=float, default=5400.0, help="--field orbit")
    a = p.parse_args()

    host, _, port = a.address.rpartition(":")
    link = Link(host.strip("[]"), int(port))
    link.send({"type": "hello", "token": a.token, "client": "hil_bdot", "rate_hz": a.rate_hz})
    hello = link.reply("hello")
    if hello.get("type") == "error":
        print(f"hil_bdot: refused: {hello['message']}", file=sys.stderr)
        return 2
    link.send({"type": "subscribe", "instruments": ["sensor"]})

    sat = Satellite(a.inertia_kgm2, a.tumble_deg_s, a.axis)
    period_s = 1.0 / a.rate_hz
    t_s = 0.0                  # simulation time: the wall time since the start
    filtered = None            # low-passed sensor reading, uT
    filtered_t_s = None
    b_dot = (0.0, 0.0, 0.0)    # uT/s
    dipole = (0.0, 0.0, 0.0)
    steps = 0
    max_abs_field_ut = 0.0
    start = time.monotonic()
    next_print_s = 0.0
    outcome = "timeout"
    while True:
        b_body_ut = inertial_to_body(sat.q, inertial_field_ut(a.field, t_s, tuple(a.fixed_ut), a.orbit_b0_ut, a.orbit_period_s))
        max_abs_field_ut = max(max_abs_field_ut, max(abs(c) for c in b_body_ut))
        link.send({"type": "set", "id": str(steps), "t_s": t_s, "field_ut": list(b_body_ut)})
        r = link.reply("applied")
        if r.get("type") == "error":
            print(f"hil_bdot: step {steps}: {r['code']}: {r['message']}", file=sys.stderr)
            return 2
        steps += 1
        # B-dot from the magnetometer: its samples low-passed, their rate of change low-passed too.
        for sample_t_s, reading in link.drain():
            if filtered is None:
                filtered, filtered_t_s = reading, sample_t_s
                continue
            dt = sample_t_s - filtered_t_s
            if dt <= 0:
                continue
            alpha = dt / (a.filter_s + dt)
            new = add(filtered, scale(sub(reading, filtered), alpha))
            b_dot = add(b_dot, scale(sub(scale(sub(new, filtered), 1.0 / dt), b_dot), alpha))
            filtered, filtered_t_s = new, sample_t_s
        dipole = tuple(max(-a.dipole_am2, min(a.dipole_am2, -a.gain * c * 1e-6)) for c in b_dot)
        # The attitude over the step, in 1 ms sub-steps, with the field of the step (tesla).
        wait_s = start + steps * period_s - time.monotonic()
        if wait_s > 0:
            time.sleep(wait_s)
        now_s = time.monotonic() - start
        while t_s < now_s:
            h = min(0.001, now_s - t_s)
            b_now = inertial_to_body(sat.q, inertial_field_ut(a.field, t_s, tuple(a.fixed_ut), a.orbit_b0_ut, a.orbit_period_s))
            sat.step(cross(dipole, scale(b_now, 1e-6)), h)
            t_s += h
        if t_s >= next_print_s:
            print(f"t {t_s:6.2f} s  rate {sat.rate_deg_s():6.3f} deg/s  dipole ({dipole[0]:+.2f}, {dipole[1]:+.2f}, "
                  f"{dipole[2]:+.2f}) A m^2", flush=True)
            next_print_s += 1.0
        if sat.rate_deg_s() < a.until_deg_s:
            outcome = "detumbled"
            break
        if t_s > a.duration_s:
            break
    link.send({"type": "status"})
    status = link.reply("status")
    result = {"outcome": outcome, "t_s": round(t_s, 3), "rate_deg_s": sat.rate_deg_s(), "steps": steps,
              "loop_rate_hz": steps / t_s if t_s > 0 else 0.0, "max_abs_field_ut": max_abs_field_ut,
              "refused": status.get("refused")}
    print(json.dumps(result), flush=True)
    return 0 if outcome == "detumbled" else 1


if __name__ == "__main__":
    sys.exit(main())
