#!/usr/bin/env bash
# The container's entrypoint (installed as /usr/local/bin/sylva-entrypoint): sets what Mesa
# and Sylva read from the environment, then execs `sylva "$@"` (so sylva gets SIGTERM).
#   LP_NUM_THREADS         lavapipe's render threads: the cgroup CPU quota (cpu.max, or
#                          cpu.cfs_quota_us / cpu.cfs_period_us), rounded up; else nproc
#   SYLVA_CACHE_DIR        Sylva's cache (bark tile sets in tiles/)
#   MESA_SHADER_CACHE_DIR  Mesa's shader cache
# Unless set, both live under $SYLVA_STATE_DIR (default /var/cache/sylva, a volume in the image);
# when it is not writable (a read-only root without that volume), /tmp/sylva is used, and
# when neither is, the shader cache is turned off and tiles are synthesized in memory.
set -euo pipefail

cpu_quota() {
  local max period quota
  if [ -r /sys/fs/cgroup/cpu.max ]; then
    read -r max period < /sys/fs/cgroup/cpu.max || return 1
    [ "$max" != max ] || return 1
  elif [ -r /sys/fs/cgroup/cpu/cpu.cfs_quota_us ] && [ -r /sys/fs/cgroup/cpu/cpu.cfs_period_us ]; then
    read -r quota < /sys/fs/cgroup/cpu/cpu.cfs_quota_us || return 1
    read -r period < /sys/fs/cgroup/cpu/cpu.cfs_period_us || return 1
    [ "$quota" -gt 0 ] || return 1
    max=$quota
  else
    return 1
  fi
  [ "${period:-0}" -gt 0 ] || return 1
  echo $(( (max + period - 1) / period ))
}

if [ -z "${LP_NUM_THREADS:-}" ]; then
  n=$(cpu_quota) || n=$(nproc)
  [ "$n" -ge 1 ] || n=1
  export LP_NUM_THREADS=$n
fi

writable() { mkdir -p "$1" 2>/dev/null && [ -w "$1" ]; }
state=${SYLVA_STATE_DIR:-/var/cache/sylva}
if ! writable "$state"; then
  echo "sylva-entrypoint: $state is not writable; using /tmp/sylva (mount a volume at $state to keep caches)" >&2
  state=/tmp/sylva
fi
if writable "$state"; then
  export SYLVA_CACHE_DIR=${SYLVA_CACHE_DIR:-$state}
  export MESA_SHADER_CACHE_DIR=${MESA_SHADER_CACHE_DIR:-$state/mesa}
  export MESA_SHADER_CACHE_MAX_SIZE=${MESA_SHADER_CACHE_MAX_SIZE:-128M}  # beside 256 MiB of tiles
else
  echo "sylva-entrypoint: no writable cache folder; shader cache off, bark tiles synthesized at every start" >&2
  export MESA_SHADER_CACHE_DISABLE=true
fi

exec sylva "$@"
