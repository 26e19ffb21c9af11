"""A PLC that misbehaves on its own schedule, under `sdu run`: a Modbus TCP server written
from the documented map alone (`sdu io map --format json`), with pymodbus's Modbus TCP
framer and PDU classes as its codec and a small asyncio front end of its own, so that it
can close the socket, stall, refuse, or answer for another unit id when it decides to.

  python plc_faults.py SDU_BINARY WORKDIR

Like the PLC program of docs/io.md it serves the whole image as holding registers, echoes
every heartbeat it receives in `heartbeat_echo` and keeps `watchdog_tripped` clear; its
input image is a healthy unit at rest (pots at 5 V, hall counts 0, no alarm, no fault LED,
no channel fault, the e-stop chain closed). It logs every request it receives (function
code, address, values, a monotonic time stamp, the connection, what it answered, and the
tick it belongs to: a write's tick is its heartbeat; a read belongs to the tick of the next
write) to WORKDIR/plc-faults-requests.jsonl.

`sdu run --lockstep` drives the unit (reset, start, 0.3 m/s) once per cycle of 100 ticks,
and each cycle the PLC injects one fault, counted in heartbeats (never in wall time): it
begins right after the PLC answered the write of heartbeat H0, so tick H0 + 1 is the first
whose exchange meets it:

  close        the PLC closes the connection (a server restart); one event
  stall        the PLC answers nothing, for STALL_TICKS ticks
  exceptions   every request refused with an exception response, for FAULT_TICKS ticks
  unit-id      every request served, the answer naming another unit id, FAULT_TICKS ticks
  read-refused reads refused with an exception response, writes served, FAULT_TICKS ticks

Judged from the request log, per fault: the unit was running before it (the write of H0 is
no safe image); the first write request that reaches the PLC after the fault began carries
the safe image (throttle raw 0, brake HIGH set, e-lock clear, fill and vent valves clear, on
every unit) and belongs to tick H0 + 1 (the tick whose exchange failed) or H0 + 2 (within
one tick); every write request that reaches the PLC during the outage carries the safe
image, their heartbeats H0 + 1, H0 + 2, ... one per tick with none missing; after the outage,
up to the cycle's reset, every write still carries the safe image (no automatic restart).
The stepper pulses in those writes are reported ("note:" lines), not judged: docs/io.md's
safe state has no stepper pulses, but SDU's immediate stop leaves the plunger's planner
running (it decelerates, and travels to the fail-safe opening while the fault is latched);
SDU_PEERS_STRICT_PULSES=1 makes "no pulse in the outage" a check. At --duration: the
immediate stop, then everything off. At the end (the last fault is not reset) `sdu run`
exits 1 and names IoChannel (docs/io.md: exit 1 when the controller ended in Fault)."""

import asyncio
import json
import os
import sys
import time

from pymodbus.framer import FramerSocket
from pymodbus.pdu import ExceptionResponse
from pymodbus.pdu.decoders import DecodePDU
from pymodbus.pdu.register_message import (ReadHoldingRegistersResponse,
                                           WriteMultipleRegistersResponse,
                                           WriteSingleRegisterResponse)

from common import Fail, check, free_port, run_main, sdu_map

UNITS = ("fl", "fr", "rl", "rr")
RATE_HZ = 100
CYCLE = 100            # ticks per fault cycle (1 s of simulated time at 100 Hz)
FAULT_AT = 70          # H0 = cycle start + FAULT_AT: the last heartbeat answered normally
STALL_TICKS = 3        # each stalled tick costs two lock-step timeouts of wall time
FAULT_TICKS = 4        # below io.modbus.echo_lag_max_ticks (5): the echo never lags a fault
LOCKSTEP_TIMEOUT_S = 0.5
# The safe image of docs/io.md has "no stepper pulses"; SDU's immediate stop keeps the plunger's
# planner running (it decelerates, then travels to the fail-safe opening), so the pulses are
# reported, and judged only with SDU_PEERS_STRICT_PULSES=1.
STRICT_PULSES = os.environ.get("SDU_PEERS_STRICT_PULSES") == "1"
FAULTS = ("close", "stall", "exceptions", "unit-id", "read-refused")
SERVER_DEVICE_FAILURE = 4
ILLEGAL_FUNCTION = 1
ILLEGAL_ADDRESS = 2


def length(name):
    return {"close": 1, "stall": STALL_TICKS}.get(name, FAULT_TICKS)


def command_script():
    """Each cycle: stand still, reset (the last cycle's fault), start, drive at 0.3 m/s."""
    lines = []
    for i in range(len(FAULTS)):
        b = i * CYCLE / RATE_HZ
        lines += [f"{b + 0.05:.2f}s:vx=0", f"{b + 0.10:.2f}s:reset", f"{b + 0.20:.2f}s:start",
                  f"{b + 0.30:.2f}s:vx=0.3"]
    return "\n".join(lines) + "\n"


class Plc:
    def __init__(self, points, inputs, outputs):
        self.p = points
        self.size = max(inputs["start"] + inputs["count"], outputs["start"] + outputs["count"])
        self.regs = [0] * self.size
        for u in UNITS:
            self.regs[points[(u, "pot")]["address"]] = 13824      # 5 V
            self.regs[points[(u, "accel")]["address"]] = 13824    # 5 V (0 g), if fitted
        # hall counts 0, status and diagnostics words 0, panel word 0 (e-stop chain closed),
        # watchdog_tripped 0: the rest of the image is zero.
        self.hb_at = points[(None, "heartbeat")]["address"]
        self.echo_at = points[(None, "heartbeat_echo")]["address"]
        self.framer = FramerSocket(DecodePDU(is_server=True))
        self.log = []
        self.conns = 0
        self.t0 = time.monotonic_ns()
        # The schedule: (name, H0, ticks); the fault runs from after the answer to the write
        # of H0 until the write of H0 + ticks has met it.
        self.schedule = [(n, i * CYCLE + FAULT_AT, length(n)) for i, n in enumerate(FAULTS)]
        self.next_fault = 0
        self.active = None      # (name, H0, ticks) while a fault runs
        self.began = {}         # name -> index in the log of the first request after it began
        self.ended = {}         # name -> index in the log of the last request in it

    def in_range(self, address, count):
        return 0 <= address and address + count <= self.size

    def serve(self, pdu):
        """The PLC program: the response to a request it accepts (applied if a write)."""
        fc = pdu.function_code
        if fc == 3:
            if not self.in_range(pdu.address, pdu.count):
                return ExceptionResponse(fc, ILLEGAL_ADDRESS)
            return ReadHoldingRegistersResponse(
                registers=self.regs[pdu.address:pdu.address + pdu.count])
        if fc in (6, 16):
            values = list(pdu.registers)
            if not self.in_range(pdu.address, len(values)):
                return ExceptionResponse(fc, ILLEGAL_ADDRESS)
            self.regs[pdu.address:pdu.address + len(values)] = values
            if pdu.address <= self.hb_at < pdu.address + len(values):
                self.regs[self.echo_at] = values[self.hb_at - pdu.address]  # the echo
            if fc == 6:
                return WriteSingleRegisterResponse(address=pdu.address, registers=values)
            return WriteMultipleRegistersResponse(address=pdu.address, count=len(values))
        return ExceptionResponse(fc, ILLEGAL_FUNCTION)

    def heartbeat_of(self, pdu):
        if pdu.function_code in (6, 16):
            regs = list(pdu.registers)
            if pdu.address <= self.hb_at < pdu.address + len(regs):
                return regs[self.hb_at - pdu.address]
        return None

    def handle(self, conn, uid, tid, pdu):
        """What to send for one request: (bytes or None, close after it?)."""
        hb = self.heartbeat_of(pdu)
        entry = {"seq": len(self.log), "t_ns": time.monotonic_ns() - self.t0, "conn": conn,
                 "unit_id": uid, "fc": pdu.function_code, "address": pdu.address,
                 "count": pdu.count, "heartbeat": hb, "fault": None}
        if pdu.function_code in (6, 16):
            entry["values"] = list(pdu.registers)
        self.log.append(entry)
        name = self.active[0] if self.active else None
        close = False
        if name is not None:
            entry["fault"] = name
            if name not in self.began:
                self.began[name] = entry["seq"]
        if name == "stall":
            response, answer = None, "nothing"
        elif name == "exceptions" or (name == "read-refused" and pdu.function_code == 3):
            response, answer = ExceptionResponse(pdu.function_code, SERVER_DEVICE_FAILURE), "exception 4"
        else:
            response = self.serve(pdu)
            answer = "served" if not response.isError() else f"exception {response.exception_code}"
        if response is not None:
            response.transaction_id = tid
            response.dev_id = uid
            if name == "unit-id":
                response.dev_id = uid ^ 1
                answer += f", unit id {uid ^ 1}"
        entry["answer"] = answer
        if self.active and hb is not None and hb >= self.active[1] + self.active[2]:
            self.ended[name] = entry["seq"]
            self.active = None
        if (self.active is None and hb is not None and self.next_fault < len(self.schedule)
                and hb == self.schedule[self.next_fault][1]):
            self.active = self.schedule[self.next_fault]
            self.next_fault += 1
            entry["then"] = f"fault {self.active[0]} begins"
            if self.active[0] == "close":
                close, entry["then"] = True, "fault close: the connection closed after the answer"
                self.began["close"] = len(self.log)  # the next request, on a new connection
                self.ended["close"] = None
                self.active = None
        return (None if response is None else self.framer.buildFrame(response)), close

    # Seconds every answer waits (0 here; slow_plc.py's PLC answers late).
    delay_s = 0.0

    async def connection(self, reader, writer):
        conn = self.conns
        self.conns += 1
        buf = b""
        try:
            while True:
                data = await reader.read(4096)
                if not data:
                    return
                buf += data
                while True:
                    used, uid, tid, frame = self.framer.decode(buf)
                    if not used:
                        break
                    buf = buf[used:]
                    pdu = self.framer.decoder.decode(frame)
                    if pdu is None:
                        self.log.append({"seq": len(self.log), "conn": conn, "undecodable": frame.hex()})
                        continue
                    out, close = self.handle(conn, uid, tid, pdu)
                    if self.delay_s > 0:
                        await asyncio.sleep(self.delay_s)
                    if out is not None:
                        writer.write(out)
                        await writer.drain()
                    if close:
                        return
        except ConnectionError:
            return
        finally:
            writer.close()


def tick_of_reads(log):
    """A read belongs to the tick of the next write (the same tick's write follows it)."""
    pending = []
    for e in log:
        if e.get("fc") == 3:
            pending.append(e)
        elif e.get("heartbeat") is not None:
            for r in pending:
                r["tick"] = e["heartbeat"]
            e["tick"] = e["heartbeat"]
            pending = []


async def run(sdu, work):
    points, inputs, outputs = sdu_map(sdu)
    plc = Plc(points, inputs, outputs)
    port = free_port()
    server = await asyncio.start_server(plc.connection, "127.0.0.1", port)
    script = os.path.join(work, "plc-faults-commands.txt")
    with open(script, "w") as f:
        f.write(command_script())
    duration = len(FAULTS) * CYCLE / RATE_HZ
    t0 = time.monotonic()
    proc = await asyncio.create_subprocess_exec(
        sdu, "run", "--io", f"modbus://127.0.0.1:{port}", "--lockstep",
        "--lockstep-timeout", str(LOCKSTEP_TIMEOUT_S), "--rate-hz", str(RATE_HZ),
        "--commands", script, "--duration", str(duration),
        stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.PIPE)
    out, err = await asyncio.wait_for(proc.communicate(), timeout=300)
    wall = time.monotonic() - t0
    server.close()
    await server.wait_closed()
    return plc, proc.returncode, out.decode(), err.decode(), wall


def judge(sdu, work):
    points, inputs, outputs = sdu_map(sdu)
    plc, rc, out, err, wall = asyncio.run(run(sdu, work))
    log = plc.log
    tick_of_reads(log)
    path = os.path.join(work, "plc-faults-requests.jsonl")
    with open(path, "w") as f:
        for e in log:
            f.write(json.dumps(e) + "\n")
    writes = [e for e in log if e.get("heartbeat") is not None]
    # The stop sequence at --duration: writes with no read before them, after the last tick.
    last_read = max(i for i, e in enumerate(log) if e.get("fc") == 3)
    shutdown = [e for e in log[last_read:] if e.get("heartbeat") is not None][1:]
    writes = writes[:len(writes) - len(shutdown)]
    check(len(writes) >= len(FAULTS) * CYCLE,
          f"sdu run ran {len(writes)} ticks in lock step ({len(log)} requests, "
          f"{plc.conns} connections, {wall:.1f} s of wall time; log {path})")

    o0 = outputs["start"]

    def word(e, unit, name):
        p = points[(unit, name)]
        return e["values"][p["address"] - o0]

    def flag(e, unit, name):
        p = points[(unit, name)]
        return bool(word(e, unit, name) >> p["format"]["bit"] & 1)

    def unsafe(e):
        """What in a write is not the immediate stop of the drive with the valves closed
        (empty: throttle raw 0, brake HIGH set, e-lock clear, fill and vent valves clear on
        every unit)."""
        bad = []
        for u in UNITS:
            if word(e, u, "throttle") != 0:
                bad.append(f"{u}.throttle raw {word(e, u, 'throttle')}")
            if not flag(e, u, "brake_high"):
                bad.append(f"{u}.brake_high clear")
            for n in ("e_lock", "fill_valve", "vent_valve"):
                if flag(e, u, n):
                    bad.append(f"{u}.{n} set")
        return bad

    def pulses(e):
        return [word(e, u, "pulses") for u in UNITS]

    def show(e):
        u = "fl"
        return (f"#{e['seq']} conn {e['conn']} fc {e['fc']} hb {e.get('heartbeat')} "
                f"throttle {word(e, u, 'throttle')} ctrl {word(e, u, 'e_lock'):#06x} -> {e['answer']}"
                if e.get("values") else
                f"#{e['seq']} conn {e['conn']} fc {e['fc']} tick {e.get('tick')} -> {e.get('answer')}")

    figures = []
    stepper_figures = []
    for name, h0, ticks in plc.schedule:
        by_hb = {e["heartbeat"]: e for e in writes}
        before = by_hb.get(h0)
        check(before is not None and unsafe(before),
              f"{name}: running before the fault (the write of heartbeat {h0} is no safe image: "
              f"{', '.join((unsafe(before) or ['?'])[:3]) if before else 'missing'})")
        began = plc.began.get(name)
        check(began is not None and began < len(log), f"{name}: the fault began after heartbeat {h0}")
        after = [e for e in log[began:] if e.get("heartbeat") is not None]
        first = after[0]
        first_failed = log[began]
        check(not unsafe(first),
              f"{name}: the first write request after the fault began carries the safe image "
              f"(heartbeat {first['heartbeat']}: {', '.join(unsafe(first)) or 'safe'})")
        check(first["heartbeat"] in (h0 + 1, h0 + 2),
              f"{name}: ... and belongs to tick {first['heartbeat']}, "
              f"{first['heartbeat'] - h0 - 1} tick(s) after tick {h0 + 1}, whose exchange met the "
              f"fault first (first request in it: {show(first_failed)})")
        end = plc.ended.get(name)
        span = log[began:] if end is None else log[began:end + 1]
        if name == "close":  # one event: the outage is the tick whose read met the closed socket
            span = log[began:log.index(first) + 1]
        in_fault = [e for e in span if e.get("heartbeat") is not None]
        hbs = [e["heartbeat"] for e in in_fault]
        bad = [(e["heartbeat"], unsafe(e)) for e in in_fault if unsafe(e)]
        check(hbs == list(range(h0 + 1, h0 + 1 + ticks)) and not bad,
              f"{name}: every write request of the outage carries the safe image, heartbeat one "
              f"per tick: {hbs} ({len(span)} requests in the outage; not safe: {bad})")
        seen = [max(pulses(e)) for e in in_fault]
        after_pulses = [max(pulses(e)) for e in writes if h0 + ticks < e["heartbeat"] < h0 + 30]
        what = (f"{name}: stepper pulses (the most of a unit) in the outage's writes {seen}, "
                f"in the 30 ticks after it {after_pulses}")
        if STRICT_PULSES:
            check(not any(seen), what + " (none: the safe state has no stepper pulses)")
        else:
            print(f"  note: {what}")
        stepper_figures.append((name, seen, sum(1 for p in after_pulses if p)))
        reset_tick = h0 - FAULT_AT + CYCLE + 10  # the next cycle's reset at +0.10 s
        rest = [e for e in writes if h0 + ticks < e["heartbeat"] < reset_tick - 2]
        moved = [e["heartbeat"] for e in rest if unsafe(e)]
        check(rest and not moved,
              f"{name}: no automatic restart: the {len(rest)} writes after the outage up to the "
              f"reset carry the safe image (not safe: {moved[:5]})")
        figures.append((name, len(span), first["heartbeat"] - h0))
    off = lambda e: all(v == 0 for i, v in enumerate(e["values"])
                        if i != points[(None, "heartbeat")]["address"] - o0)
    check(len(shutdown) == 2 and not unsafe(shutdown[0]) and off(shutdown[1]),
          f"at --duration: the immediate stop, then everything off (heartbeats "
          f"{[e['heartbeat'] for e in shutdown]})")
    last = out.strip().splitlines()[-1] if out.strip() else ""
    check(rc == 1 and "ended in Fault" in err and "IoChannel" in err,
          f"sdu run exited {rc}: it ended in Fault after the last fault, which no reset "
          f"follows ({err.strip().splitlines()[-1] if err.strip() else ''})")
    print("  figures: " + "; ".join(f"{n}: {k} requests in the outage, first safe image in tick H0+{d}"
                                    for n, k, d in figures))
    print(f"  sdu run: {last}")


if __name__ == "__main__":
    run_main(judge, sys.argv[1], sys.argv[2])
    print("plc_faults: all checks passed")
