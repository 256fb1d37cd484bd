#!/usr/bin/env bash
# Creates the DDS Security files of one aftc deployment (Fast DDS builtin plugins PKI-DH,
# Access-Permissions, AES-GCM-GMAC), signed with openssl. See deploy/security/README.md.
#
#   make_security.sh [--days N] [--domains MIN-MAX] [--topic-prefix P] [--deployment NAME] OUT_DIR
#   make_security.sh --sign-only OUT_DIR     re-sign OUT_DIR/governance.xml and */permissions.xml
#                                            after editing them (needs OUT_DIR/ca/)
#
# OUT_DIR/ca/                     the two CAs' private keys: keep them off the vehicles
# OUT_DIR/identity_ca.pem         identity CA certificate          } the same on every host
# OUT_DIR/permissions_ca.pem      permissions CA certificate       }
# OUT_DIR/governance.xml|.p7s     governance (signed)              }
# OUT_DIR/<component>/cert.pem    certificate (CN=<component>), key.pem, permissions.xml|.p7s
# OUT_DIR/ecu/, OUT_DIR/single/   the same for the processes of several nodes (aftc-node):
#                                 observer and controller; plant, observer and controller
#
# --days N: lifetime of the CAs, the certificates and the permission grants (default 365).
# --domains MIN-MAX: DDS domain ids the grants cover (default 0-232).
# --topic-prefix P: the topics' prefix (aftc processes' --topic-prefix; default aftc; a glob
#   such as '*' allows any prefix).
# Exit codes: 0 ok, 2 bad usage, 1 openssl failed.
set -euo pipefail

days=365; domains=0-232; prefix=aftc; deployment=aftc; sign_only=0; out=""
usage() { sed -n '2,20p' "$0" >&2; exit 2; }
while (($#)); do
  case "$1" in
    --days) days="${2:?}"; shift 2 ;;
    --domains) domains="${2:?}"; shift 2 ;;
    --topic-prefix) prefix="${2:?}"; shift 2 ;;
    --deployment) deployment="${2:?}"; shift 2 ;;
    --sign-only) sign_only=1; shift ;;
    -h|--help) usage ;;
    -*) echo "make_security.sh: unknown option '$1'" >&2; usage ;;
    *) [ -z "$out" ] || usage; out="$1"; shift ;;
  esac
done
[ -n "$out" ] || usage
[[ "$days" =~ ^[1-9][0-9]*$ ]] || { echo "make_security.sh: --days '$days' must be a positive whole number" >&2; exit 2; }
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "make_security.sh: --domains '$domains' must be MIN-MAX" >&2; exit 2; }
dmin="${BASH_REMATCH[1]}"; dmax="${BASH_REMATCH[2]}"
((dmin <= dmax && dmax <= 232)) || { echo "make_security.sh: --domains '$domains' must be within 0-232, MIN <= MAX" >&2; exit 2; }
[[ "$deployment" =~ ^[A-Za-z0-9_.-]+$ ]] || { echo "make_security.sh: --deployment '$deployment' may use letters, digits, _ . - only" >&2; exit 2; }
command -v openssl > /dev/null || { echo "make_security.sh: openssl is missing (apt-get install openssl)" >&2; exit 1; }

# The components and the topics each may publish / subscribe (and nothing else: default DENY).
# Only the supervisor publishes fault and mode commands and run control; only the plant sensor
# samples and truth; only the controller force commands; the observer estimates. An aftc-node
# process of several nodes (ecu: observer and controller; single: all three) publishes their
# union and subscribes only what comes from outside it (its nodes hand the rest over in-process).
components=(plant observer controller supervisor ecu single)
declare -A publish=(
  [plant]="sensor truth_batch health"
  [observer]="estimate health"
  [controller]="command health"
  [supervisor]="fault_command mode_command run_control health"
  [ecu]="estimate command health"
  [single]="sensor truth_batch estimate command health"
)
declare -A subscribe=(
  [plant]="command fault_command run_control"
  [observer]="sensor command run_control"
  [controller]="sensor estimate mode_command run_control"
  [supervisor]="health truth_batch fault_command"
  [ecu]="sensor mode_command run_control"
  [single]="fault_command mode_command run_control"
)

sign() {  # sign XML P7S: S/MIME signature by the permissions CA (what Fast DDS verifies)
  openssl smime -sign -text -in "$1" -out "$2" -signer "$out/permissions_ca.pem" -inkey "$out/ca/permissions_ca.key"
}
sign_all() {
  sign "$out/governance.xml" "$out/governance.p7s"
  for c in "${components[@]}"; do [ -f "$out/$c/permissions.xml" ] && sign "$out/$c/permissions.xml" "$out/$c/permissions.p7s"; done
  return 0
}
if ((sign_only)); then
  [ -f "$out/ca/permissions_ca.key" ] || { echo "make_security.sh: $out/ca/permissions_ca.key missing" >&2; exit 2; }
  sign_all; echo "re-signed the governance and permissions in $out"; exit 0
fi

mkdir -p "$out/ca"; chmod 700 "$out/ca"
ca() {  # ca NAME CN: a self-signed ECDSA prime256v1 CA (keyUsage digitalSignature for S/MIME)
  openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/$1.key" 2> /dev/null
  openssl req -x509 -new -key "$out/ca/$1.key" -days "$days" -sha256 -out "$out/$1.pem" \
    -subj "/O=aftc/OU=$deployment/CN=$2" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
}
ca identity_ca "aftc identity CA"
ca permissions_ca "aftc permissions CA"

domain_xml="<domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>"
cat > "$out/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- aftc governance ($deployment): authentication required, discovery and liveliness protected,
     every topic access-controlled, topic data and metadata encrypted. Identical on every host. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domain_xml
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML

topics_xml() { for t in $1; do printf '<topic>%s/%s</topic>' "$prefix" "$t"; done; }
# Every endpoint is in its vehicle's partition vehicle_<id>; a reader of every vehicle in vehicle_*.
partitions_xml='<partitions><partition>vehicle_*</partition></partitions>'
not_before="$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S)"   # an hour of clock skew between hosts
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
for c in "${components[@]}"; do
  mkdir -p "$out/$c"
  openssl ecparam -name prime256v1 -genkey -noout -out "$out/$c/key.pem" 2> /dev/null
  chmod 600 "$out/$c/key.pem"
  openssl req -new -key "$out/$c/key.pem" -subj "/O=aftc/OU=$deployment/CN=$c" -out "$out/$c/cert.csr"
  openssl x509 -req -in "$out/$c/cert.csr" -CA "$out/identity_ca.pem" -CAkey "$out/ca/identity_ca.key" \
    -CAcreateserial -CAserial "$out/ca/identity_ca.srl" -days "$days" -sha256 -out "$out/$c/cert.pem" 2> /dev/null
  rm -f "$out/$c/cert.csr"
  subject="$(openssl x509 -noout -subject -nameopt RFC2253 -in "$out/$c/cert.pem" | sed 's/^subject=//')"
  cat > "$out/$c/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- aftc permissions of the $c ($deployment): only what it needs; anything else is denied. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="aftc_$c">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domain_xml
        <publish><topics>$(topics_xml "${publish[$c]}")</topics>$partitions_xml</publish>
        <subscribe><topics>$(topics_xml "${subscribe[$c]}")</topics>$partitions_xml</subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
done
sign_all
echo "aftc security files for '$deployment' in $out (valid $days days, domains $dmin-$dmax, topics $prefix/*)"
