"""The MCAP reader Foxglove's team publishes (PyPI `mcap`), not SDU's, on a recording
`sdu sil --record` wrote: the three documented channels with JSON messages and JSON-schema
schemas, one message per tick on each, every message carrying exactly its schema's
properties, the `sdu` metadata with the configuration and its SHA-256 (schema 2), a chunk at least every
second; and `sdu replay` of the same file
finds no difference.

  python mcap_check.py SDU_BINARY WORKDIR"""

import hashlib
import json
import os
import subprocess
import sys

from mcap.reader import make_reader

from common import Fail, run_main, check


def main(sdu, work):
    out = os.path.join(work, "sil")
    r = subprocess.run([sdu, "sil", "--scenario", "load-change", "--out", out, "--record"],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"sdu sil --record exited 0 ({r.stderr.strip()[-200:]})")
    path = os.path.join(out, "load-change", "run-0.mcap")
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        channels = {c.topic: c for c in summary.channels.values()}
        check(sorted(channels) == ["/sdu/command", "/sdu/inputs", "/sdu/outputs"],
              f"the documented channels: {sorted(channels)}")
        schemas = {}
        for topic, c in channels.items():
            s = summary.schemas[c.schema_id]
            check(c.message_encoding == "json" and s.encoding == "jsonschema",
                  f"{topic}: JSON messages, JSON-schema schema {s.name}")
            schemas[topic] = json.loads(s.data)
        counts = summary.statistics.channel_message_counts
        n = set(counts.values())
        check(len(n) == 1, f"one message per tick on each channel: {counts}")
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        sdu_meta = meta.get("sdu", {})
        check(sdu_meta.get("schema_version") == "2"
              and "[control" in sdu_meta.get("config", ""), "the sdu metadata with the configuration")
        digest = "sha256:" + hashlib.sha256(sdu_meta["config"].encode()).hexdigest()
        check(sdu_meta.get("config_sha256") == digest,
              f"config_sha256 is the configuration's SHA-256 ({digest[:19]}…)")
        start = int(sdu_meta.get("start_realtime_ns", "-1"))
        check(start == 0, "a SIL recording starts at 0 (start_realtime_ns)")
        check(summary.statistics.chunk_count >= 27,
              f"a chunk closed at least every second of the 27 s run: {summary.statistics.chunk_count} chunks")
        last = {}
        for _, channel, message in reader.iter_messages():
            d = json.loads(message.data)
            props = schemas[channel.topic]["properties"]
            if set(d) != set(props):
                raise Fail(f"{channel.topic}: keys {sorted(d)} are not the schema's {sorted(props)}")
            if "units" in d:
                unit_props = set(props["units"]["items"]["properties"])
                for u in d["units"]:
                    if set(u) != unit_props:
                        raise Fail(f"{channel.topic}: unit keys {sorted(u)}")
            t = last.get(channel.topic, -1)
            if d["tick"] != t + 1:
                raise Fail(f"{channel.topic}: tick {d['tick']} after {t}")
            last[channel.topic] = d["tick"]
        ticks = counts[next(iter(counts))]
        check(all(v == ticks - 1 for v in last.values()),
              f"ticks 0..{ticks - 1} in order on every channel")
    r = subprocess.run([sdu, "replay", path], capture_output=True, text=True)
    check(r.returncode == 0 and "every output as recorded" in r.stdout,
          f"sdu replay: {r.stdout.strip()}")


if __name__ == "__main__":
    run_main(main, sys.argv[1], sys.argv[2])
    print("mcap_check: all checks passed")
