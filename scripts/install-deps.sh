#!/bin/sh
# Installs, from Debian's packages, what anet needs to build and run;
# with --test also what only the test suite uses (chromium, for the HTML
# report's test; OpenMPI, for anet sweep under mpirun; ffmpeg's ffprobe,
# which checks that an interrupted run's movie plays, and ffmpeg, which
# decodes a resumed one; valgrind, for the test valgrind; the field's
# readers of the trajectories: ASE for extended XYZ, python3-h5py and
# hdf5-tools for H5MD; python3-numpy, for the reference pixelmatch count
# that `anet compare --pixelmatch` is tested against). Idempotent: installs
# only what is missing.
set -eu
# libosmesa6-dev: the OSMesa GL backend, the default where it is there (on
# Debian 12 it is, and is installed and used as before); Mesa 25.1 removed
# OSMesa, so where the distribution has no libosmesa6-dev it is left out and
# CMake (ANET_OSMESA=AUTO) builds anet with EGL alone.
# libegl-dev, libegl-mesa0, libgl1-mesa-dri: the EGL (surfaceless) GL backend
# and the llvmpipe driver it loads; gnuplot-nox: the charts of anet accuracy;
# libhdf5-dev: the H5MD trajectories (Debian's serial HDF5).
pkgs="build-essential cmake pkg-config libgsl-dev libconfig-dev libcmocka-dev libpng-dev zlib1g-dev libosmesa6-dev
      libhdf5-dev
      libegl-dev libegl-mesa0 libgl1-mesa-dri
      libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libfreetype-dev fonts-dejavu-core
      gnuplot-nox"
case "${1:-}" in
    --test) pkgs="$pkgs chromium libopenmpi-dev openmpi-bin ffmpeg valgrind python3-ase python3-h5py hdf5-tools python3-numpy" ;;
    "") ;;
    *) echo "install-deps: unknown option '$1' (usage: install-deps.sh [--test])" >&2; exit 2 ;;
esac
missing=""
for p in $pkgs; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
        missing="$missing $p"
done
if [ -n "$missing" ]; then
    echo "install-deps: installing:$missing" >&2
    if [ "$(id -u)" -ne 0 ]; then
        echo "install-deps: need root to install packages (run as root or with sudo)" >&2
        exit 4
    fi
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    case " $missing " in
    *" libosmesa6-dev "*)
        if ! apt-cache show libosmesa6-dev > /dev/null 2>&1; then
            echo "install-deps: this distribution has no libosmesa6-dev (Mesa 25.1 removed OSMesa):" \
                "anet is built with EGL alone" >&2
            missing=$(echo "$missing" | sed 's/ libosmesa6-dev//')
        fi
        ;;
    esac
    # shellcheck disable=SC2086
    apt-get install -y -q --no-install-recommends $missing
fi
