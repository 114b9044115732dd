#!/usr/bin/env bash
# A core-only install, as a user without extras gets it: the core packages of
# requirements.lock (no embreex, matplotlib, glfw, ...) and the wheel of this
# tree in a scratch venv; then `compositor --help`, `check` and `render`, a
# command of a missing extra (one line), and with the pytest extra added, a
# golden-image test (README's example) run twice: written, then passed.
#
#     tools/check_core_install.sh          # exit status 0 when all of that holds
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=$(mktemp -d "${TMPDIR:-/tmp}/ogre-compositor-core.XXXXXX")
trap 'rm -rf "$work"' EXIT

# The lock's entries (with their hashes) for the named packages only.
pick() {
  python3 - "$root/requirements.lock" "$@" <<'PY'
import re, sys
LOCK = sys.argv[1]
want = {w.lower() for w in sys.argv[2:]}
text = open(LOCK).read()
for block in re.split(r"\n(?=[A-Za-z0-9])", text):
    m = re.match(r"([A-Za-z0-9_.-]+)==", block)
    if m and re.sub(r"[-_.]+", "-", m.group(1)).lower() in want:
        print("\n".join(l for l in block.splitlines() if not l.strip().startswith("#")))
PY
}

python3 -m venv "$work/venv"
py="$work/venv/bin/python"
pick lark numpy moderngl glcontext trimesh pillow scipy > "$work/core.txt"
"$py" -m pip install -q --no-deps -r "$work/core.txt"
# The wheel, built offline with this tree's build backend (hatchling, from the lock).
build=${BUILD_PYTHON:-.venv/bin/python}
"$build" -m pip wheel -q --no-deps --no-build-isolation -w "$work/wheel" .
"$py" -m pip install -q --no-deps "$work"/wheel/*.whl
"$py" -m pip list --format=freeze | sed 's/^/  installed: /'
du -sh "$work/venv" | sed 's/^/  venv size: /'

cd "$work"
export COMPOSITOR_CACHE_DIR="$work/cache"
bin="$work/venv/bin/compositor"
"$bin" --help > /dev/null
"$bin" --version
"$bin" check --quiet
"$bin" render --technique HemisphereMC --filter CrossBilateralFilter --size 80x60 -o core.png -q
test -s core.png
if "$bin" evaluate -o report 2> missing.txt; then echo "evaluate ran without the eval extra" >&2; exit 1; fi
cat missing.txt
grep -qx "compositor evaluate needs the 'eval' extra: pip install 'ogre-compositor\[eval\]'" missing.txt

pick pytest pytest-regressions pytest-datadir pyyaml iniconfig packaging pluggy pygments \
  > "$work/pytest.txt"
"$py" -m pip install -q --no-deps -r "$work/pytest.txt"
python3 - "$root/README.md" > test_golden.py <<'PY'
import re, sys
blocks = re.findall(r"```python\n(.*?)\n```", open(sys.argv[1]).read(), re.S)
print(next(b for b in blocks if "golden_image" in b))
PY
if "$py" -m pytest -q -p no:cacheprovider test_golden.py > first.txt; then
  echo "the first golden run should fail (it writes the golden)" >&2; exit 1
fi
"$py" -m pytest -q -p no:cacheprovider test_golden.py | tail -1
echo "core-only install: --help, check, render, the missing-extra line and a golden test: ok"
