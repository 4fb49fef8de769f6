#!/usr/bin/env bash
# Makes the DDS Security material of an mrmp fleet (Cyclone DDS's builtin
# plugins: PKI-DH authentication, signed governance and permissions, AES-GCM):
#
#   make-identities.sh OUTDIR [--robot NAME]... [--operator NAME]... [--days N]
#
#   OUTDIR/ca/identity_ca.key, ca/permissions_ca.key   CA private keys: keep them here,
#                                                      never copy them to a robot
#   OUTDIR/identity_ca.pem, OUTDIR/permissions_ca.pem  the two CA certificates
#   OUTDIR/governance.xml, OUTDIR/governance.p7s       domain rules (signed: .p7s)
#   OUTDIR/identities/NAME/{cert.pem,key.pem,permissions.xml,permissions.p7s,role}
#
# Identities: `mrmpd` (role mrmpd), `operator` (role operator) and `robot`
# (role robot) always; one more per --robot NAME (role robot) and --operator
# NAME (role operator). A role's permissions:
#   mrmpd     writes mrmp/plan, request_status, server_status, pong; reads the rest
#   operator  writes mrmp/workspace, team_request, cancel, ping;
#             reads mrmp/plan, request_status, server_status, pong
#   robot     writes mrmp/robot_goal; reads mrmp/plan, request_status, server_status
# Anything else is denied.
#
# Idempotent: what exists is kept (CAs, keys, certificates, signed documents),
# so running it again with one more --robot only makes that robot, signed by
# the same CAs, and every running participant keeps working. Delete an
# identity's directory to reissue it. Needs bash, OpenSSL 3 and GNU date.
# deploy/security/README.md: how to run the daemon, operators and robots with it.
set -euo pipefail

usage() {
  echo "usage: $0 OUTDIR [--robot NAME]... [--operator NAME]... [--days N]" >&2
  exit 2
}

[[ $# -ge 1 ]] || usage
out=$1
shift
[[ -n "$out" && "$out" != -* ]] || usage
days=3650
declare -a names=(mrmpd operator robot)
declare -A role=([mrmpd]=mrmpd [operator]=operator [robot]=robot)
while [[ $# -gt 0 ]]; do
  case "$1" in
    --robot | --operator)
      [[ $# -ge 2 ]] || usage
      name=$2
      # The names go into certificate subjects, which Cyclone's access control
      # splits at ',', '/' and '|'; keep them plain.
      if [[ ! "$name" =~ ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$ ]]; then
        echo "$0: identity name '$name': use letters, digits, '.', '_' and '-' (at most 64)" >&2
        exit 2
      fi
      if [[ -n "${role[$name]:-}" && "${role[$name]}" != "${1#--}" ]]; then
        echo "$0: identity name '$name' is already the ${role[$name]} identity" >&2
        exit 2
      fi
      [[ -n "${role[$name]:-}" ]] || names+=("$name")
      role[$name]=${1#--}
      shift 2
      ;;
    --days)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || usage
      days=$2
      shift 2
      ;;
    *) usage ;;
  esac
done

command -v openssl >/dev/null || {
  echo "$0: openssl is not installed" >&2
  exit 1
}

# Runs an openssl command quietly; its messages are shown only if it fails.
run() {
  if ! "$@" >"$out/.openssl.log" 2>&1; then
    cat "$out/.openssl.log" >&2
    return 1
  fi
}

# Certificates and documents are readable by all; OpenSSL writes private keys
# 0600 whatever the umask; the CA directory is the owner's only.
umask 022
mkdir -p "$out/ca" "$out/identities"
chmod 700 "$out/ca"
ca_dir=$out/ca

# New unencrypted P-256 keys (Cyclone's PKI-DH takes RSA-2048 or EC prime256v1).
ec=(-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -noenc)

# A self-signed CA.
make_ca() { # NAME COMMON_NAME KEY_USAGE
  local key=$ca_dir/$1.key cert=$out/$1.pem
  [[ -s "$key" && -s "$cert" ]] && return 0
  run openssl req -x509 -new -sha256 "${ec[@]}" -keyout "$key.tmp" -days "$days" \
    -subj "/O=mrmp/CN=$2" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,$3" -out "$cert.tmp"
  mv -f "$key.tmp" "$key"
  mv -f "$cert.tmp" "$cert"
}
make_ca identity_ca "mrmp identity CA" keyCertSign,cRLSign
# The permissions CA signs the documents itself (S/MIME), which OpenSSL's
# PKCS7_verify accepts only from a certificate with digitalSignature usage.
make_ca permissions_ca "mrmp permissions CA" keyCertSign,cRLSign,digitalSignature

# Signs $1 (XML) into $2 (S/MIME, text mode, as Cyclone's access control reads it).
sign() {
  run openssl smime -sign -text -in "$1" -out "$2.tmp" -signer "$out/permissions_ca.pem" \
    -inkey "$ca_dir/permissions_ca.key"
  mv -f "$2.tmp" "$2"
}

# Every domain id Cyclone's governance and permissions parsers take (0-230).
domains='<domains><id_range><min>0</min><max>230</max></id_range></domains>'

# Governance: no unauthenticated participants, join access control, read and
# write access control on every topic, and everything encrypted (RTPS
# messages, discovery, liveliness, each topic's submessages and payloads).
governance='<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      '"$domains"'
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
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
</dds>'
# Signed again only when it changed (or has no signature yet).
old_governance=
[[ -f "$out/governance.xml" ]] && old_governance=$(<"$out/governance.xml")
if [[ "$old_governance" != "$governance" || ! -s "$out/governance.p7s" ]]; then
  printf '%s\n' "$governance" >"$out/governance.xml.tmp"
  mv -f "$out/governance.xml.tmp" "$out/governance.xml"
  sign "$out/governance.xml" "$out/governance.p7s"
fi

# One <publish> or <subscribe> rule: KIND TOPIC... in the default partition
# and the workspaces' partitions (mrmp.ws.NAME; a daemon that owns every
# workspace reads mrmp.ws.*, which the expression matches too).
rule() {
  local kind=$1 t
  shift
  rule_xml+="
        <$kind><topics>"
  for t in "$@"; do rule_xml+="<topic>mrmp/$t</topic>"; done
  rule_xml+="</topics><partitions><partition></partition><partition>mrmp.ws.*</partition>"
  rule_xml+="</partitions></$kind>"
}
# The rules of each role.
declare -A rules
rule_xml=
rule publish plan request_status server_status pong
rule subscribe workspace robot_goal team_request cancel ping
rules[mrmpd]=$rule_xml
rule_xml=
rule publish workspace team_request cancel ping
rule subscribe plan request_status server_status pong
rules[operator]=$rule_xml
rule_xml=
rule publish robot_goal
rule subscribe plan request_status server_status
rules[robot]=$rule_xml

# Permissions are valid from a day back (robots' clocks drift) for as long as
# the certificates.
printf -v now '%(%s)T' -1
printf -v not_before '%(%Y-%m-%dT%H:%M:%SZ)T' $((now - 86400))
not_after=$(TZ=UTC date -d "@$((now + days * 86400))" +%Y-%m-%dT%H:%M:%SZ)

made=0
for name in "${names[@]}"; do
  r=${role[$name]}
  dir=$out/identities/$name
  [[ -d "$dir" ]] || mkdir "$dir"
  if [[ -f "$dir/role" ]]; then
    read -r had <"$dir/role" || true
    if [[ "$had" != "$r" ]]; then
      echo "$0: $dir is a '$had' identity, not $r; delete it to reissue" >&2
      exit 1
    fi
  fi
  if [[ ! -s "$dir/key.pem" || ! -s "$dir/cert.pem" ]]; then
    # Key and certificate in one go (OpenSSL 3's req -CA; a random serial).
    # X509_NAME_oneline order; the permissions name the same attributes.
    run openssl req -new -sha256 "${ec[@]}" -keyout "$dir/key.pem.tmp" \
      -subj "/O=mrmp/OU=$r/CN=$name" -CA "$out/identity_ca.pem" -CAkey "$ca_dir/identity_ca.key" \
      -days "$days" -addext "basicConstraints=critical,CA:FALSE" \
      -addext "keyUsage=critical,digitalSignature,keyAgreement" -out "$dir/cert.pem.tmp"
    mv -f "$dir/key.pem.tmp" "$dir/key.pem"
    mv -f "$dir/cert.pem.tmp" "$dir/cert.pem"
    printf '%s\n' "$r" >"$dir/role"
    made=$((made + 1))
  elif [[ ! -f "$dir/role" ]]; then
    printf '%s\n' "$r" >"$dir/role"
  fi
  # (Re)signed when missing, older than the certificate (a reissued identity)
  # or granting other rules than the role's (partitions came with sharding).
  if [[ ! -s "$dir/permissions.p7s" || ! -s "$dir/permissions.xml" ||
    "$dir/cert.pem" -nt "$dir/permissions.p7s" ||
    "$(<"$dir/permissions.xml")" != *"${rules[$r]}"* ]]; then
    printf '%s\n' '<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="mrmp-'"$r-$name"'">
      <subject_name>CN='"$name"',OU='"$r"',O=mrmp</subject_name>
      <validity><not_before>'"$not_before"'</not_before><not_after>'"$not_after"'</not_after></validity>
      <allow_rule>
        '"$domains${rules[$r]}"'
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>' >"$dir/permissions.xml"
    sign "$dir/permissions.xml" "$dir/permissions.p7s"
  fi
done
rm -f "$out/.openssl.log"

echo "mrmp security material in $out: ${#names[@]} identities ($made new)"
