"""A measurement, not a check (it runs against the wall clock; docs/io.md "A timing budget for
real PLCs"): the PLC of plc_faults.py (a Modbus TCP server written from the documented map,
echoing the heartbeat, a healthy unit at rest) with no fault but every answer DELAY_MS late,
as an S7-1200 whose communication runs in a 10 ms cycle answers; `sdu run` against it, on the
wall clock, for SECONDS each:

  1. the defaults: 100 Hz, an exchange every tick, the 4 ms timeout;
  2. 100 Hz with `--io-rate-hz 25` and `io.modbus.timeout_s = 0.015`.

Prints, per run, the exchanges, the failed ones, the read and write times (mean, p99, max from
`sdu run --stats`), how the run ended, and sdu run's exit status.

  python slow_plc.py SDU_BINARY [DELAY_MS] [SECONDS]"""

import asyncio
import json
import subprocess
import sys
import tempfile
import threading

from common import free_port, sdu_map
from plc_faults import Plc


class SlowPlc(Plc):
    """Every answer `delay_s` after its request."""

    def __init__(self, points, inputs, outputs, delay_s):
        super().__init__(points, inputs, outputs)
        self.schedule = []
        self.delay_s = delay_s


def serve(plc, port):
    async def main():
        server = await asyncio.start_server(plc.connection, "127.0.0.1", port)
        async with server:
            await server.serve_forever()

    threading.Thread(target=lambda: asyncio.run(main()), daemon=True).start()


def run(sdu, port, seconds, extra):
    with tempfile.TemporaryDirectory() as d:
        stats = f"{d}/stats.json"
        r = subprocess.run([sdu, "run", "--io", f"modbus://127.0.0.1:{port}", "--duration",
                            str(seconds), "--stats", stats, *extra],
                           capture_output=True, text=True)
        doc = json.load(open(stats)) if r.returncode in (0, 1) else {}
    last = r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr.strip()[-300:]
    return r.returncode, doc, last


def main(sdu, delay_ms=8.0, seconds=20.0):
    points, inputs, outputs = sdu_map(sdu)
    port = free_port()
    serve(SlowPlc(points, inputs, outputs, delay_ms / 1000.0), port)
    for name, extra in (("100 Hz, every tick, timeout 4 ms", []),
                        ("100 Hz, --io-rate-hz 25, timeout 15 ms",
                         ["--io-rate-hz", "25", "--set", "io.modbus.timeout_s=0.015"])):
        rc, doc, last = run(sdu, port, seconds, extra)
        link = doc.get("link", {})
        print(f"== {name} (answers {delay_ms} ms late, {seconds} s)")
        print(f"   exit {rc}; exchanges {link.get('exchanges')}, failed {link.get('failures')} "
              f"(reads {link.get('read_failures')}, writes {link.get('write_failures')})")
        print(f"   controller ticks {doc.get('ticks')}, overruns {doc.get('overruns')}, "
              f"deadlines skipped {doc.get('skipped')}")
        for what in ("read", "write"):
            h = doc.get(f"exchange_{what}", doc.get(what, {}))
            print(f"   {what} [ms]: mean {h.get('mean_us', 0) / 1e3:.2f}, p99 {h.get('p99_us', 0) / 1e3:.2f}, "
                  f"max {h.get('max_us', 0) / 1e3:.2f} ({h.get('count')} exchanges)")
        print(f"   {last[:300]}")


if __name__ == "__main__":
    args = sys.argv[1:]
    main(args[0], *(float(a) for a in args[1:3]))
