#!/usr/bin/env bash
# Runs an installed Sylva the way its container (deploy/Dockerfile) does, without Docker:
# the image's entrypoint and command, the environment of its runtime stage, an unprivileged
# user, a read-only root (a private mount namespace) with only the cache volume writable,
# the data (PREFIX) read-only, the NVIDIA ICD of the image present (no GPU: lavapipe).
# Then: waits for /readyz, renders a frame over HTTP, reads /metrics, runs the image's
# HEALTHCHECK command, stops it with SIGTERM (exit 0) and checks the caches were written.
# Needs only the runtime packages (deploy/packages-runtime.txt) and the Debian base system.
#   deploy/smoke-test.sh PREFIX     (PREFIX from `cmake --install BUILD --prefix PREFIX`)
# Exit 0 passed, 1 failed, 77 skipped (not root).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
dockerfile=$here/Dockerfile
[ $# -eq 1 ] || { echo "usage: $0 PREFIX" >&2; exit 2; }
prefix=$(cd "$1" && pwd)
[ -x "$prefix/bin/sylva" ] || { echo "FAIL: no $prefix/bin/sylva" >&2; exit 1; }
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: the smoke test must run as root (it creates an unprivileged user and a read-only mount namespace)"
  exit 77
fi

fail() { echo "FAIL: $*" >&2; [ -f "${log:-}" ] && sed 's/^/  server: /' "$log" >&2; exit 1; }
say() { echo "smoke: $*"; }

# --- what the image does, read from the Dockerfile's runtime stage -------------------------
runtime_stage() {  # the runtime stage's instructions, continuation lines joined
  awk '/^FROM .* AS runtime/ {on = 1} on' "$dockerfile" | sed -e ':a' -e '/\\$/N; s/\\\n//; ta'
}
json_words() { sed -e 's/^.*\[//' -e 's/\].*$//' -e 's/"//g' -e 's/,/ /g'; }
read -r -a image_cmd <<< "$(runtime_stage | grep -E '^CMD ' | json_words)"
read -r -a health_cmd <<< "$(runtime_stage | grep -E '^HEALTHCHECK ' | sed 's/^.* CMD //' | json_words)"
read -r -a image_env <<< "$(runtime_stage | grep -E '^ENV ' | sed 's/^ENV //' | tr '\n' ' ')"
[ ${#image_cmd[@]} -gt 0 ] && [ ${#health_cmd[@]} -gt 0 ] && [ ${#image_env[@]} -gt 0 ] \
  || fail "cannot read CMD, HEALTHCHECK and ENV from $dockerfile"

# --- the unprivileged user, the work folder, the cache volume ------------------------------
user=sylva-smoke
id -u "$user" >/dev/null 2>&1 \
  || useradd --system --no-create-home --home-dir /nonexistent --shell /usr/sbin/nologin --user-group "$user"
uid=$(id -u "$user"); gid=$(id -g "$user")
work=$(mktemp -d "${TMPDIR:-/tmp}/sylva-smoke.XXXXXX")
chmod 0755 "$work"
state=$work/state             # the image's /var/cache/sylva volume
install -d -o "$uid" -g "$gid" -m 0750 "$state"
log=$work/server.log
pid=
cleanup() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

port=
base=$((20000 + RANDOM % 20000))
for p in $(seq "$base" $((base + 200))); do
  (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { port=$p; break; }
done
[ -n "$port" ] || fail "no free port"

# The container's environment: the image's ENV with its paths mapped onto this run.
env_run=(PATH="$prefix/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin")
for kv in "${image_env[@]}"; do
  v=${kv#*=}; v=${v//\/var\/cache\/sylva/$state}; v=${v//\/usr\/local/$prefix}
  env_run+=("${kv%%=*}=$v")
done
env_run+=(SYLVA_PORT="$port" VK_ADD_DRIVER_FILES="$here/nvidia_icd.json")
as_user=(setpriv --reuid="$uid" --regid="$gid" --clear-groups env -i "${env_run[@]}")

# The assets are read-only data for the user, whatever the mounts.
"${as_user[@]}" test -w "$prefix/share/sylva/assets" && fail "$prefix/share/sylva/assets is writable by $user"

# --- start it: read-only root, writable cache, as the user ---------------------------------
# A private mount namespace; in a chroot (where / is no mount point and cannot be made
# private) one that keeps the propagation, when no visible mount is shared (so nothing
# mounted here reaches the parent namespace).
readonly_root=yes
propagation=private
if ! unshare --mount --propagation private true 2>/dev/null; then
  propagation=unchanged
  if grep -q ' shared:' /proc/self/mountinfo || ! unshare --mount --propagation unchanged true 2>/dev/null; then
    readonly_root=no
  fi
fi
if [ $readonly_root = yes ]; then
  # shellcheck disable=SC2016
  setup='for d in /*; do
           case $d in /proc|/sys|/dev) continue ;; esac
           [ -d "$d" ] && [ ! -L "$d" ] || continue
           mount --rbind "$d" "$d" && mount -o remount,bind,ro "$d" || exit 90
         done
         mount --bind "$0" "$0" && mount -o remount,bind,rw "$0" || exit 91
         touch /tmp/.sylva-smoke-ro 2>/dev/null && exit 92
         exec "$@"'
  unshare --mount --propagation $propagation bash -c "$setup" "$state" \
    "${as_user[@]}" "$here/docker-entrypoint.sh" "${image_cmd[@]}" >"$log" 2>&1 &
else
  say "note: no mount namespace here (unshare failed): the root is not made read-only"
  "${as_user[@]}" "$here/docker-entrypoint.sh" "${image_cmd[@]}" >"$log" 2>&1 &
fi
pid=$!
t0=$(date +%s%N)

# --- a tiny HTTP/1.1 client on bash's /dev/tcp (the image has no curl) ----------------------
request() {  # METHOD PATH OUTFILE [BODY]
  local body=${4:-}
  exec 3<>"/dev/tcp/127.0.0.1/$port" || return 1
  printf '%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nAccept: image/png\r\nContent-Type: application/json\r\nContent-Length: %d\r\n\r\n%s' \
    "$1" "$2" "${#body}" "$body" >&3
  cat <&3 >"$3"
  exec 3<&-
}
status_of() { head -c 12 "$1" | cut -c10-12; }
header_of() { grep -a -i -m1 "^$2:" "$1" | sed -e 's/^[^:]*: *//' -e 's/\r$//'; }

ready=no
for _ in $(seq 1 600); do
  kill -0 "$pid" 2>/dev/null || fail "the server exited during start-up"
  if request GET /readyz "$work/readyz" 2>/dev/null && [ "$(status_of "$work/readyz")" = 200 ]; then ready=yes; break; fi
  sleep 0.2
done
[ $ready = yes ] || fail "/readyz not 200 after 120 s"
say "ready in $(( ($(date +%s%N) - t0) / 1000000 )) ms (read-only root: $readonly_root, mount propagation $propagation)"

# --- checks ---------------------------------------------------------------------------------
server_env=$(tr '\0' '\n' < "/proc/$pid/environ")
lp=$(sed -n 's/^LP_NUM_THREADS=//p' <<< "$server_env")
[ -n "$lp" ] && [ "$lp" -ge 1 ] || fail "LP_NUM_THREADS not set by the entrypoint"
[ "$(awk '/^Uid:/ {print $2}' "/proc/$pid/status")" = "$uid" ] || fail "the server does not run as $user"
say "server pid $pid as $user (uid $uid), LP_NUM_THREADS=$lp, $(grep -c . <<< "$server_env") environment variables"

scene='{"seed": 7, "forest": {"trees": 12}, "image": {"width": 1280, "height": 720}}'
for i in 1 2 3; do
  t=$(date +%s%N)
  request POST /v1/render "$work/render" "$scene" || fail "POST /v1/render: no connection"
  ms=$(( ($(date +%s%N) - t) / 1000000 ))
  [ "$(status_of "$work/render")" = 200 ] || fail "POST /v1/render: $(head -1 "$work/render")"
  say "render $i: ${ms} ms end to end; frame $(header_of "$work/render" X-Sylva-Frame-Ms) ms; $(header_of "$work/render" Server-Timing)"
done
[ "$(header_of "$work/render" Content-Type)" = image/png ] || fail "render: Content-Type $(header_of "$work/render" Content-Type)"
device=$(header_of "$work/render" X-Sylva-Device)
case "$device" in *llvmpipe*|*lavapipe*) ;; *) fail "rendered on '$device', not lavapipe (no GPU is visible here)" ;; esac
off=$(grep -abn -m1 $'^\r$' "$work/render" | cut -d: -f2)
png=$(od -An -tx1 -j $((off + 2)) -N 24 "$work/render" | tr -d ' \n')
[ "${png:0:16}" = 89504e470d0a1a0a ] || fail "the body is not a PNG ($png)"
[ "${png:32:16}" = 00000500000002d0 ] || fail "the PNG is not 1280x720 ($png)"
say "PNG 1280x720 on $device"

request GET /metrics "$work/metrics"
[ "$(status_of "$work/metrics")" = 200 ] || fail "/metrics: $(head -1 "$work/metrics")"
grep -q '^sylva_render_queue_depth ' "$work/metrics" || fail "/metrics has no sylva_render_queue_depth (the autoscaler's metric)"
request GET /healthz "$work/healthz"
[ "$(status_of "$work/healthz")" = 200 ] || fail "/healthz: $(head -1 "$work/healthz")"

"${as_user[@]}" "${health_cmd[@]}" || fail "the image's HEALTHCHECK (${health_cmd[*]}) failed on a running server"
say "HEALTHCHECK '${health_cmd[*]}' passes"

[ -n "$(ls -A "$state/tiles" 2>/dev/null)" ] || fail "no bark tiles cached in the cache volume ($state/tiles)"
rss=$(awk '/^VmHWM:/ {print $2}' "/proc/$pid/status")
say "cache volume: $(du -sk "$state" | cut -f1) KiB ($(ls "$state" | tr '\n' ' ')); peak RSS $((rss / 1024)) MiB"

# --- SIGTERM drains and exits 0; then the health check fails --------------------------------
kill -TERM "$pid"
rc=0; wait "$pid" || rc=$?
pid=
[ $rc -eq 0 ] || fail "exit status $rc after SIGTERM"
grep -q 'draining' "$log" || fail "no drain on SIGTERM"
"${as_user[@]}" "${health_cmd[@]}" 2>/dev/null && fail "the HEALTHCHECK passes with no server"
say "SIGTERM: drained, exit 0; HEALTHCHECK fails once stopped"
echo "smoke: PASS"
