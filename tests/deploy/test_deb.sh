#!/usr/bin/env bash
# The Debian package: `cpack -G DEB` writes aftc_<version>_<arch>.deb with the executables in
# /usr/bin, the data directory in /usr/share/aftc, the documentation in /usr/share/doc/aftc and
# nothing else, and a Depends line naming the package of every shared library the executables
# need (dpkg-shlibdeps) and libjs-dygraphs (the dashboard's charts). Inspected with dpkg-deb; then, as root and where aftc is not installed
# already, `apt-get install ./aftc_*.deb` must accept it (its dependencies are the build's own
# libraries, nothing is downloaded), the installed executables must run from /usr with their
# data directory /usr/share/aftc, and `apt-get remove aftc` must leave none of its files.
#   test_deb.sh BUILD SRC
set -euo pipefail
BUILD="$1"; SRC="$2"
WORK="$BUILD/tests/deploy_deb"; rm -rf "$WORK"; mkdir -p "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
for t in cpack dpkg-deb dpkg-shlibdeps; do command -v "$t" > /dev/null || { echo "$t missing (SKIP)"; exit 77; }; done

(cd "$BUILD" && cpack -G DEB -B "$WORK") > "$WORK/cpack.log" 2>&1 || { tail -n 30 "$WORK/cpack.log"; fail "cpack -G DEB failed"; }
version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$BUILD/CPackConfig.cmake")"
deb="$WORK/aftc_${version}_$(dpkg --print-architecture).deb"
[ -n "$version" ] && [ -s "$deb" ] || { ls "$WORK"; fail "no $(basename "$deb") written"; }

dpkg-deb --info "$deb" > "$WORK/info"
dpkg-deb --field "$deb" Package Version Architecture Depends > "$WORK/fields"
grep -qx "Package: aftc" "$WORK/fields" || fail "package name is not aftc"
grep -qx "Version: $version" "$WORK/fields" || fail "version is not $version"
depends="$(dpkg-deb --field "$deb" Depends)"
[ -n "$depends" ] || { cat "$WORK/info"; fail "no Depends line"; }
# Every shared library the executables link directly (NEEDED) comes from a package in Depends.
dep_names="$(tr ',|' '\n\n' <<< "$depends" | sed 's/^ *//; s/[ (].*//')"
libs=()
for exe in "$BUILD"/components/*/aftc-*; do
  [ -x "$exe" ] && [ -f "$exe" ] || continue
  for so in $(readelf -d "$exe" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    libs+=("$(ldd "$exe" | awk -v so="$so" '$1 == so && $2 == "=>" { print $3 }')")
  done
done
[ ${#libs[@]} -gt 0 ] || fail "readelf found no shared libraries"
for lib in $(printf '%s\n' "${libs[@]}" | sort -u); do
  pkg=""
  for path in "$lib" "$(realpath "$lib")" "/usr$lib" "${lib#/usr}"; do
    pkg="$(dpkg -S "$path" 2> /dev/null | head -n 1 | cut -d: -f1)" && [ -n "$pkg" ] && break
  done
  [ -n "$pkg" ] || fail "$lib belongs to no Debian package"
  # named, or a virtual package it provides (the shlibs of libspdlog1.10 name libspdlog1.10-fmt9)
  provides="$(dpkg-query -W -f='${Provides}' "$pkg" 2> /dev/null | tr ',' '\n' | sed 's/^ *//; s/[ (].*//')"
  printf '%s\n%s\n' "$pkg" "$provides" | grep -v '^$' | grep -qxFf - <(echo "$dep_names") \
    || fail "Depends lacks $pkg (for $lib): $depends"
done

dpkg-deb --contents "$deb" > "$WORK/contents"
files="$(awk '$1 !~ /^d/ { print $NF }' "$WORK/contents" | sed 's|^\./|/|')"
for c in design sim plant observer controller supervisor; do
  grep -qE "^-rwxr-xr-x .* \./usr/bin/aftc-$c\$" "$WORK/contents" || fail "/usr/bin/aftc-$c missing or not executable"
done
(cd "$SRC/deploy" && find qos config scenarios systemd security dashboard -type f ! -path '*/__pycache__/*' ! -name '*.pyc') > "$WORK/shipped"
while read -r f; do grep -qx "/usr/share/aftc/$f" <<< "$files" || fail "/usr/share/aftc/$f missing"; done < "$WORK/shipped"
for f in systemd/install.sh security/make_security.sh qos/make_profile.py; do
  grep -qE "^-rwxr-xr-x .* \./usr/share/aftc/$f\$" "$WORK/contents" || fail "/usr/share/aftc/$f not executable"
done
grep -qx /usr/share/doc/aftc/README.md <<< "$files" || fail "/usr/share/doc/aftc/README.md missing"
# The dashboard's chart library is a Debian package of JavaScript files (no shared library).
grep -qx libjs-dygraphs <<< "$dep_names" || fail "Depends lacks libjs-dygraphs (the dashboard's chart library): $depends"
stray="$(grep -vE '^/usr/(bin/aftc-[a-z]+|share/aftc/.+|share/doc/aftc/.+)$' <<< "$files" || true)"
[ -z "$stray" ] || fail "files outside the aftc layout: $stray"
echo "$(basename "$deb"): $(wc -l <<< "$files") files, Depends: $depends"

if [ "$(id -u)" -ne 0 ] || ! command -v apt-get > /dev/null; then
  echo "SKIP: not root or no apt-get: the package's apt-get install and remove are not checked"; exit 77
fi
if dpkg-query -W -f='${Status}' aftc 2> /dev/null | grep -q "install ok installed"; then
  echo "SKIP: aftc is installed on this machine already (left alone): the package's apt-get install and remove are not checked"; exit 77
fi
remove() { DEBIAN_FRONTEND=noninteractive apt-get remove -y -q aftc > "$WORK/remove.log" 2>&1 || true; }
trap remove EXIT
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "$deb" > "$WORK/apt.log" 2>&1 \
  || { tail -n 20 "$WORK/apt.log"; fail "apt-get install $(basename "$deb") refused it"; }
/usr/bin/aftc-design --help > "$WORK/design_help" 2>&1 || fail "/usr/bin/aftc-design --help failed"
/usr/bin/aftc-plant --help > "$WORK/plant_help" 2>&1 || fail "/usr/bin/aftc-plant --help failed"
grep -q "/usr/share/aftc (installation)" "$WORK/plant_help" || { tail -n 3 "$WORK/plant_help"; fail "installed aftc-plant does not use /usr/share/aftc"; }
remove
trap - EXIT
for f in /usr/bin/aftc-plant /usr/share/aftc/qos/aftc_qos.xml /usr/share/doc/aftc/README.md; do
  [ ! -e "$f" ] || fail "apt-get remove aftc left $f"
done
echo "apt-get install ./$(basename "$deb"): accepted; installed executables use /usr/share/aftc; removed cleanly"
