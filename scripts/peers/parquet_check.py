"""Apache Arrow's own Parquet reader (PyPI `pyarrow`), not SDU's, on `sdu sweep --out
FILE.parquet`: the same sweep written once as CSV and once as Parquet must be the same
table, cell by cell (numbers exactly equal, bit for bit; the CSV's empty cell is NaN or
±inf), with the same column names in the same order and the documented column types, and
the file's key-value metadata must carry the facts of the CSV's `# sdu-sweep` first line.
Done for a whole sweep, for one shard of it, and for `sdu sweep merge` of three CSV shards
into Parquet (against the unsharded CSV, and the same bytes as the unsharded Parquet file).

  python parquet_check.py SDU_BINARY WORKDIR"""

import csv
import math
import os
import re
import subprocess
import sys

import pyarrow as pa
import pyarrow.parquet as pq

from common import Fail, run_main, check

# Two concepts: the oleo strut's pressure metrics are empty CSV cells (NaN) for the coil-over.
GRID = ["--concept", "coilover,oleo", "--form", "thesis", "--frame", "1dof",
        "--param", "strut.coilover.stiffness_n_per_m=20000..60000:3",
        "--param", "strut.coilover.damping_n_s_per_m=500,1500,3000",
        "--no-progress"]

CATEGORIES = ["concept", "form", "frame", "road"]
PARAMS = ["strut.coilover.stiffness_n_per_m", "strut.coilover.damping_n_s_per_m"]


def sweep(sdu, out, extra):
    r = subprocess.run([sdu, "sweep", *GRID, *extra, "--out", out],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"sdu sweep {' '.join(extra)} --out {os.path.basename(out)} exited 0"
          f" ({r.stderr.strip()[-300:]})")


def read_csv(path):
    with open(path, newline="") as f:
        first = f.readline().rstrip("\n")
        rows = list(csv.reader(f))
    return first, rows[0], rows[1:]


def compare(csv_path, pq_path, runs):
    first, header, rows = read_csv(csv_path)
    check(first.startswith("# sdu-sweep format=1 "), f"the CSV's first line: {first}")
    table = pq.read_table(pq_path)
    schema = table.schema
    check(schema.names == header, f"the CSV's {len(header)} columns in its order")
    n_metrics = len(header) - 2 - len(CATEGORIES) - len(PARAMS)
    check(header[:1 + len(CATEGORIES) + len(PARAMS) + 1]
          == ["run", *CATEGORIES, *PARAMS, "status"] and n_metrics > 10,
          f"run, categories, parameters, status, then {n_metrics} metrics")
    want = ([pa.uint64()] + [pa.string()] * len(CATEGORIES) + [pa.float64()] * len(PARAMS)
            + [pa.string()] + [pa.float64()] * n_metrics)
    types = [f.type for f in schema]
    check(types == want, "types: run uint64, categories and status string, numbers float64")
    check(all(not f.nullable for f in schema) and all(c.null_count == 0 for c in table.columns),
          "no nullable column, no null")
    check(table.num_rows == len(rows) == len(runs), f"{len(runs)} rows in both")
    columns = [table.column(i).to_pylist() for i in range(table.num_columns)]
    cells = empty = 0
    for i, row in enumerate(rows):
        if len(row) != len(header):
            raise Fail(f"CSV row {i}: {len(row)} cells")
        for j, (name, text) in enumerate(zip(header, row)):
            v = columns[j][i]
            t = types[j]
            if t == pa.uint64():
                ok = isinstance(v, int) and str(v) == text
            elif t == pa.string():
                ok = v == text
            elif text == "":
                ok = isinstance(v, float) and not math.isfinite(v)
                empty += 1
            else:
                w = float(text)
                ok = isinstance(v, float) and v.hex() == w.hex()
            if not ok:
                raise Fail(f"row {i} column {name}: Parquet {v!r}, CSV {text!r}")
            cells += 1
        if int(row[0]) != runs[i]:
            raise Fail(f"row {i}: run {row[0]}, expected {runs[i]}")
    check(True, f"{cells} cells equal (numbers to the bit; {empty} empty CSV cells non-finite)")

    meta = {k.decode(): v.decode() for k, v in (pq.ParquetFile(pq_path).metadata.metadata or {}).items()}
    m = re.fullmatch(r"# sdu-sweep format=(\d+) sweep=([0-9a-f]{16}) config=([0-9a-f]{16}) "
                     r"shard=(\d+/\d+) runs=(\d+\.\.\d+) total=(\d+) state=(complete)", first)
    check(m is not None, "the CSV's first line parses")
    fmt, sweep_id, config, shard, runs_text, total, state = m.groups()
    expected = {
        "sdu-sweep.header": first,
        "sdu-sweep.format": fmt,
        "sdu-sweep.sweep": sweep_id,
        "sdu-sweep.shard": shard,
        "sdu-sweep.runs": runs_text,
        "sdu-sweep.total": total,
        "sdu-sweep.state": state,
        "sdu-sweep.done": runs_text,
        "sdu-sweep.config": config,
    }
    for k, v in expected.items():
        if meta.get(k) != v:
            raise Fail(f"metadata {k}: {meta.get(k)!r}, expected {v!r}")
    check(True, f"metadata: {', '.join(f'{k}={v}' for k, v in expected.items() if k != 'sdu-sweep.header')}")
    check(re.fullmatch(r"[0-9a-f]{16}", meta.get("sdu-sweep.config", "")) is not None,
          f"metadata sdu-sweep.config: {meta.get('sdu-sweep.config')}")
    return meta


def main(sdu, work):
    whole = compare_pair(sdu, work, "whole", [], list(range(18)))
    part = compare_pair(sdu, work, "shard", ["--shard", "2/3"], list(range(6, 12)))
    check(whole["sdu-sweep.sweep"] == part["sdu-sweep.sweep"]
          and whole["sdu-sweep.config"] == part["sdu-sweep.config"],
          "a shard carries its sweep's id and configuration hash")
    print("- merge of 3 CSV shards --out merged.parquet")
    shards = []
    for i in (3, 1, 2):
        s = os.path.join(work, f"part{i}.csv")
        sweep(sdu, s, ["--shard", f"{i}/3"])
        shards.append(s)
    merged = os.path.join(work, "merged.parquet")
    r = subprocess.run([sdu, "sweep", "merge", *shards, "--out", merged],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"sdu sweep merge … --out merged.parquet exited 0 ({r.stderr.strip()[-300:]})")
    meta = compare(os.path.join(work, "whole.csv"), merged, list(range(18)))
    check(meta == whole, "the merged file's metadata is the unsharded sweep's")
    with open(merged, "rb") as f, open(os.path.join(work, "whole.parquet"), "rb") as g:
        check(f.read() == g.read(), "the merged Parquet file is the unsharded one, byte for byte")


def compare_pair(sdu, work, stem, extra, runs):
    print(f"- {stem} {' '.join(extra)}")
    c = os.path.join(work, f"{stem}.csv")
    p = os.path.join(work, f"{stem}.parquet")
    sweep(sdu, c, extra)
    sweep(sdu, p, extra)
    with open(p, "rb") as f:
        data = f.read()
    check(data[:4] == b"PAR1" and data[-4:] == b"PAR1", "the PAR1 magic at both ends")
    return compare(c, p, runs)


if __name__ == "__main__":
    run_main(main, sys.argv[1], sys.argv[2])
    print("parquet_check: all checks passed")
