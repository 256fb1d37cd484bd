#!/usr/bin/env bash
# Sets aftc up as systemd services on this host (run as root), from an installation or the sources:
#   PREFIX/share/aftc/systemd/install.sh [--root DIR] INSTANCE        (installed: package, cmake --install)
#   deploy/systemd/install.sh [--build DIR] [--prefix /usr/local] [--root DIR] INSTANCE   (sources)
# From the sources it first installs the build (default build/) with `cmake --install` into
# PREFIX: the executables to PREFIX/bin, their data to PREFIX/share/aftc, the documentation to
# PREFIX/share/doc/aftc. From an installation those are already in place (PREFIX is the one the
# script belongs to). Then, with the data of PREFIX/share/aftc:
# - the unit templates to /etc/systemd/system (aftc-plant@ aftc-observer@ aftc-controller@
#   aftc-supervisor@ aftc-discovery-server@), running PREFIX/bin/aftc-*;
# - a system user 'aftc';
# - /etc/aftc/INSTANCE/: aftc.env (from aftc.env.example, kept if present), qos.xml (the
#   one-host profile unless present), scenario.yaml (paper bump unless present), gains.yaml
#   (aftc-design unless present); /etc/aftc/INSTANCE/security (if there) is given to user aftc.
#   Edit them, then: systemctl enable --now aftc-plant@INSTANCE ...
# --root DIR: stage the files below DIR (packaging, tests): no user, no chown, no daemon-reload;
#   from an installation the executables stay where they are.
# Nothing is started. Exit codes: 0 ok, 2 bad usage, 1 failure.
set -euo pipefail
data="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"  # deploy/ of the sources or PREFIX/share/aftc
build=""; prefix=""; root=""; instance=""
while (($#)); do
  case "$1" in
    --build) build="${2:?}"; shift 2 ;;
    --prefix) prefix="${2:?}"; shift 2 ;;
    --root) root="$(realpath -m "${2:?}")"; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    -*) echo "install.sh: unknown option '$1'" >&2; exit 2 ;;
    *) instance="$1"; shift ;;
  esac
done
[ -n "$instance" ] || { echo "install.sh: give the instance name (e.g. car1)" >&2; exit 2; }
[[ "$instance" =~ ^[A-Za-z0-9_.-]+$ ]] || { echo "install.sh: instance '$instance' may use letters, digits, _ . - only" >&2; exit 2; }
[ -n "$root" ] || [ "$(id -u)" -eq 0 ] || { echo "install.sh: run as root (or stage with --root DIR)" >&2; exit 1; }
components=(plant observer controller node supervisor design sim)

if [ -f "$data/../CMakeLists.txt" ] && [ -d "$data/../components" ]; then
  # The sources: install the build first.
  src="$(cd "$data/.." && pwd)"; build="${build:-$src/build}"; prefix="${prefix:-/usr/local}"
  for c in "${components[@]}"; do
    [ -x "$build/components/$c/aftc-$c" ] || { echo "install.sh: $build/components/$c/aftc-$c missing: build first (deploy/setup.sh)" >&2; exit 1; }
  done
  command -v cmake > /dev/null || { echo "install.sh: cmake missing (it installs the build)" >&2; exit 1; }
  DESTDIR="$root" cmake --install "$build" --prefix "$prefix" > /dev/null \
    || { echo "install.sh: cmake --install $build --prefix $prefix failed" >&2; exit 1; }
  data="$root$prefix/share/aftc"; bin="$root$prefix/bin"  # where they are now
else
  # An installation: PREFIX/share/aftc/systemd/install.sh.
  installed="$(cd "$data/../.." && pwd)"
  [ -z "$build" ] && [ -z "$prefix" ] || {
    echo "install.sh: --build and --prefix are for deploy/systemd/install.sh of the sources; this one sets up the installation in $installed" >&2
    exit 2
  }
  prefix="$installed"; bin="$prefix/bin"
  for c in "${components[@]}"; do
    [ -x "$bin/aftc-$c" ] || { echo "install.sh: $bin/aftc-$c missing: the installation in $prefix is incomplete" >&2; exit 1; }
  done
fi

install -d "$root/etc/systemd/system"
for u in "$data"/systemd/*.service; do  # the templates run /usr/local/bin/aftc-*
  sed "s|/usr/local/|$prefix/|g" "$u" > "$root/etc/systemd/system/$(basename "$u")"
done
[ -n "$root" ] || id aftc > /dev/null 2>&1 || useradd --system --no-create-home --shell /usr/sbin/nologin aftc

etc_run="/etc/aftc/$instance"   # the path the services see
etc="$root$etc_run"             # where it is written now
install -d -m 755 "$etc"
[ -f "$etc/aftc.env" ] || sed "s|INSTANCE|$instance|g" "$data/systemd/aftc.env.example" > "$etc/aftc.env"
[ -f "$etc/qos.xml" ] || install -m 644 "$data/qos/aftc_qos.xml" "$etc/qos.xml"
if [ ! -f "$etc/scenario.yaml" ]; then
  sed "s|^vehicle: \.\./config/vehicle.yaml|vehicle: $etc_run/vehicle.yaml|" "$data/scenarios/paper-bump.yaml" > "$etc/scenario.yaml"
  install -m 644 "$data/config/vehicle.yaml" "$etc/vehicle.yaml"
fi
[ -f "$etc/gains.yaml" ] || "$bin/aftc-design" --config "$etc/vehicle.yaml" --out "$etc/gains.yaml" > /dev/null
if [ -z "$root" ]; then
  # the services run as 'aftc': it must read the private keys (make_security.sh makes them 0600)
  [ ! -d "$etc/security" ] || chown -R aftc:aftc "$etc/security"
  systemctl daemon-reload 2> /dev/null || echo "install.sh: systemctl daemon-reload failed (no systemd running?)" >&2
fi
echo "aftc installed for instance '$instance': executables in $prefix/bin, data in $prefix/share/aftc, configuration in $etc_run${root:+ (below $root)}, units aftc-{plant,observer,controller,ecu,supervisor,discovery-server}@$instance"
