# Shared by the example sweep scripts (sourced, not run): finds ofnsim and checks that the keys a
# sweep varies exist, so a sweep waiting for another module's key says so instead of failing
# run after run. OFNSIM=path/to/ofnsim overrides the binary (default: build/ofnsim).
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
ofnsim=${OFNSIM:-$root/build/ofnsim}
if [[ ! -x "$ofnsim" ]]; then
  echo "ofnsim not found at $ofnsim (build it: scripts/build.sh, or set OFNSIM)" >&2
  exit 1
fi

# require_keys BASE KEY=VALUE...: validates BASE with the overrides; exits 2 with ofnsim's
# message (file, key, what was expected) if one of them is not accepted yet.
require_keys() {
  local base=$1
  shift
  local args=()
  for kv in "$@"; do args+=(--set "$kv"); done
  if ! msg=$("$ofnsim" validate "$base" "${args[@]}" 2>&1 >/dev/null); then
    echo "this sweep cannot run yet: $msg" >&2
    exit 2
  fi
}
