"""What a run was made with: omniwheel's release, Python's, and the libraries whose
releases change its answers (manifold3d's triangulation, MuJoCo's contacts, OCCT's
B-rep), as a bug report and a reproduced result need them.  Read from the installed
distributions' metadata, so that `--version` imports none of them."""

from __future__ import annotations

import platform
from importlib.metadata import PackageNotFoundError, version

# omniwheel's own release: its one home (omniwheel.__version__ and the package's metadata read it)
OMNIWHEEL = "0.1.0"

# distribution name -> what a reader knows it as
LIBRARIES = {
    "manifold3d": "manifold3d",
    "trimesh": "trimesh",
    "numpy": "numpy",
    "python-fcl": "python-fcl",
    "mujoco": "MuJoCo",
    "cadquery-ocp-novtk": "OCCT (cadquery-ocp-novtk)",
    "ezdxf": "ezdxf",
    "matplotlib": "matplotlib",
    "scipy": "scipy",
    "usd-core": "OpenUSD (usd-core)",
}


def versions() -> dict[str, str]:
    """omniwheel, Python and each library, by distribution name ("not installed" where absent)."""
    out = {"omniwheel": OMNIWHEEL, "python": platform.python_version()}
    for dist in LIBRARIES:
        try:
            out[dist] = version(dist)
        except PackageNotFoundError:
            out[dist] = "not installed"
    return out


def version_text() -> str:
    """`omniwheel --version`: one line for omniwheel, one a library."""
    v = versions()
    lines = [f"omniwheel {v['omniwheel']} (Python {v['python']}, {platform.system()} {platform.machine()})"]
    lines += [f"  {LIBRARIES[d]:<26} {v[d]}" for d in LIBRARIES]
    return "\n".join(lines)
