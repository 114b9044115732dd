#!/usr/bin/env bash
# Drift check: install the newest releases of every dependency (ignoring
# requirements.lock) into a scratch venv and run the test suite with them, so
# that a release that breaks us is seen before the lock is refreshed.
#
#     tools/check_drift.sh [PYTEST ARGS...]      # e.g. -x -q tests/ssao
#
# Prints the packages whose newest release differs from the lock, then
# pytest's result; the exit status is pytest's. DRIFT_VENV picks the scratch
# venv (default: a fresh one under $TMPDIR, removed afterwards).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${DRIFT_VENV:-$(mktemp -d "${TMPDIR:-/tmp}/ogre-compositor-drift.XXXXXX")}
[ -n "${DRIFT_VENV:-}" ] || trap 'rm -rf "$venv"' EXIT
python3 -m venv "$venv"
"$venv/bin/pip" install -q --upgrade --upgrade-strategy eager -e '.[all]'

echo "newest releases that differ from requirements.lock:"
"$venv/bin/python" - <<'PY'
import re
from importlib import metadata

def norm(name):
    return re.sub(r"[-_.]+", "-", name).lower()

locked = dict(re.findall(r"^([A-Za-z0-9_.-]+)==([^ ;\\]+)", open("requirements.lock").read(), re.M))
locked = {norm(k): v for k, v in locked.items()}
installed = {norm(d.metadata["Name"]): d.version for d in metadata.distributions()}
drift = [(n, locked[n], v) for n, v in sorted(installed.items())
         if n in locked and locked[n] != v]
# a dependency the newest releases pull in that the lock does not have
new = [(n, v) for n, v in sorted(installed.items())
       if n not in locked and n not in ("pip", "setuptools", "ogre-compositor")]
for name, old, version in drift:
    print(f"  {name}: {old} -> {version}")
for name, version in new:
    print(f"  {name}: not in the lock -> {version}")
print(f"  ({len(drift)} of {len(locked)} locked packages changed, {len(new)} new)")
PY
"$venv/bin/python" -m pytest -p no:cacheprovider "$@"
