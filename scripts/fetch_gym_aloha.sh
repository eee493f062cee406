#!/usr/bin/env bash
# Unpacks gym-aloha's MJCF scenes and meshes (the `assets/` folder of its PyPI wheel) into
# .deps/gym_aloha-<version>/assets/, unmodified: the reference ALOHA benchmark's own scenes, which
# rsim loads as they ship. The wheel is pinned by version and sha256 (scripts/gym-aloha-version.txt)
# and only downloaded and unpacked (pip download, no install), so no Python environment is touched.
# Every unpacked file is then checked against embodiments/aloha/gym_aloha_assets.sha256.
set -euo pipefail
cd "$(dirname "$0")/.."
read -r version wheel_sha256 <scripts/gym-aloha-version.txt
dest=.deps/gym_aloha-$version
manifest=embodiments/aloha/gym_aloha_assets.sha256
if [ -f "$dest/.complete" ] && (cd "$dest" && sha256sum --quiet -c "$OLDPWD/$manifest"); then
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "fetch_gym_aloha: downloading the gym-aloha==$version wheel from PyPI"
python3 -m pip download --quiet --no-deps --only-binary=:all: --dest "$tmp" "gym-aloha==$version"
wheel=$(ls "$tmp"/gym_aloha-"$version"-*.whl)
echo "$wheel_sha256  $wheel" | sha256sum --quiet -c - || {
  echo "fetch_gym_aloha: $wheel does not have the pinned sha256 $wheel_sha256" >&2
  exit 1
}
rm -rf "$dest"
python3 - "$wheel" "$dest" <<'PY'
import pathlib, shutil, sys, zipfile
wheel, dest = sys.argv[1], pathlib.Path(sys.argv[2])
with zipfile.ZipFile(wheel) as z:
    for name in z.namelist():
        if not name.startswith("gym_aloha/assets/") or name.endswith("/"):
            continue
        target = dest / "assets" / name[len("gym_aloha/assets/"):]
        target.parent.mkdir(parents=True, exist_ok=True)
        with z.open(name) as src, open(target, "wb") as out:
            shutil.copyfileobj(src, out)
PY
(cd "$dest" && sha256sum --quiet -c "$OLDPWD/$manifest") || {
  echo "fetch_gym_aloha: the wheel's assets differ from $manifest" >&2
  exit 1
}
touch "$dest/.complete"
echo "fetch_gym_aloha: gym-aloha $version scenes in $dest/assets"
