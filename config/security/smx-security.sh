#!/usr/bin/env bash
# DDS Security for a scenario: a certificate authority, an identity (key and certificate) per process
# group plus "monitor", and the governance and permissions documents derived from the scenario
# (`smx security documents`), signed by the CA. Then `smx run --secure DIR scenario.yaml`.
#   config/security/smx-security.sh <scenario.yaml> <DIR> [--identity NAME ...]
# The CA (DIR/ca.pem, DIR/ca.key) and the identities' keys are kept when they exist; documents and
# certificates are made again. Needs openssl.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 <scenario.yaml> <DIR> [--identity NAME ...]" >&2; exit 2; }
scenario=$1
dir=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
smx=${SMX:-$here/../../build/bin/smx}
command -v openssl >/dev/null || { echo "smx-security: openssl not found (apt-get install openssl)" >&2; exit 2; }

"$smx" security documents "$scenario" --out "$dir" "$@"
cd "$dir"
quiet() { "$@" > openssl.log 2>&1 || { cat openssl.log >&2; echo "smx-security: failed: $*" >&2; exit 1; }; }
if [ ! -f ca.pem ]; then
  quiet openssl ecparam -name prime256v1 -genkey -noout -out ca.key
  quiet openssl req -x509 -new -key ca.key -sha256 -days 3650 -subj "/C=DE/O=smx/CN=smx CA" -out ca.pem
fi
quiet openssl smime -sign -in governance.xml -text -out governance.p7s -signer ca.pem -inkey ca.key
while read -r id; do
  d=identities/$id
  [ -f "$d/key.pem" ] || quiet openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem"
  quiet openssl req -new -key "$d/key.pem" -subj "/C=DE/O=smx/CN=$id" -out "$d/cert.csr"
  quiet openssl x509 -req -in "$d/cert.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -days 3650 -sha256 -out "$d/cert.pem"
  quiet openssl smime -sign -in "$d/permissions.xml" -text -out "$d/permissions.p7s" -signer ca.pem -inkey ca.key
done < identities.txt
rm -f openssl.log
echo "smx-security: $(wc -l < identities.txt) identities in $dir, signed by $dir/ca.pem"
