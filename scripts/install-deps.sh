#!/usr/bin/env bash
# Install the Debian packages listed in the given files that are not installed yet.
# Idempotent; quick (one dpkg-query) when everything is present.
set -euo pipefail
want=$(grep -hv '^\s*#' "$@" | grep -v '^\s*$' | sort -u)
missing=()
for p in $want; do
  [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" = 'install ok installed' ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "deps: installing ${missing[*]}"
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
