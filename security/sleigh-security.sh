#!/usr/bin/env bash
# sleigh-security.sh: the DDS Security material of a sleigh project, made with Debian's openssl.
#
#   sleigh-security.sh init PROJECT [--domains MIN-MAX] [--days N]
#       the project CA (identity CA and permissions CA in one), the signed governance document
#       and an empty certificate revocation list
#   sleigh-security.sh add PROJECT NAME ROLE [--days N] [--start YYYYMMDDHHMMSSZ --end YYYYMMDDHHMMSSZ]
#       a key, a certificate and a signed permissions document for NAME in ROLE (observer,
#       operator, admin or server); everything NAME needs lands in PROJECT/identities/NAME/
#   sleigh-security.sh revoke PROJECT NAME
#       revokes NAME's certificate and copies the new CRL into every identity directory
#   sleigh-security.sh list PROJECT
#
# An identity directory is what `sleighd --security DIR`, `sleighctl --security DIR` and
# ClientOptions::security_dir take: ca.pem, cert.pem, key.pem, governance.p7s, permissions.p7s,
# crl.pem. The roles, the file layout and what is protected: security/README.md.
set -euo pipefail

die() { echo "sleigh-security: error: $*" >&2; exit 2; }
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

# The topics each role may publish and subscribe (security/README.md has the table).
readers_observer="sleigh/state sleigh/clock sleigh/instances sleigh/events sleigh/servers sleigh/controller"
writers_observer=""
readers_operator="$readers_observer sleigh/reply"
writers_operator="sleigh/torque sleigh/goal sleigh/request"
readers_admin="$readers_operator"
writers_admin="$writers_operator sleigh/admin"
readers_server="sleigh/request sleigh/admin sleigh/torque sleigh/goal sleigh/instances sleigh/servers"
writers_server="sleigh/state sleigh/clock sleigh/instances sleigh/events sleigh/servers sleigh/controller sleigh/reply"

ca_config() {  # ca_config PROJECT: openssl's CA configuration of the project
  cat <<EOF
[ ca ]
default_ca = sleigh_ca
[ sleigh_ca ]
dir = $1/ca
database = \$dir/index.txt
new_certs_dir = \$dir/issued
certificate = \$dir/ca_cert.pem
private_key = \$dir/ca_key.pem
serial = \$dir/serial
crlnumber = \$dir/crlnumber
default_md = sha256
default_days = 365
default_crl_days = 365
policy = policy_any
unique_subject = no
x509_extensions = identity_ext
[ policy_any ]
organizationName = supplied
organizationalUnitName = supplied
commonName = supplied
[ identity_ext ]
basicConstraints = CA:FALSE
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF
}

sign() {  # sign PROJECT IN OUT: S/MIME clear-signed by the project CA (what Cyclone verifies)
  openssl smime -sign -in "$2" -text -out "$3" -signer "$1/ca/ca_cert.pem" -inkey "$1/ca/ca_key.pem"
}

topics_xml() {  # topics_xml "t1 t2": <topic> elements
  local t
  for t in $1; do printf '          <topic>%s</topic>\n' "$t"; done
}

iso_date() {  # iso_date "Dec 17 18:00:00 2026 GMT" -> 2026-12-17T18:00:00
  date -u -d "$1" +%Y-%m-%dT%H:%M:%S
}

cmd_init() {
  local project="$1"; shift
  local domains="0-230" days=3650
  while [ $# -gt 0 ]; do
    case "$1" in
      --domains) domains="$2"; shift 2 ;;
      --days) days="$2"; shift 2 ;;
      *) die "init: unknown option '$1'" ;;
    esac
  done
  [[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains must be MIN-MAX"
  local dmin="${BASH_REMATCH[1]}" dmax="${BASH_REMATCH[2]}"
  [ -e "$project/ca/ca_key.pem" ] && die "$project already has a CA; remove it to start over"
  mkdir -p "$project/ca/issued" "$project/identities"
  project="$(cd "$project" && pwd)"
  umask 077
  : > "$project/ca/index.txt"
  echo 1000 > "$project/ca/serial"
  echo 1000 > "$project/ca/crlnumber"
  ca_config "$project" > "$project/ca/openssl.cnf"
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days "$days" \
    -keyout "$project/ca/ca_key.pem" -out "$project/ca/ca_cert.pem" \
    -subj "/O=sleigh/OU=ca/CN=sleigh project CA" 2>/dev/null
  umask 022
  chmod 644 "$project/ca/ca_cert.pem"
  cat > "$project/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- sleigh's governance (OMG DDS Security 1.1): only authenticated participants join domains
     $dmin-$dmax; discovery, liveliness and every sleigh topic's data encrypted; every RTPS
     message signed (a datagram from outside the project is dropped); reads and writes checked
     against each participant's signed permissions. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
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
EOF
  sign "$project" "$project/governance.xml" "$project/governance.p7s"
  echo "$dmin-$dmax" > "$project/domains"
  openssl ca -config "$project/ca/openssl.cnf" -gencrl -out "$project/crl.pem" 2>/dev/null
  echo "project CA:   $project/ca/ca_cert.pem (its key ca/ca_key.pem never leaves this machine)"
  echo "governance:   $project/governance.p7s (domains $dmin-$dmax)"
  echo "next:         $0 add $project NAME observer|operator|admin|server"
}

cmd_add() {
  local project="$1" name="$2" role="$3"; shift 3
  local days=365 start="" end=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --days) days="$2"; shift 2 ;;
      --start) start="$2"; shift 2 ;;
      --end) end="$2"; shift 2 ;;
      *) die "add: unknown option '$1'" ;;
    esac
  done
  [ -f "$project/ca/ca_key.pem" ] || die "$project has no CA: run '$0 init $project' first"
  project="$(cd "$project" && pwd)"
  [[ "$name" =~ ^[A-Za-z0-9_.-]+$ ]] || die "NAME must be letters, digits, '_', '.', '-'"
  local readers writers
  case "$role" in
    observer|operator|admin|server) ;;
    *) die "ROLE must be observer, operator, admin or server" ;;
  esac
  readers="readers_$role"; writers="writers_$role"
  local dir="$project/identities/$name"
  [ -e "$dir/cert.pem" ] && die "$name already has a certificate (revoke it and remove $dir first)"
  mkdir -p "$dir"
  local dates=(-days "$days")
  [ -n "$start" ] && [ -n "$end" ] && dates=(-startdate "$start" -enddate "$end")
  (umask 077; openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes \
    -keyout "$dir/key.pem" -out "$dir/cert.csr" -subj "/O=sleigh/OU=$role/CN=$name" 2>/dev/null)
  openssl ca -batch -config "$project/ca/openssl.cnf" "${dates[@]}" -notext \
    -in "$dir/cert.csr" -out "$dir/cert.pem" 2>/dev/null || die "openssl ca refused to sign $name"
  rm -f "$dir/cert.csr"
  local subject not_before not_after
  subject="$(openssl x509 -noout -subject -nameopt RFC2253 -in "$dir/cert.pem" | sed 's/^subject=//')"
  not_before="$(iso_date "$(openssl x509 -noout -startdate -in "$dir/cert.pem" | sed 's/^notBefore=//')")"
  not_after="$(iso_date "$(openssl x509 -noout -enddate -in "$dir/cert.pem" | sed 's/^notAfter=//')")"
  local domains dmin dmax
  domains="$(cat "$project/domains")"; dmin="${domains%-*}"; dmax="${domains#*-}"
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- sleigh permissions of $name, role $role, valid as long as its certificate. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${name}_${role}">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
EOF
    if [ -n "${!writers}" ]; then
      echo "        <publish><topics>"; topics_xml "${!writers}"
      echo "        </topics><partitions><partition>*</partition></partitions></publish>"
    fi
    echo "        <subscribe><topics>"; topics_xml "${!readers}"
    echo "        </topics><partitions><partition>*</partition></partitions></subscribe>"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "$dir/permissions.xml"
  sign "$project" "$dir/permissions.xml" "$dir/permissions.p7s"
  cp "$project/ca/ca_cert.pem" "$dir/ca.pem"
  cp "$project/governance.p7s" "$project/crl.pem" "$dir/"
  echo "$role" > "$dir/role"
  echo "$name ($role, valid $not_before .. $not_after UTC): $dir"
  echo "  give that directory to $name (key.pem is secret) and run e.g. sleighctl --security $dir list"
}

cmd_revoke() {
  local project="$1" name="$2"
  project="$(cd "$project" && pwd)"
  local dir="$project/identities/$name"
  [ -f "$dir/cert.pem" ] || die "no identity '$name' in $project"
  openssl ca -config "$project/ca/openssl.cnf" -revoke "$dir/cert.pem" 2>/dev/null || die "openssl ca could not revoke $name"
  openssl ca -config "$project/ca/openssl.cnf" -gencrl -out "$project/crl.pem" 2>/dev/null
  local d
  for d in "$project"/identities/*/; do cp "$project/crl.pem" "$d/crl.pem"; done
  echo "revoked $name; the new $project/crl.pem is in every identity directory here:"
  echo "  copy it to every participant's directory elsewhere; they refuse $name from their next start"
}

cmd_list() {
  local project="$1" d
  for d in "$project"/identities/*/; do
    [ -f "$d/cert.pem" ] || continue
    printf '%-16s %-9s %s\n' "$(basename "$d")" "$(cat "$d/role")" \
      "$(openssl x509 -noout -enddate -in "$d/cert.pem" | sed 's/^notAfter=/until /')"
  done
}

[ $# -ge 2 ] || usage
command -v openssl > /dev/null || die "openssl not found (apt-get install openssl)"
cmd="$1"; shift
case "$cmd" in
  init) cmd_init "$@" ;;
  add) [ $# -ge 3 ] || usage; cmd_add "$@" ;;
  revoke) [ $# -eq 2 ] || usage; cmd_revoke "$@" ;;
  list) cmd_list "$@" ;;
  *) usage ;;
esac
