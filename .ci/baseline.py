"""Hold ruff's and mypy's findings to a baseline that only shrinks.

The code had findings when the two tools were first configured (the baselines in this
folder).  A finding not in its baseline fails; so does a baseline entry that no longer
occurs, until the baseline is rewritten without it (`--update`), so the lists can only
get shorter.  Findings are keyed by file, code and message, not line, so that an edit
above a finding does not move it.

    python .ci/baseline.py ruff  [--update]
    python .ci/baseline.py mypy  [--update]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def ruff() -> list[str]:
    out = subprocess.run([sys.executable, "-m", "ruff", "check", "--output-format", "concise", "--quiet", "."],
                         cwd=ROOT, capture_output=True, text=True, check=False).stdout
    found = []
    for line in out.splitlines():
        m = re.match(r"(.+?):\d+:\d+: (\S+) (.*)", line)
        if m:
            found.append(f"{m[1]}: {m[2]} {m[3]}")
    return found


def _package_tree(into: Path) -> dict[str, str]:
    """The package as it installs (pyproject's package-dir: core/ is `omniwheel`, wheel/ is
    `omniwheel.wheel`, ...), copied under `into`; returns each copy's folder -> the repo's."""
    import shutil
    import tomllib

    dirs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-dir"]
    back = {}
    for package, folder in dirs.items():
        dest = into / package.replace(".", "/")
        dest.mkdir(parents=True, exist_ok=True)
        for src in (ROOT / folder).glob("*.py"):
            shutil.copy2(src, dest / src.name)
        back[package.replace(".", "/") + "/"] = folder + "/"
    return back


def mypy() -> list[str]:
    """mypy on the package as it installs, its findings named by the repo's files."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        back = _package_tree(Path(tmp))
        proc = subprocess.run([sys.executable, "-m", "mypy", "--no-error-summary", "--config-file",
                               str(ROOT / "pyproject.toml"), "-p", "omniwheel"],
                              cwd=tmp, capture_output=True, text=True, check=False)
    if proc.returncode not in (0, 1):
        sys.exit(f"mypy could not run:\n{proc.stdout}{proc.stderr}")
    found = []
    for line in proc.stdout.splitlines():
        m = re.match(r"(.+?):\d+(?::\d+)?: error: (.*?)\s+\[([\w-]+)\]$", line)
        if m:
            path = m[1].replace("\\", "/")
            folder, name = path.rsplit("/", 1)
            found.append(f"{back.get(folder + '/', folder + '/')}{name}: [{m[3]}] {m[2]}")
    return found


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tool", choices=["ruff", "mypy"])
    ap.add_argument("--update", action="store_true", help="rewrite the baseline as the findings now are")
    args = ap.parse_args()
    found = Counter(ruff() if args.tool == "ruff" else mypy())
    file = HERE / f"{args.tool}-baseline.txt"
    if args.update:
        lines = sorted(found.elements())
        file.write_text(f"# {args.tool}'s findings accepted for now; only ever shorter (python .ci/baseline.py "
                        f"{args.tool} --update)\n" + "".join(f"{line}\n" for line in lines))
        print(f"{args.tool}: {len(lines)} finding(s) written to {file.name}")
        return 0
    base = Counter(line for line in file.read_text().splitlines() if line and not line.startswith("#"))
    new, gone = found - base, base - found
    for line in sorted(new.elements()):
        print(f"new finding: {line}")
    for line in sorted(gone.elements()):
        print(f"fixed, remove from {file.name}: {line}")
    total = sum(found.values())
    print(f"{args.tool}: {total} finding(s), baseline {sum(base.values())}, {sum(new.values())} new, "
          f"{sum(gone.values())} fixed")
    return 1 if new or gone else 0


if __name__ == "__main__":
    sys.exit(main())
