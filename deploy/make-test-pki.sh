#!/usr/bin/env bash
# Makes a throwaway PKI in DIR for tests and the demo: a CA, a server certificate for
# 127.0.0.1 and localhost, a client certificate (for mutual TLS), and a second, unrelated CA
# (for "wrong CA" checks). Valid for two days; nothing here is secret or kept.
# Usage: deploy/make-test-pki.sh DIR
set -euo pipefail
dir=${1:?usage: make-test-pki.sh DIR}
mkdir -p "$dir"
cd "$dir"
key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1" 2>/dev/null; }
ca() {  # ca NAME CN
  key "$1.key"
  openssl req -x509 -new -key "$1.key" -out "$1.pem" -days 2 -subj "/CN=$2" \
    -addext basicConstraints=critical,CA:TRUE -addext keyUsage=critical,keyCertSign,cRLSign
}
leaf() {  # leaf NAME CN USAGE [SAN]
  key "$1.key"
  openssl req -new -key "$1.key" -out "$1.csr" -subj "/CN=$2"
  {
    echo "basicConstraints=CA:FALSE"
    echo "keyUsage=critical,digitalSignature"
    echo "extendedKeyUsage=$3"
    [ -n "${4:-}" ] && echo "subjectAltName=$4"
  } > "$1.ext"
  openssl x509 -req -in "$1.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -out "$1.pem" \
    -days 2 -extfile "$1.ext" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}
ca ca "conav test CA"
ca other-ca "some other CA"
leaf server localhost serverAuth "IP:127.0.0.1,DNS:localhost"
leaf client "conav test client" clientAuth
echo "make-test-pki: ca.pem server.{pem,key} client.{pem,key} other-ca.pem in $dir"
