#!/usr/bin/env bash
# Refresh requirements.lock: the newest releases that satisfy pyproject.toml,
# every extra, with the hashes of every file of each release.
#
#     tools/lock.sh            # then run the tests and commit requirements.lock
#
# "fewest" keeps one version of each package for every Python the project
# supports, so the lock that the tests pass with is the one every user gets.
# Needs uv (pip install uv) and PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
UV=${UV:-$(command -v uv || echo .venv/bin/uv)}
[ -x "$UV" ] || command -v "$UV" >/dev/null || { echo "tools/lock.sh needs uv: pip install uv" >&2; exit 1; }
"$UV" pip compile pyproject.toml --all-extras --generate-hashes --universal \
  --fork-strategy fewest --python-version 3.11 \
  --custom-compile-command "tools/lock.sh" -o requirements.lock "$@"
