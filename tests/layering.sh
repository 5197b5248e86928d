#!/usr/bin/env bash
# The wire by side: nothing under proto/ or clients/ includes the server's session layer (or
# anything built on it), and no client executable links it. Run by ctest (conav_layering,
# label unit) with the build folder as its argument; prints each offence and fails on any.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
server_side='server/(session|convert|service|store|recording|http|app)/'
status=0
if hits=$(cd "$top" && grep -rnE "#include \"$server_side" proto clients); then
  echo "layering: proto/ and clients/ must not include the server's side:"
  echo "$hits"
  status=1
fi
clients=(conav-station conav-robot conav-ctl conav-mock conav-load conav-relay conav-sim-haptic
         conav-sim-robot)
for exe in "${clients[@]}"; do
  # The executable's link step in build.ninja, and the libraries it links.
  libs=$(awk -v exe="bin/$exe" '
    $1 == "build" && $2 == exe":" { found = 1; print; next }
    found && /^build / { exit }
    found && /LINK_LIBRARIES/ { print; exit }' "$build/build.ninja")
  if [ -z "$libs" ]; then
    echo "layering: no link step for $exe in $build/build.ninja"
    status=1
  elif grep -qE 'libconav_(session|server_convert|service|store|recording|http)\.a' <<< "$libs"; then
    echo "layering: $exe links the server's side: $(grep -oE 'libconav_(session|server_convert|service|store|recording|http)\.a' <<< "$libs" | sort -u | tr '\n' ' ')"
    status=1
  fi
done
[ "$status" = 0 ] && echo "layering: proto/ and clients/ include nothing of the server's side; ${#clients[@]} client executables link none of it"
exit "$status"
