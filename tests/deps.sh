#!/usr/bin/env bash
# Install the Debian packages the project needs when they are missing.
#   tests/deps.sh "pkg pkg ..." "pkg-without-recommends ..."
# Idempotent: with everything present it only asks dpkg-query (well under a second).
# As root it runs apt-get; otherwise it prints the exact line to run and fails.
set -u
want=($1)
norec=($2)
if ! command -v dpkg-query >/dev/null 2>&1; then
    echo "deps: not a Debian system; install the equivalents of: ${want[*]} ${norec[*]}" >&2
    exit 0
fi
missing() {   # one dpkg-query for all of them
    local ok
    ok=$(dpkg-query -W -f='${Package} ${Status}\n' "$@" 2>/dev/null | awk '/ ok installed$/{print $1}')
    local out=()
    for p in "$@"; do
        grep -qx -- "$p" <<<"$ok" || out+=("$p")
    done
    echo "${out[@]:-}"
}
m1=$(missing "${want[@]}")
m2=$( [ ${#norec[@]} -gt 0 ] && missing "${norec[@]}" || true)
[ -z "$m1" ] && [ -z "$m2" ] && exit 0
if [ "$(id -u)" != 0 ]; then
    echo "deps: missing Debian packages. Run as root:" >&2
    [ -n "$m1" ] && echo "  apt-get install -y $m1" >&2
    [ -n "$m2" ] && echo "  apt-get install -y --no-install-recommends $m2" >&2
    exit 1
fi
echo "deps: installing ${m1} ${m2}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -q >/dev/null || { echo "deps: apt-get update failed" >&2; exit 1; }
if [ -n "$m1" ]; then apt-get install -y -q $m1 >/dev/null || { echo "deps: apt-get install $m1 failed" >&2; exit 1; }; fi
if [ -n "$m2" ]; then apt-get install -y -q --no-install-recommends $m2 >/dev/null || { echo "deps: apt-get install $m2 failed" >&2; exit 1; }; fi
exit 0
