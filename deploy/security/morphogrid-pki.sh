#!/usr/bin/env bash
# The certificates and signed documents of a secured morphogrid cluster
# (docs/security.md), made with openssl:
#
#   morphogrid-pki.sh init PKI [--days N]
#       a new cluster CA (PKI/ca/ca.pem, PKI/ca/ca.key: keep the key off the
#       cluster) and the governance signed by it (PKI/governance.p7s, from
#       deploy/security/governance.xml or $MG_GOVERNANCE).
#   morphogrid-pki.sh identity PKI ROLE NAME [--days N]
#       an identity: PKI/identities/NAME/, the directory every command takes
#       as --security (or MORPHOGRID_SECURITY). ROLE is coordinator, worker,
#       submitter or observer (deploy/security/permissions/ROLE.xml); for a
#       worker, NAME is also the worker's --name. Run again to rotate it: a
#       new key and certificate replace the old ones.
#   morphogrid-pki.sh sign-governance PKI
#       sign PKI/governance.xml again after editing it, and copy the result
#       into every identity.
#
# Keys are EC P-256; certificates and permissions are valid for --days
# (default 365) from now. NAME: 1-64 characters of [A-Za-z0-9._-] (it is
# part of a certificate subject and of a DDS partition pattern).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
die() { echo "morphogrid-pki.sh: $*" >&2; exit 2; }

days_arg() {  # [--days N] -> N
  local days=365
  while (($#)); do
    case "$1" in
      --days) [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]{0,4}$ ]] || die "--days: a whole number of days, 1-99999"
              days="$2"; shift 2 ;;
      *) die "unknown argument: $1" ;;
    esac
  done
  echo "$days"
}

sign() {  # PKI IN OUT: S/MIME-sign IN with the CA (what DDS Security verifies)
  openssl smime -sign -in "$2" -text -out "$3" -signer "$1/ca/ca.pem" -inkey "$1/ca/ca.key" 2>/dev/null \
    || die "cannot sign $2 with $1/ca"
}

cmd_init() {
  local pki="$1"; shift
  local days; days="$(days_arg "$@")"
  [[ -e "$pki/ca/ca.key" ]] && die "$pki/ca/ca.key exists: this PKI is made already"
  mkdir -p "$pki/ca" "$pki/identities"
  chmod 700 "$pki/ca"
  openssl ecparam -name prime256v1 -genkey -noout -out "$pki/ca/ca.key" 2>/dev/null
  chmod 600 "$pki/ca/ca.key"
  openssl req -x509 -new -key "$pki/ca/ca.key" -sha256 -days "$days" -subj "/O=morphogrid/CN=morphogrid cluster CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$pki/ca/ca.pem" 2>/dev/null
  cp "${MG_GOVERNANCE:-$here/governance.xml}" "$pki/governance.xml"
  sign "$pki" "$pki/governance.xml" "$pki/governance.p7s"
  echo "$pki: CA and governance made; add identities with: $0 identity $pki ROLE NAME"
}

cmd_identity() {
  (($# >= 3)) || die "identity PKI ROLE NAME [--days N]"
  local pki="$1" role="$2" name="$3"; shift 3
  local days; days="$(days_arg "$@")"
  [[ -f "$pki/ca/ca.key" ]] || die "$pki/ca/ca.key: no CA here (run init first)"
  local template="$here/permissions/$role.xml"
  [[ -f "$template" ]] || die "ROLE: one of coordinator, worker, submitter, observer; got '$role'"
  [[ "$name" =~ ^[A-Za-z0-9._-]{1,64}$ ]] || die "NAME: 1-64 characters of [A-Za-z0-9._-]; got '$name'"
  local dir="$pki/identities/$name" tmp
  tmp="$(mktemp -d "$pki/identities/.$name.XXXXXX")"
  trap 'rm -rf "$tmp"' EXIT
  openssl ecparam -name prime256v1 -genkey -noout -out "$tmp/identity_key.pem" 2>/dev/null
  chmod 600 "$tmp/identity_key.pem"
  openssl req -new -key "$tmp/identity_key.pem" -subj "/O=morphogrid/OU=$role/CN=$name" -out "$tmp/identity.csr" 2>/dev/null
  openssl x509 -req -in "$tmp/identity.csr" -CA "$pki/ca/ca.pem" -CAkey "$pki/ca/ca.key" -CAcreateserial \
    -CAserial "$pki/ca/serial" -sha256 -days "$days" -out "$tmp/identity.pem" 2>/dev/null
  rm "$tmp/identity.csr"
  local not_before not_after
  not_before="$(date -u +%Y-%m-%dT%H:%M:%S)"
  not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
  sed -e "s|@SUBJECT@|CN=$name,OU=$role,O=morphogrid|" -e "s|@NAME@|$name|g" \
      -e "s|@NOT_BEFORE@|$not_before|" -e "s|@NOT_AFTER@|$not_after|" "$template" >"$tmp/permissions.xml"
  sign "$pki" "$tmp/permissions.xml" "$tmp/permissions.p7s"
  cp "$pki/ca/ca.pem" "$tmp/identity_ca.pem"
  cp "$pki/ca/ca.pem" "$tmp/permissions_ca.pem"
  cp "$pki/governance.p7s" "$tmp/governance.p7s"
  echo "$role" >"$tmp/role"
  echo "$name" >"$tmp/name"
  rm -rf "$dir"
  mv "$tmp" "$dir"
  trap - EXIT
  echo "$dir: $role identity '$name', valid $days days"
}

cmd_sign_governance() {
  local pki="$1"
  [[ -f "$pki/governance.xml" && -f "$pki/ca/ca.key" ]] || die "$pki: no governance.xml or CA here"
  sign "$pki" "$pki/governance.xml" "$pki/governance.p7s"
  for d in "$pki"/identities/*/; do
    [[ -d "$d" ]] && cp "$pki/governance.p7s" "$d/governance.p7s"
  done
  echo "$pki: governance signed and copied into every identity"
}

(($# >= 2)) || die "usage: init PKI [--days N] | identity PKI ROLE NAME [--days N] | sign-governance PKI"
command -v openssl >/dev/null || die "openssl is not installed (Debian: apt-get install openssl)"
sub="$1"; shift
case "$sub" in
  init) cmd_init "$@" ;;
  identity) cmd_identity "$@" ;;
  sign-governance) cmd_sign_governance "$@" ;;
  *) die "unknown command '$sub' (init, identity, sign-governance)" ;;
esac
