#!/usr/bin/env bash
# DDS Security material for cohelm (OMG DDS Security 1.1 as implemented by Cyclone 0.10.2):
#   security.sh init DIR [--days N] [--camera-protection ENCRYPT|SIGN|NONE]
#       an identity CA and a permissions CA, one identity (key + certificate) per role, the
#       signed governance document and one signed least-privilege permissions document per role.
#   security.sh issue DIR ROLE [--out DIR2] [--start YYYYMMDDHHMMSSZ] [--end YYYYMMDDHHMMSSZ] [--days N]
#       a fresh key and certificate for ROLE signed by DIR's identity CA (rotation; with --out the
#       role directory is written under DIR2 instead, e.g. an expired identity for a test).
#   security.sh export DIR OUT ROLE...
#       what one machine needs for ROLEs: the CA certificates (not their keys), the signed
#       governance and the ROLE directories; copy OUT to the machine (scp -r, mode kept).
#   security.sh sign DIR
#       re-signs governance.xml and every ROLE/permissions.xml after an edit (revocation of a
#       role: empty its grants, re-sign, distribute).
#   security.sh roles
#       the role names.
# Layout of DIR (private keys 0600, directories 0700, nothing here belongs in git):
#   ca/identity_ca.pem ca/identity_ca.key ca/permissions_ca.pem ca/permissions_ca.key
#   governance.xml governance.p7s
#   ROLE/cert.pem ROLE/key.pem ROLE/permissions.xml ROLE/permissions.p7s
# A machine needs ca/*.pem (not the keys), governance.p7s and the directories of the roles it runs.
set -euo pipefail
umask 077

ROLES=(vehicle_io vision control haptic_console recorder trial cohelm-topic camera_source)
ORG=cohelm
# Every topic of common/dds/topics.hpp (DESIGN.md section 3).
TOPICS=(camera/image camera/feedback camera/status vehicle/state vision/path operator/input control/command
  control/guidance control/status sim/truth mission/path trial/event)

die() { echo "security: $*" >&2; exit 2; }
subject_dn() { echo "CN=$1,O=$ORG"; }  # RFC 4514 order, as Cyclone compares it

# Least privilege from the topic table: what each role publishes and subscribes to.
publishes() {
  case "$1" in
    vehicle_io) echo "vehicle/state camera/image sim/truth mission/path" ;;
    vision) echo "vision/path camera/feedback" ;;
    camera_source) echo "camera/image camera/status" ;;  # the H.264 stream's receiver, on the surface
    control) echo "control/command control/guidance control/status" ;;
    haptic_console) echo "operator/input trial/event" ;;
    recorder) echo "" ;;
    trial) echo "trial/event" ;;
    cohelm-topic) echo "trial/event" ;;  # an operator tool: reads everything, marks events
  esac
}
subscribes() {
  case "$1" in
    vehicle_io) echo "control/command trial/event camera/feedback operator/input" ;;  # operator/input: the pilot's arm / disarm
    vision) echo "camera/image vehicle/state mission/path trial/event" ;;
    camera_source) echo "" ;;
    control) echo "operator/input vision/path vehicle/state mission/path trial/event" ;;
    haptic_console) echo "control/guidance control/status trial/event sim/truth mission/path camera/image vision/path vehicle/state" ;;
    recorder | cohelm-topic) echo "${TOPICS[*]}" ;;
    trial) echo "sim/truth vision/path control/status mission/path trial/event vehicle/state" ;;
  esac
}

is_role() { local r; for r in "${ROLES[@]}"; do [ "$r" = "$1" ] && return 0; done; return 1; }

need_openssl() { command -v openssl >/dev/null || die "openssl is not installed (Debian package openssl)"; }

make_ca() {  # DIR NAME CN
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -days "$4" \
    -keyout "$1/ca/$2.key" -out "$1/ca/$2.pem" -subj "/O=$ORG/CN=$3" 2>/dev/null
  chmod 600 "$1/ca/$2.key"
  chmod 644 "$1/ca/$2.pem"
}

# openssl ca (not x509 -req) because it takes explicit start and end dates.
issue_identity() {  # CADIR ROLE OUTDIR START END DAYS
  local cadir="$1" role="$2" out="$3" start="$4" end="$5" days="$6" tmp
  tmp="$(mktemp -d)"
  mkdir -p "$out/$role"
  chmod 700 "$out/$role"
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
    -keyout "$out/$role/key.pem" -out "$tmp/req.pem" -subj "/O=$ORG/CN=$role" 2>/dev/null
  chmod 600 "$out/$role/key.pem"
  : >"$tmp/index.txt"
  cat >"$tmp/ca.cnf" <<EOF
[ca]
default_ca = id
[id]
database = $tmp/index.txt
new_certs_dir = $tmp
serial = $tmp/serial
default_md = sha256
policy = any
unique_subject = no
copy_extensions = none
[any]
organizationName = supplied
commonName = supplied
EOF
  openssl rand -hex 16 >"$tmp/serial"
  # Valid from an hour ago: a machine whose clock is a little behind still accepts it.
  start="${start:-$(date -u -d '-1 hour' +%Y%m%d%H%M%SZ)}"
  local dates=(-startdate "$start" -days "$days")
  [ -n "$end" ] && dates=(-startdate "$start" -enddate "$end")
  openssl ca -batch -notext -config "$tmp/ca.cnf" -cert "$cadir/ca/identity_ca.pem" \
    -keyfile "$cadir/ca/identity_ca.key" -in "$tmp/req.pem" -out "$out/$role/cert.pem" "${dates[@]}" \
    >/dev/null 2>"$tmp/err" || { cat "$tmp/err" >&2; rm -rf "$tmp"; die "could not sign the certificate of $role"; }
  chmod 644 "$out/$role/cert.pem"
  rm -rf "$tmp"
}

topic_list() {  # TOPICS...
  local t
  for t in "$@"; do echo "              <topic>$t</topic>"; done
}

# Cyclone's XML parser of these documents takes no comments: the reasons live here.
# Every participant must authenticate; discovery and liveliness are encrypted; every topic's
# submessages are encrypted (metadata_protection_kind ENCRYPT: one AES-GCM over the whole
# DATA submessage, payload included, with the writer's key that only matched readers get;
# sequence numbers are inside it, so a replayed command is a duplicate). A separate payload
# encryption (data_protection_kind) would encrypt the payload a second time: measured 5-10 us
# more per round trip for nothing on our direct links, so it is NONE. camera/image as chosen
# at init (ENCRYPT by default: its measured cost is in the README). The last rule (*) covers
# renamed topics (topics.* keys); the permissions still name each topic.
write_governance() {  # DIR CAMERA_PROTECTION
  local t meta
  {
    cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
    for t in "${TOPICS[@]}" '*'; do
      meta=ENCRYPT
      [ "$t" = camera/image ] && meta="$2"
        cat <<EOF
        <topic_rule>
          <topic_expression>$t</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$meta</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
EOF
    done
    cat <<'EOF'
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  } >"$1/governance.xml"
  chmod 644 "$1/governance.xml"
}

write_permissions() {  # DIR ROLE DAYS
  local dir="$1" role="$2" days="$3" pub sub from to
  read -r -a pub <<<"$(publishes "$role")"
  read -r -a sub <<<"$(subscribes "$role")"
  from="$(date -u +%Y-%m-%dT%H:%M:%S)"
  to="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$role">
      <subject_name>$(subject_dn "$role")</subject_name>
      <validity><not_before>$from</not_before><not_after>$to</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
EOF
    if [ ${#pub[@]} -gt 0 ]; then
      echo "        <publish><topics>"
      topic_list "${pub[@]}"
      echo "        </topics></publish>"
    fi
    if [ ${#sub[@]} -gt 0 ]; then
      echo "        <subscribe><topics>"
      topic_list "${sub[@]}"
      echo "        </topics></subscribe>"
    fi
    cat <<'EOF'
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$dir/$role/permissions.xml"
  chmod 644 "$dir/$role/permissions.xml"
}

smime_sign() {  # DIR IN OUT
  openssl smime -sign -in "$2" -text -out "$3" -signer "$1/ca/permissions_ca.pem" \
    -inkey "$1/ca/permissions_ca.key" 2>/dev/null || die "could not sign $2"
  chmod 644 "$3"
}

sign_all() {  # DIR
  local r
  smime_sign "$1" "$1/governance.xml" "$1/governance.p7s"
  for r in "${ROLES[@]}"; do
    [ -f "$1/$r/permissions.xml" ] && smime_sign "$1" "$1/$r/permissions.xml" "$1/$r/permissions.p7s"
  done
  return 0
}

cmd_init() {
  local dir="" days=365 camera=ENCRYPT
  while [ $# -gt 0 ]; do
    case "$1" in
      --days) days="$2"; shift ;;
      --camera-protection) camera="$2"; shift ;;
      -*) die "init: unknown option $1" ;;
      *) dir="$1" ;;
    esac
    shift
  done
  [ -n "$dir" ] || die "usage: security init DIR [--days N]"
  [[ "$days" =~ ^[1-9][0-9]{0,4}$ ]] || die "--days must be an integer in [1, 99999]: $days"
  [ "$camera" = ENCRYPT ] || [ "$camera" = SIGN ] || [ "$camera" = NONE ] ||
    die "--camera-protection must be ENCRYPT, SIGN or NONE: $camera"
  [ -e "$dir/ca/identity_ca.key" ] && die "$dir already holds a CA; remove it first or use 'issue' to rotate a role"
  need_openssl
  mkdir -p "$dir/ca"
  chmod 700 "$dir" "$dir/ca"
  dir="$(cd "$dir" && pwd)"
  make_ca "$dir" identity_ca "cohelm identity CA" "$days"
  make_ca "$dir" permissions_ca "cohelm permissions CA" "$days"
  local r
  for r in "${ROLES[@]}"; do
    issue_identity "$dir" "$r" "$dir" "" "" "$days"
    write_permissions "$dir" "$r" "$days"
  done
  write_governance "$dir" "$camera"
  sign_all "$dir"
  echo "security: $dir: identity and permissions CAs, ${#ROLES[@]} roles (${ROLES[*]}), valid $days days"
  echo "security: keep $dir/ca/*.key off the vehicle; use it with COHELM_SECURITY_DIR=$dir or --security $dir"
}

cmd_issue() {
  local dir="" role="" out="" start="" end="" days=365
  while [ $# -gt 0 ]; do
    case "$1" in
      --out) out="$2"; shift ;;
      --start) start="$2"; shift ;;
      --end) end="$2"; shift ;;
      --days) days="$2"; shift ;;
      -*) die "issue: unknown option $1" ;;
      *) if [ -z "$dir" ]; then dir="$1"; else role="$1"; fi ;;
    esac
    shift
  done
  [ -n "$dir" ] && [ -n "$role" ] || die "usage: security issue DIR ROLE [--out DIR2] [--start T] [--end T] [--days N]"
  is_role "$role" || die "unknown role '$role' (roles: ${ROLES[*]})"
  [ -r "$dir/ca/identity_ca.key" ] || die "$dir/ca/identity_ca.key: not readable (the identity CA's key)"
  need_openssl
  dir="$(cd "$dir" && pwd)"
  out="${out:-$dir}"
  mkdir -p "$out"
  issue_identity "$dir" "$role" "$out" "$start" "$end" "$days"
  if [ "$out" != "$dir" ]; then
    cp "$dir/$role/permissions.xml" "$dir/$role/permissions.p7s" "$out/$role/"
    export_common "$dir" "$out"
  fi
  echo "security: new identity for $role in $out/$role (signed by $dir/ca/identity_ca.pem)"
}

export_common() {  # DIR OUT: the public part every machine needs
  mkdir -p "$2/ca"
  chmod 700 "$2" "$2/ca"
  cp "$1/ca/identity_ca.pem" "$1/ca/permissions_ca.pem" "$2/ca/"
  cp "$1/governance.xml" "$1/governance.p7s" "$2/"
}

cmd_export() {
  [ $# -ge 3 ] || die "usage: security export DIR OUT ROLE..."
  local dir out r
  dir="$(cd "$1" && pwd)"; out="$2"; shift 2
  for r in "$@"; do
    is_role "$r" || die "unknown role '$r' (roles: ${ROLES[*]})"
    [ -d "$dir/$r" ] || die "$dir/$r: missing"
  done
  export_common "$dir" "$out"
  for r in "$@"; do
    rm -rf "${out:?}/$r"
    cp -a "$dir/$r" "$out/$r"
  done
  echo "security: $out holds the CA certificates, the governance and roles $* (no CA key)"
}

verb="${1:-}"
[ $# -gt 0 ] && shift
case "$verb" in
  init) cmd_init "$@" ;;
  issue) cmd_issue "$@" ;;
  export) cmd_export "$@" ;;
  sign) [ $# -eq 1 ] || die "usage: security sign DIR"; need_openssl; sign_all "$(cd "$1" && pwd)" ;;
  roles) echo "${ROLES[*]}" ;;
  *) sed -n '2,21p' "$0" >&2; exit 2 ;;
esac
