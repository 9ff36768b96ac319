#!/usr/bin/env bash
# Makes the aarch64 sysroot for the cross build: Debian 12's arm64 -dev packages of the project's
# dependencies (OpenCV's four modules, yaml-cpp, libgpiod, GoogleTest, Eigen, nlohmann-json, CLI11) and
# their libraries, downloaded with a private apt configuration and unpacked into build/aarch64-sysroot.
# The host's dpkg is not touched (on Debian 12 libopencv-dev:arm64 and :amd64 cannot be installed side by
# side). C library and libstdc++ come from the cross compiler's own /usr/aarch64-linux-gnu.
# Also installs the cross compiler and qemu-user-static on the host when missing (root).
#   toolchain/aarch64_sysroot.sh [SYSROOT]
set -euo pipefail
cd "$(dirname "$0")/.."
S=$(realpath -m "${1:-build/aarch64-sysroot}")
A="$S.apt"
log() { printf 'aarch64_sysroot: %s\n' "$*" >&2; }
export DEBIAN_FRONTEND=noninteractive
HOST_PKGS=(g++-aarch64-linux-gnu qemu-user-static)
missing=()
for p in "${HOST_PKGS[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  [ "$(id -u)" -eq 0 ] || { log "needs root to install ${missing[*]}"; exit 1; }
  apt-get -o DPkg::Lock::Timeout=600 -qq update
  apt-get -o DPkg::Lock::Timeout=600 -qq install -y --no-install-recommends "${missing[@]}" >/dev/null
fi
PKGS=(libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-calib3d-dev libyaml-cpp-dev
      libgpiod-dev libjpeg62-turbo-dev libgtest-dev libgmock-dev nlohmann-json3-dev libeigen3-dev libcli11-dev)
STAMP="$S/.packages"
want=$(printf '%s\n' "${PKGS[@]}" | sha256sum | cut -c1-16)
if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$want" ]; then log "up to date in $S"; exit 0; fi

rm -rf "$S" "$A" && mkdir -p "$S" "$A"/{lists/partial,cache/archives/partial,etc}
: > "$A/status"
cat > "$A/etc/sources.list" <<SRC
deb [arch=arm64] http://deb.debian.org/debian bookworm main
deb [arch=arm64] http://deb.debian.org/debian bookworm-updates main
deb [arch=arm64] http://deb.debian.org/debian-security bookworm-security main
SRC
APT=(apt-get -qq -o APT::Architecture=arm64 -o APT::Architectures=arm64 -o Dir::State::Lists="$A/lists"
     -o Dir::State::status="$A/status" -o Dir::Cache="$A/cache" -o Dir::Etc::SourceList="$A/etc/sources.list"
     -o Dir::Etc::SourceParts=/dev/null -o Dir::Etc::Preferences=/dev/null -o Dir::Etc::PreferencesParts=/dev/null
     -o Debug::NoLocking=1 -o Acquire::Retries=3 -o APT::Sandbox::User=root)
log "apt update (arm64, private)"
"${APT[@]}" update
log "downloading ${PKGS[*]} and what they need"
"${APT[@]}" install -y --download-only --no-install-recommends "${PKGS[@]}" >/dev/null
n=0
for deb in "$A"/cache/archives/*.deb; do
  # The cross toolchain brings its own C library, compiler runtime and kernel headers.
  case "$(basename "$deb")" in
    libc6_*|libc6-dev_*|libgcc-s1_*|libstdc++6_*|libstdc++-12-dev_*|gcc-12-base_*|linux-libc-dev_*|libcrypt1_*|libcrypt-dev_*|libnsl*|rpcsvc-proto_*|libgcc-12-dev_*) continue ;;
  esac
  dpkg-deb -x "$deb" "$S"
  n=$((n + 1))
done
rm -rf "$A"
# Debian keeps OpenCV's CMake package in libopencv-dev, which pulls every module (Qt, VTK, GDAL...): the
# four modules we link get a small package file of their own instead.
C="$S/usr/lib/aarch64-linux-gnu/cmake/opencv4"
mkdir -p "$C"
cat > "$C/OpenCVConfig-version.cmake" <<'CFG'
set(PACKAGE_VERSION 4.6.0)
if(PACKAGE_FIND_VERSION_MAJOR EQUAL 4)
  set(PACKAGE_VERSION_COMPATIBLE TRUE)
endif()
CFG
cat > "$C/OpenCVConfig.cmake" <<'CFG'
# OpenCV 4.6 (Debian 12 arm64) modules unpacked by toolchain/aarch64_sysroot.sh: core imgproc imgcodecs calib3d.
get_filename_component(_gd_cv_root "${CMAKE_CURRENT_LIST_DIR}/../../../../.." ABSOLUTE)
set(OpenCV_VERSION 4.6.0)
set(OpenCV_INCLUDE_DIRS "${_gd_cv_root}/usr/include/opencv4")
set(OpenCV_LIBS "")
foreach(_m core imgproc imgcodecs calib3d features2d flann)
  if(NOT TARGET opencv_${_m})
    add_library(opencv_${_m} SHARED IMPORTED)
    set_target_properties(opencv_${_m} PROPERTIES IMPORTED_LOCATION "${_gd_cv_root}/usr/lib/aarch64-linux-gnu/libopencv_${_m}.so.406"
                          INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIRS}")
  endif()
  list(APPEND OpenCV_LIBS opencv_${_m})
endforeach()
set(OpenCV_FOUND TRUE)
CFG
echo "$want" > "$STAMP"
log "unpacked $n packages into $S ($(du -sh "$S" | cut -f1))"
