#!/usr/bin/env bash
# Creates the Python virtual environment of the independent peers (Modbus, MCAP, Parquet)
# and installs the pinned packages of requirements.txt from PyPI into it. Idempotent.
#
#   scripts/peers/setup.sh            # prints the environment's python
#
# Environment: SDU_PEERS_VENV (default: .venv-peers in the repository root), PYTHON
# (default: python3).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
venv=${SDU_PEERS_VENV:-$root/.venv-peers}
python=${PYTHON:-python3}
if [[ ! -x $venv/bin/python ]]; then
    "$python" -m venv "$venv" >&2
fi
if ! "$venv/bin/python" -c "import pymodbus, mcap, zstandard, pyarrow, sys; sys.exit(pymodbus.__version__ != \"3.16.1\" or pyarrow.__version__ != \"26.0.0\")" 2>/dev/null; then
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$here/requirements.txt" >&2
fi
echo "$venv/bin/python"
