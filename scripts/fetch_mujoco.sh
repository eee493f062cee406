#!/usr/bin/env bash
# Installs MuJoCo's C SDK (headers + libmujoco) from the official `mujoco` wheel on PyPI into
# .deps/mujoco-<version>/. The wheel is only downloaded and unpacked (pip download, no install),
# so no Python environment is touched. CMake also accepts an installed MuJoCo 3.x (mujoco_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(cat scripts/mujoco-version.txt)
dest=.deps/mujoco-$version
if [ -f "$dest/lib/libmujoco.so.$version" ] && [ -f "$dest/include/mujoco/mujoco.h" ]; then
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "fetch_mujoco: downloading the mujoco==$version wheel from PyPI"
python3 -m pip download --quiet --no-deps --only-binary=:all: --dest "$tmp" "mujoco==$version"
wheel=$(ls "$tmp"/mujoco-"$version"-*.whl)
python3 - "$wheel" "$dest" "$version" <<'PY'
import pathlib, shutil, sys, zipfile
wheel, dest, version = sys.argv[1], pathlib.Path(sys.argv[2]), sys.argv[3]
dest.mkdir(parents=True, exist_ok=True)
with zipfile.ZipFile(wheel) as z:
    for name in z.namelist():
        if name.startswith("mujoco/include/mujoco/") and not name.endswith("/"):
            target = dest / "include" / name[len("mujoco/include/"):]
        elif name == f"mujoco/libmujoco.so.{version}":
            target = dest / "lib" / f"libmujoco.so.{version}"
        else:
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        with z.open(name) as src, open(target, "wb") as out:
            shutil.copyfileobj(src, out)
lib = dest / "lib"
(lib / "libmujoco.so").unlink(missing_ok=True)
(lib / "libmujoco.so").symlink_to(f"libmujoco.so.{version}")
print(f"fetch_mujoco: MuJoCo {version} SDK in {dest}")
PY
