#!/usr/bin/env bash
# Installs the C ABI for C and C++ projects: the headers, the static library, a pkg-config file
# and a CMake package, under PREFIX.
#
#   scripts/install-capi.sh PREFIX [LIBDIR]
#
# LIBDIR holds a built libsatisfice_c.a (default: target/release, built here with
# `cargo build --release -p satisfice-capi` when it is missing). Then:
#
#   pkg-config: PKG_CONFIG_PATH=PREFIX/lib/pkgconfig cc app.c $(pkg-config --cflags --libs satisfice)
#   CMake:      find_package(satisfice 0.1 REQUIRED) and target_link_libraries(app satisfice::satisfice),
#               configured with -DCMAKE_PREFIX_PATH=PREFIX
#
# Nothing under PREFIX is removed; the files this writes are replaced.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
prefix="${1:?usage: scripts/install-capi.sh PREFIX [LIBDIR]}"
libdir="${2:-$root/target/release}"
if [ ! -f "$libdir/libsatisfice_c.a" ]; then
  if [ $# -ge 2 ]; then
    echo "no libsatisfice_c.a in $libdir" >&2
    exit 1
  fi
  cargo build --release --locked --manifest-path "$root/Cargo.toml" -p satisfice-capi
fi
version="$(sed -n 's/^version = "\(.*\)"/\1/p' "$root/Cargo.toml" | head -1)"
mkdir -p "$prefix/include" "$prefix/lib/pkgconfig" "$prefix/lib/cmake/satisfice"
prefix="$(cd "$prefix" && pwd)"
install -m 644 "$root/capi/include/satisfice.h" "$root/capi/include/satisfice.hpp" "$prefix/include/"
install -m 644 "$libdir/libsatisfice_c.a" "$prefix/lib/"
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" "$root/capi/satisfice.pc.in" \
  >"$prefix/lib/pkgconfig/satisfice.pc"
install -m 644 "$root/capi/cmake/satisficeConfig.cmake" "$prefix/lib/cmake/satisfice/"
sed -e "s|@VERSION@|$version|" "$root/capi/cmake/satisficeConfigVersion.cmake.in" \
  >"$prefix/lib/cmake/satisfice/satisficeConfigVersion.cmake"
echo "satisfice $version installed under $prefix"
