"""pymodbus, a Modbus client SDU did not write, against `sdu hil serve`: it reads the input
image and writes the output image by the documented map (`sdu io map --format json`), and
the twin's ground-truth log must say the same thing.

  python hil_client.py SDU_BINARY WORKDIR

Checks: the pot voltages read over Modbus are the twin's sensor outputs; a fill-valve bit
written for unit FL opens FL's fill valve and no other, and FL rises; when the heartbeat
stops, the PLC watchdog trips within its timeout (the bit in the PLC status word)."""

import csv
import os
import subprocess
import sys
import time

from pymodbus.client import ModbusTcpClient

from common import Fail, run_main, bit, check, free_port, raw_to_v, sdu_map


def main(sdu, work):
    points, inputs, outputs = sdu_map(sdu)
    port = free_port()
    log = os.path.join(work, "hil-truth.csv")
    hil = subprocess.Popen(
        [sdu, "hil", "serve", "--listen", f"127.0.0.1:{port}", "--log", log,
         "--log-rate-hz", "1000", "--duration", "6"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = hil.stdout.readline()
    if not first.startswith("listening on"):
        raise Fail(f"sdu hil serve: {first!r} {hil.stderr.read()}")
    t0 = time.monotonic()
    client = ModbusTcpClient("127.0.0.1", port=port)
    check(client.connect(), f"connected to sdu hil serve on port {port}")

    def read_image():
        r = client.read_holding_registers(inputs["start"], count=inputs["count"])
        if r.isError():
            raise Fail(f"read: {r}")
        return r.registers

    def word(image, p):
        return image[p["address"] - inputs["start"]]

    pot = points[("fl", "pot")]
    out = [0] * outputs["count"]

    def put(p, value):
        out[p["address"] - outputs["start"]] = value

    def set_bits(unit, names):
        w = 0
        for n in names:
            w |= 1 << points[(unit, n)]["format"]["bit"]
        put(points[(unit, "e_lock")], w)  # the control word (every bit is in it)

    readings = []  # (seconds since start, volts, phase)
    hb = 0
    fill_from, fill_to = 1.0, 1.5
    while time.monotonic() - t0 < 3.0:
        t = time.monotonic() - t0
        image = read_image()
        readings.append((t, raw_to_v(pot, word(image, pot))))
        hb = (hb + 1) % 65536
        put(points[(None, "heartbeat")], hb)
        names = ["stepper_enable", "e_lock"]
        if fill_from <= t < fill_to:
            names.append("fill_valve")
        set_bits("fl", names)
        for u in ("fr", "rl", "rr"):
            set_bits(u, ["stepper_enable", "e_lock"])
        r = client.write_registers(outputs["start"], out)
        if r.isError():
            raise Fail(f"write: {r}")
        time.sleep(0.01)
    # The heartbeat stops: the watchdog must trip within its timeout (50 ms) plus a cycle.
    stopped = time.monotonic()
    wd = points[(None, "watchdog_tripped")]
    tripped_after = None
    while time.monotonic() - stopped < 1.0:
        if bit(word(read_image(), wd), wd):
            tripped_after = time.monotonic() - stopped
            break
        time.sleep(0.005)
    check(tripped_after is not None and tripped_after < 0.2,
          f"the watchdog tripped {tripped_after} s after the heartbeat stopped (timeout 0.05 s)")
    client.close()
    hil.wait(timeout=30)
    check(hil.returncode == 0, "sdu hil serve exited 0")

    with open(log) as f:
        rows = list(csv.DictReader(f))
    fl = [float(r["stroke_fl_m"]) for r in rows]
    opened = {c: any(r[f"fill_{c}"] == "1" for r in rows) for c in ("fl", "fr", "rl", "rr")}
    check(opened == {"fl": True, "fr": False, "rl": False, "rr": False},
          f"the FL fill bit opened FL's fill valve only: {opened}")
    before = [float(r["pot_fl_v"]) for r in rows if 0.2 < float(r["t_s"]) < 0.9]
    after_truth = [float(r["pot_fl_v"]) for r in rows if 2.2 < float(r["t_s"]) < 2.9]
    read_before = [v for t, v in readings if 0.3 < t < 0.9]
    read_after = [v for t, v in readings if 2.3 < t < 2.9]
    mean = lambda xs: sum(xs) / len(xs)
    lsb = 10.0 / 27648
    for what, truth, seen in (("before the fill", before, read_before),
                              ("after the fill", after_truth, read_after)):
        d = abs(mean(truth) - mean(seen))
        check(d < 3 * lsb + 0.002,
              f"FL pot {what}: {mean(seen):.4f} V over Modbus, {mean(truth):.4f} V in the twin (|d| = {d * 1e3:.2f} mV)")
    check(min(fl) < fl[0] - 0.0005,
          f"FL rose with the gas let in: stroke {fl[0] * 1e3:.2f} -> {min(fl) * 1e3:.2f} mm")


if __name__ == "__main__":
    run_main(main, sys.argv[1], sys.argv[2])
    print("hil_client: all checks passed")
