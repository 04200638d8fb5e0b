#!/usr/bin/env bash
# Takes a fresh Debian 12 machine (as root) to a built HandSplatter:
#   1. the Debian packages the whole project needs (apt-get),
#   2. the pinned npm packages it uses as data, checked against scripts/assets.sha256,
#   3. the data committed in data/ (MakeHuman's hand, the anatomical landmark model), checked against the same pins,
#   4. a Release build in build/.
# Idempotent: each step is skipped when its result is already in place.
# Environment: HANDSPLATTER_ASSETS (asset folder, default ./assets), HS_BUILD_DIR (default ./build),
#              HS_SKIP_BUILD=1 to stop after the assets, HS_WERROR=ON|OFF (warnings as errors).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
assets="${HANDSPLATTER_ASSETS:-$repo/assets}"
build_dir="${HS_BUILD_DIR:-$repo/build}"
say() { printf 'setup: %s\n' "$*"; }
# ccache (used when installed) needs a home for its cache; CI environments may not set one.
[[ -n ${HOME:-} || -n ${CCACHE_DIR:-} ]] || export CCACHE_DIR=/var/tmp/handsplatter-ccache
die() { printf 'setup: error: %s\n' "$*" >&2; exit 1; }

packages=(
  build-essential cmake ninja-build pkg-config ccache git
  libeigen3-dev libopencv-dev libembree-dev libtinygltf-dev libstb-dev nlohmann-json3-dev
  libboost-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev libceres-dev libnanoflann-dev
  libexiv2-dev libsqlite3-dev libssl-dev libtorch-dev libsodium-dev libcpp-httplib-dev sqlite3 openssl
  colmap ffmpeg snakemake imagemagick chromium clang libclang-rt-14-dev qemu-user nodejs npm
)

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  # A machine may bring its own node/npm outside Debian's; that serves as well.
  if command -v npm >/dev/null && command -v node >/dev/null; then
    local kept=()
    for p in "${missing[@]}"; do [[ $p == nodejs || $p == npm ]] || kept+=("$p"); done
    missing=("${kept[@]}")
  fi
  if ((${#missing[@]} == 0)); then say "Debian packages: all present"; return; fi
  [[ $(id -u) == 0 ]] || die "installing ${missing[*]} needs root (run as root or with sudo)"
  say "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

expected_sha() {  # name -> sha256 from assets.sha256
  awk -v n="$1" '$2 == n { print $1 }' "$repo/scripts/assets.sha256"
}

verify() {  # file name -> ok if the file's sha256 matches the pinned one
  local want; want="$(expected_sha "$2")"
  [[ -n $want ]] || die "no pinned sha256 for $2 in scripts/assets.sha256"
  [[ -f $1 ]] && [[ $(sha256sum "$1" | cut -d' ' -f1) == "$want" ]]
}

all_verified() {
  for f in "$@"; do verify "$assets/$f" "$f" || return 1; done
}

fetch_npm() {  # spec tarball-name dest-dir -> the package unpacked into dest-dir
  local spec=$1 tgz=$2 dest=$3
  say "fetching $spec from the npm registry"
  (cd "$dest" && npm pack --silent "$spec" >/dev/null) || die "npm pack $spec failed"
  verify "$dest/$tgz" "$tgz" || die "$tgz: sha256 does not match scripts/assets.sha256"
  tar -xzf "$dest/$tgz" -C "$dest"
}

fetch_mediapipe() {
  local files=(hand_landmark_full.tflite hand_landmark_lite.tflite palm_detection_full.tflite palm_detection_lite.tflite)
  if all_verified "${files[@]}"; then say "MediaPipe models: present"; return; fi
  local tmp; tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' RETURN
  fetch_npm @mediapipe/hands@0.4.1675469240 mediapipe-hands-0.4.1675469240.tgz "$tmp"
  local pkg="$tmp/package"
  cp "$pkg/hand_landmark_full.tflite" "$pkg/hand_landmark_lite.tflite" "$tmp/"
  # The palm detectors live inside the packed asset bundle; its loader lists their byte ranges.
  node -e '
    const fs = require("fs");
    const [loader, data, out] = process.argv.slice(1);
    const m = fs.readFileSync(loader, "utf8").match(/loadPackage\((\{.*\})\);/);
    if (!m) { console.error("no loadPackage() metadata in " + loader); process.exit(1); }
    const bundle = fs.readFileSync(data);
    for (const f of JSON.parse(m[1]).files) {
      const name = f.filename.split("/").pop();
      if (!name.startsWith("palm_detection_")) continue;
      if (f.start < 0 || f.end > bundle.length || f.start >= f.end) {
        console.error("bad range for " + name); process.exit(1);
      }
      fs.writeFileSync(out + "/" + name, bundle.subarray(f.start, f.end));
    }' "$pkg/hands_solution_packed_assets_loader.js" "$pkg/hands_solution_packed_assets.data" "$tmp" \
    || die "could not cut the palm detection models out of hands_solution_packed_assets.data"
  for f in "${files[@]}"; do
    verify "$tmp/$f" "$f" || die "$f: sha256 does not match scripts/assets.sha256"
    mv -f "$tmp/$f" "$assets/$f"
  done
}

fetch_hand_mesh() {
  local files=(left.glb right.glb)
  if all_verified "${files[@]}"; then say "WebXR hand meshes: present"; return; fi
  local tmp; tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' RETURN
  fetch_npm @webxr-input-profiles/assets@1.0.20 webxr-input-profiles-assets-1.0.20.tgz "$tmp"
  for f in "${files[@]}"; do
    local src="$tmp/package/dist/profiles/generic-hand/$f"
    verify "$src" "$f" || die "$f: sha256 does not match scripts/assets.sha256"
    mv -f "$src" "$assets/$f"
  done
}

install_committed() {  # data committed in this repository: checked against its pin, then copied
  local src=$1 name=$2
  verify "$assets/$name" "$name" && return
  verify "$src" "$name" || die "$src: sha256 does not match scripts/assets.sha256"
  cp -f "$src" "$assets/.$name.partial"
  mv -f "$assets/.$name.partial" "$assets/$name"
}

install_data() {
  local side
  # MakeHuman's hand (CC0, data/makehuman-hand/README.md)
  for side in left right; do install_committed "$repo/data/makehuman-hand/$side.glb" "makehuman_$side.glb"; done
  # the anatomical landmark model (Apache-2.0, derived from MediaPipe's; data/models/README.md)
  install_committed "$repo/data/models/hand_landmark_anatomical.tflite" hand_landmark_anatomical.tflite
  say "committed data (MakeHuman hand, anatomical landmark model): present"
}

fetch_viewer() {  # the report's 3-D view: three.js and a Gaussian-splat renderer on it (both MIT)
  local files=(three.min.js gaussian-splats-3d.umd.cjs)
  if all_verified "${files[@]}"; then say "3-D viewer: present"; return; fi
  local tmp; tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' RETURN
  fetch_npm three@0.160.0 three-0.160.0.tgz "$tmp"
  verify "$tmp/package/build/three.min.js" three.min.js ||
    die "three.min.js: sha256 does not match scripts/assets.sha256"
  mv -f "$tmp/package/build/three.min.js" "$assets/three.min.js"
  rm -rf "$tmp/package"
  fetch_npm @mkkellogg/gaussian-splats-3d@0.4.7 mkkellogg-gaussian-splats-3d-0.4.7.tgz "$tmp"
  verify "$tmp/package/build/gaussian-splats-3d.umd.cjs" gaussian-splats-3d.umd.cjs ||
    die "gaussian-splats-3d.umd.cjs: sha256 does not match scripts/assets.sha256"
  mv -f "$tmp/package/build/gaussian-splats-3d.umd.cjs" "$assets/gaussian-splats-3d.umd.cjs"
}

build() {
  say "building in $build_dir"
  local gen=(); command -v ninja >/dev/null && gen=(-G Ninja)
  [[ -f $build_dir/CMakeCache.txt ]] && gen=()
  # HS_WERROR set (scripts/test.sh sets it): a warning in the project's code fails the build;
  # unset, the build keeps what it was configured with.
  local werror=(); [[ -n ${HS_WERROR:-} ]] && werror=(-DHS_WERROR="$HS_WERROR")
  cmake -S "$repo" -B "$build_dir" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release "${werror[@]}" >/dev/null
  cmake --build "$build_dir" --parallel "$(nproc)"
}

install_packages
mkdir -p "$assets"
fetch_mediapipe
fetch_hand_mesh
install_data
fetch_viewer
[[ ${HS_SKIP_BUILD:-0} == 1 ]] || build
say "done"
