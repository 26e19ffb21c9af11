"""Shared by the peer checks: the register map as `sdu io map --format json` prints it,
and the S7 analogue conversion it documents. Nothing here comes from SDU's code: the
peers read the documented map and implement the encoding themselves."""

import json
import socket
import subprocess


def sdu_map(sdu):
    """The effective register map: {(unit, name): point}, and the two image spans."""
    out = subprocess.run([sdu, "io", "map", "--format", "json"], check=True,
                         capture_output=True, text=True).stdout
    doc = json.loads(out)
    points = {(p["unit"], p["name"]): p for p in doc["points"]}
    return points, doc["inputs"], doc["outputs"]


def raw_to_v(point, raw):
    """An S7 analogue raw value (INT) in volts, None when it is no measurement."""
    f = point["format"]
    signed = raw - 65536 if raw >= 32768 else raw
    if signed < 0 or signed > 32511:
        return None
    return signed * f["full_scale_v"] / f["raw_full_scale"]


def bit(word, point):
    return bool(word >> point["format"]["bit"] & 1)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Fail(Exception):
    pass


def check(ok, what):
    if not ok:
        raise Fail(what)
    print(f"  ok: {what}")


def run_main(main, *args):
    """Run a check's `main`: a failed check prints FAIL and exits 1."""
    import sys
    try:
        main(*args)
    except Fail as e:
        print(f"FAIL: {e}")
        sys.exit(1)
