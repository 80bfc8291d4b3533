#!/usr/bin/env bash
# The Fast DDS library nadc links was built with DDS-Security: the builtin PKI-DH,
# Access-Permissions and AES-GCM-GMAC plugins are in it and it links OpenSSL. (No DDS here.)
source "$(dirname "$0")/../support/lib.sh"

lib=$(ldd "$probe" | awk '/libfastrtps\.so/ {print $3}')
echo "nadc-test-probe links $lib"
[ -f "$lib" ] || { echo "FAIL  libfastrtps not found via ldd $probe"; exit 1; }
symbols=$(nm -D --defined-only "$lib" | c++filt)
check_symbol() { # PATTERN DESCRIPTION
  if grep -q -E "$1" <<<"$symbols"; then
    pass "$2"
    echo "      $(grep -E -m1 "$1" <<<"$symbols" | cut -c1-160)"
  else
    failed "$2: no symbol /$1/ in $lib"
  fi
}
check_symbol 'security::PKIDH::validate_local_identity' "authentication plugin builtin.PKI-DH is compiled in"
check_symbol 'security::Permissions::validate_local_permissions' \
  "access control plugin builtin.Access-Permissions is compiled in"
check_symbol 'security::AESGCMGMAC::AESGCMGMAC\(\)' "crypto plugin builtin.AES-GCM-GMAC is compiled in"
deps=$(ldd "$lib") # captured first: `ldd | grep -q` can fail by SIGPIPE under pipefail
if grep -q 'libssl\.so' <<<"$deps" && grep -q 'libcrypto\.so' <<<"$deps"; then
  pass "$lib links OpenSSL: $(awk '/libssl\.so/ {print $1}' <<<"$deps")"
else
  failed "$lib does not link OpenSSL"
fi
config=$(find /usr/include /usr/local/include -path '*fastrtps/config.h' 2>/dev/null | head -1)
if [ -n "$config" ] && grep -q -E '^#define HAVE_SECURITY 1' "$config"; then
  pass "headers were configured with HAVE_SECURITY 1 ($config)"
else
  failed "HAVE_SECURITY is not 1 in ${config:-fastrtps/config.h (not found)}"
fi
finish
