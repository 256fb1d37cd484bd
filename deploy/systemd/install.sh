#!/usr/bin/env bash
# Installs aftc as systemd services on this host (run as root):
#   deploy/systemd/install.sh [--build DIR] [--prefix /usr/local] [--root DIR] INSTANCE
# --root DIR: stage everything below DIR (packaging, tests): no user, no chown, no daemon-reload.
# - the executables to PREFIX/bin, the README to PREFIX/share/doc/aftc;
# - the unit templates to /etc/systemd/system (aftc-plant@ aftc-observer@ aftc-controller@
#   aftc-supervisor@ aftc-discovery-server@);
# - a system user 'aftc';
# - /etc/aftc/INSTANCE/: aftc.env (from aftc.env.example, kept if present), qos.xml (the
#   one-host profile unless present), scenario.yaml (paper bump unless present), gains.yaml
#   (aftc-design unless present); /etc/aftc/INSTANCE/security (if there) is given to user aftc.
#   Edit them, then: systemctl enable --now aftc-plant@INSTANCE ...
# Nothing is started. Exit codes: 0 ok, 2 bad usage, 1 failure.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$here/build"; prefix=/usr/local; root=""; instance=""
while (($#)); do
  case "$1" in
    --build) build="${2:?}"; shift 2 ;;
    --prefix) prefix="${2:?}"; shift 2 ;;
    --root) root="$(realpath -m "${2:?}")"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) echo "install.sh: unknown option '$1'" >&2; exit 2 ;;
    *) instance="$1"; shift ;;
  esac
done
[ -n "$instance" ] || { echo "install.sh: give the instance name (e.g. car1)" >&2; exit 2; }
[[ "$instance" =~ ^[A-Za-z0-9_.-]+$ ]] || { echo "install.sh: instance '$instance' may use letters, digits, _ . - only" >&2; exit 2; }
[ -n "$root" ] || [ "$(id -u)" -eq 0 ] || { echo "install.sh: run as root (or stage with --root DIR)" >&2; exit 1; }
for c in plant observer controller supervisor design; do
  [ -x "$build/components/$c/aftc-$c" ] || { echo "install.sh: $build/components/$c/aftc-$c missing: build first (deploy/setup.sh)" >&2; exit 1; }
done

install -d "$root$prefix/bin" "$root$prefix/share/doc/aftc" "$root/etc/systemd/system"
for c in plant observer controller supervisor design sim; do
  [ ! -x "$build/components/$c/aftc-$c" ] || install -m 755 "$build/components/$c/aftc-$c" "$root$prefix/bin/"
done
install -m 644 "$here/README.md" "$root$prefix/share/doc/aftc/"
for u in "$here"/deploy/systemd/*.service; do
  sed "s|/usr/local/|$prefix/|g" "$u" > "$root/etc/systemd/system/$(basename "$u")"
done
[ -n "$root" ] || id aftc > /dev/null 2>&1 || useradd --system --no-create-home --shell /usr/sbin/nologin aftc

etc_run="/etc/aftc/$instance"   # the path the services see
etc="$root$etc_run"             # where it is written now
install -d -m 755 "$etc"
[ -f "$etc/aftc.env" ] || sed "s|INSTANCE|$instance|g" "$here/deploy/systemd/aftc.env.example" > "$etc/aftc.env"
[ -f "$etc/qos.xml" ] || install -m 644 "$here/deploy/qos/aftc_qos.xml" "$etc/qos.xml"
if [ ! -f "$etc/scenario.yaml" ]; then
  sed "s|^vehicle: \.\./config/vehicle.yaml|vehicle: $etc_run/vehicle.yaml|" "$here/deploy/scenarios/paper-bump.yaml" > "$etc/scenario.yaml"
  install -m 644 "$here/deploy/config/vehicle.yaml" "$etc/vehicle.yaml"
fi
[ -f "$etc/gains.yaml" ] || "$root$prefix/bin/aftc-design" --config "$etc/vehicle.yaml" --out "$etc/gains.yaml" > /dev/null
if [ -z "$root" ]; then
  # the services run as 'aftc': it must read the private keys (make_security.sh makes them 0600)
  [ ! -d "$etc/security" ] || chown -R aftc:aftc "$etc/security"
  systemctl daemon-reload 2> /dev/null || echo "install.sh: systemctl daemon-reload failed (no systemd running?)" >&2
fi
echo "aftc installed for instance '$instance': configuration in $etc, units aftc-{plant,observer,controller,supervisor,discovery-server}@$instance"
