#!/usr/bin/env bash
# Unpacks one folder of a pinned PyPI wheel into .deps/<dest>/assets/, unmodified: a reference
# benchmark's own scenes, which rsim loads as they ship. The wheel is only downloaded and unpacked
# (pip download, no install), so no Python environment is touched; its sha256 is pinned in the
# version file, and every unpacked file is checked against the package's sha256 list.
# Usage: fetch_wheel_assets.sh PYPI_NAME VERSION_FILE WHEEL_FOLDER DEST HASH_LIST
#   VERSION_FILE holds "VERSION WHEEL_SHA256"; WHEEL_FOLDER is the folder inside the wheel
#   (gym_aloha/assets); DEST gets "-VERSION" appended (.deps/gym_aloha-0.1.5).
set -euo pipefail
cd "$(dirname "$0")/.."
name=$1 version_file=$2 folder=${3%/} dest_prefix=$4 manifest=$5
read -r version wheel_sha256 <"$version_file"
dest=$dest_prefix-$version
tag=$(basename "$0" .sh)[$name]
if [ -f "$dest/.complete" ] && (cd "$dest" && sha256sum --quiet -c "$OLDPWD/$manifest"); then
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "$tag: downloading the $name==$version wheel from PyPI"
python3 -m pip download --quiet --no-deps --only-binary=:all: --dest "$tmp" "$name==$version"
wheel=$(ls "$tmp"/*.whl)
echo "$wheel_sha256  $wheel" | sha256sum --quiet -c - || {
  echo "$tag: $wheel does not have the pinned sha256 $wheel_sha256 ($version_file)" >&2
  exit 1
}
rm -rf "$dest"
python3 - "$wheel" "$folder/" "$dest" <<'PY'
import pathlib, shutil, sys, zipfile
wheel, prefix, dest = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
with zipfile.ZipFile(wheel) as z:
    for name in z.namelist():
        if not name.startswith(prefix) or name.endswith("/"):
            continue
        target = dest / "assets" / name[len(prefix):]
        target.parent.mkdir(parents=True, exist_ok=True)
        with z.open(name) as src, open(target, "wb") as out:
            shutil.copyfileobj(src, out)
PY
(cd "$dest" && sha256sum --quiet -c "$OLDPWD/$manifest") || {
  echo "$tag: the wheel's $folder differs from $manifest" >&2
  exit 1
}
touch "$dest/.complete"
echo "$tag: $name $version assets in $dest/assets"
