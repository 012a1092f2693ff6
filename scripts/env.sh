# Sourced by the scripts: repository root, venv and the Python that runs elsync_symbolic.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv=${ELSYNC_VENV:-$root/.venv}
py="$venv/bin/python"
export PYTHONPATH="$root/symbolic${PYTHONPATH:+:$PYTHONPATH}"
