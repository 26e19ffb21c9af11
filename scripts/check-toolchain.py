#!/usr/bin/env python3
"""The toolchain pin and the MSRV, checked as far as an offline machine can.

What is pinned (Cargo.toml):
- `rust-version` in [workspace.package]: the minimum supported Rust (MSRV) the crates declare.
- `tested-toolchain` in [workspace.metadata.sdu]: the one rustc that builds and tests the
  workspace in CI. There is no rust-toolchain.toml: the machines here cannot download a
  toolchain, and a file naming "1.95.0" makes rustup look for a toolchain of that name and try
  to download it where the installed one is called "stable".

What this checks (exit 0 all hold, 1 one fails):
1. the rustc in use is the tested toolchain (a different one fails: run the suite on it, then
   change `tested-toolchain`);
2. the tested toolchain is not older than the MSRV;
3. every package in the resolved dependency graph (host and the bare-metal target) declares a
   `rust-version` no newer than the MSRV, or none.

What nobody here can check: that the workspace builds with rustc 1.89 itself (that toolchain
cannot be had offline). Clippy's `incompatible_msrv` lint (on in CI, `-D warnings`) reads
`rust-version` and rejects standard-library items stabilised after it; language features are
not covered by it.
"""

import json
import re
import subprocess
import sys

BARE_METAL = "thumbv7em-none-eabihf"


def version(text):
    """Version text to a tuple: 1.89 -> (1, 89, 0), 1.95.0 -> (1, 95, 0)."""
    parts = [int(x) for x in re.findall(r"\d+", text)[:3]]
    return tuple(parts + [0] * (3 - len(parts)))


def metadata(*args):
    out = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", *args],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(out)


def main():
    failed = False
    ws = metadata("--no-deps")
    members = {p["id"] for p in ws["packages"]}
    msrvs = {p["rust_version"] for p in ws["packages"]}
    if len(msrvs) != 1 or None in msrvs:
        print(f"check-toolchain: the members do not share one rust-version: {sorted(map(str, msrvs))}")
        return 1
    msrv = msrvs.pop()
    tested = ((ws.get("metadata") or {}).get("sdu") or {}).get("tested-toolchain")
    if not tested:
        print("check-toolchain: [workspace.metadata.sdu] tested-toolchain is missing from Cargo.toml")
        return 1

    rustc = subprocess.run(["rustc", "-V"], check=True, capture_output=True, text=True).stdout.strip()
    verbose = subprocess.run(["rustc", "-vV"], check=True, capture_output=True, text=True).stdout
    host = re.search(r"^host: (\S+)", verbose, re.M).group(1)
    print(f"check-toolchain: {rustc}; tested toolchain {tested}; MSRV (rust-version) {msrv}")
    if version(rustc.split()[1]) != version(tested):
        print(
            f"check-toolchain: FAIL: rustc is {rustc.split()[1]}, the tested toolchain is {tested}: "
            "run the whole CI on this one, then set tested-toolchain in Cargo.toml"
        )
        failed = True
    if version(tested) < version(msrv):
        print(f"check-toolchain: FAIL: the tested toolchain {tested} is older than the MSRV {msrv}")
        failed = True

    newer = set()
    count = set()
    for platform in (host, BARE_METAL):
        full = metadata("--filter-platform", platform)
        resolved = {n["id"] for n in full["resolve"]["nodes"]}
        for p in full["packages"]:
            if p["id"] not in resolved or p["id"] in members:
                continue
            count.add((p["name"], p["version"]))
            rv = p.get("rust_version")
            if rv and version(rv) > version(msrv):
                newer.add(f"{p['name']} {p['version']} (rust-version {rv})")
    if newer:
        print(f"check-toolchain: FAIL: dependencies that declare a rust-version newer than the MSRV {msrv}:")
        for line in sorted(newer):
            print(f"  {line}")
        failed = True
    else:
        print(
            f"check-toolchain: {len(count)} dependencies ({host} and {BARE_METAL}) declare a rust-version "
            f"no newer than {msrv}, or none"
        )
    print(
        f"check-toolchain: not checked here: a build with rustc {msrv} itself (no such toolchain can be "
        "fetched offline); clippy's incompatible_msrv covers standard-library items only"
    )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
