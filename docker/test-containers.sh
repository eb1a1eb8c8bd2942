#!/usr/bin/env bash
# docker/test-containers.sh [SOURCE_DIR]: the container path of the README, run as a user
# would, with podman (runc, cgroupfs) and podman-compose 1.0.3:
#   1. the debian:bookworm base image, made with debootstrap from apt's own Debian mirror
#      and `podman import` when it is missing (no image registry is needed);
#   2. docker/Dockerfile built, its build stage tagged too (its layers and its ccache mount
#      are the build cache; untagged images of earlier builds are pruned after it: a
#      rerun rebuilds nothing, a source change recompiles only what changed);
#   3. docker/compose.yaml up with one coordinator and three workers on the compose
#      file's own internal network (made here, removed at the end: no host interface);
#   4. the two-stage demo and the demo-grid study submitted from inside the coordinator
#      container with the README's commands (no --dds-config: CYCLONEDDS_URI from the
#      compose file), their answers compared with `ragmop run` / `ragmop study` in the
#      same image, bit for bit;
#   5. three more workers started live (`podman-compose run -d worker`: podman-compose
#      1.0.3 cannot `up --scale`), the study submitted again, and each new worker seen
#      with jobs done;
#   6. a coordinator and a worker container with --network host (the multi-host pool's
#      way, README "Scaling"), here on loopback: the demo submitted in the coordinator's;
#   7. everything removed (containers, network, volume; the images stay as the cache).
# Exit 0 on success, 1 on a failure, 77 (CTest skip) only when podman cannot run here.
set -euo pipefail

SRC=$(cd "${1:-$(dirname "$0")/..}" && pwd)
PROJECT=${RAGMOP_CONTAINER_PROJECT:-ragmop-test}
BASE=debian:bookworm
IMAGE=ragmop:local
WORK=$(mktemp -d /tmp/ragmop-containers.XXXXXX)
T0=$(date +%s)

say() { echo "test-containers [$(( $(date +%s) - T0 )) s]: $*"; }
fail() { say "FAIL: $*"; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }

# This test's podman configuration (the system's is left alone): runc and the cgroupfs
# cgroup manager (no systemd here), events to a file, and ulimits no higher than this
# shell's: podman's defaults (nofile and nproc raised to their maximum) make runc fail
# with "error setting rlimit ... operation not permitted" where raising them is
# forbidden, as on the VM this was written on.
cat > "$WORK/containers.conf" <<EOF
[containers]
default_ulimits = ["nofile=$(ulimit -Hn):$(ulimit -Hn)", "nproc=4096:4096"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
EOF
export CONTAINERS_CONF="$WORK/containers.conf"

for tool in podman podman-compose debootstrap python3; do
  command -v "$tool" >/dev/null || skip "$tool not found (docker/install-deps.sh installs it); container test skipped"
done
podman info >"$WORK/podman-info.txt" 2>&1 || skip "podman cannot run here: $(tail -n 3 "$WORK/podman-info.txt")"

compose() { podman-compose -p "$PROJECT" -f "$SRC/docker/compose.yaml" "$@"; }
# `podman-compose exec` as the README has it; -T: no terminal (stdin is not one here).
in_coordinator() { compose exec -T coordinator "$@"; }

remove_project() {
  set +e
  compose down -v >"$WORK/down.log" 2>&1
  # `run -d` containers and anything `down` left: everything labelled with the project.
  podman ps -aq --filter "label=io.podman.compose.project=$PROJECT" | xargs -r podman rm -f >/dev/null 2>&1
  podman network rm -f "${PROJECT}_ragmop" >/dev/null 2>&1
  podman volume rm -f "${PROJECT}_results" >/dev/null 2>&1
  set -e
}
cleanup() { remove_project; rm -rf "$WORK"; }
trap cleanup EXIT

# ---- 1. base image ----
if ! podman image exists "$BASE"; then
  mirror=$(sed -n 's/^URIs: *\([^ ]*\).*/\1/p' /etc/apt/sources.list.d/*.sources 2>/dev/null | grep -m1 '/debian$' || true)
  [ -n "$mirror" ] || mirror=$(awk '$1 == "deb" && $2 ~ /\/debian\/?$/ { print $2; exit }' /etc/apt/sources.list 2>/dev/null || true)
  [ -n "$mirror" ] || fail "no Debian mirror found in /etc/apt/sources.list{,.d} for debootstrap"
  say "making $BASE with debootstrap --variant=minbase bookworm from $mirror"
  debootstrap --variant=minbase bookworm "$WORK/rootfs" "$mirror" >"$WORK/debootstrap.log" 2>&1 \
    || fail "debootstrap failed: $(tail -n 5 "$WORK/debootstrap.log")"
  rm -rf "$WORK"/rootfs/var/cache/apt/archives/*.deb "$WORK"/rootfs/var/lib/apt/lists/*
  tar -C "$WORK/rootfs" -c . | podman import --change 'CMD ["bash"]' - "$BASE" >/dev/null
  rm -rf "$WORK/rootfs"
fi
say "base image $BASE: $(podman image inspect -f '{{.Size}}' "$BASE") bytes"

# ---- 2. the image ----
say "building $IMAGE from docker/Dockerfile (cached layers and ccache mount)"
b0=$(date +%s)
# Untagged images are what builds of earlier sources left (each a build stage and a
# runtime image): without pruning they pile up run after run until the disk is full.
# Pruned before the build (so a full disk from earlier runs does not fail this one) and
# after it (what this build replaced).
podman image prune -f >"$WORK/prune.log" 2>&1 || true
avail_mb=$(df -Pm /var/lib/containers 2>/dev/null | awk 'NR == 2 { print $4 }' || true)
say "free space for podman's storage: ${avail_mb:-unknown} MB"
# The build stage is tagged too ($IMAGE-build), so its layers (the compilers' install
# above all) are an image's, not dangling: the prunes remove only what earlier
# builds of other sources left, and the next build still finds its cache.
podman_build() {
  podman build -f "$SRC/docker/Dockerfile" --ignorefile "$SRC/docker/Dockerfile.dockerignore" \
    --layers "$@" "$SRC" >>"$WORK/build.log" 2>&1 \
    || { tail -n 40 "$WORK/build.log"; fail "podman build $* failed (free space before the build: ${avail_mb:-unknown} MB)"; }
}
podman_build --target build -t "$IMAGE-build"
podman_build -t "$IMAGE"
grep -E 'Hits|Misses' "$WORK/build.log" | sed 's/^/  ccache: /' || true
say "image built in $(( $(date +%s) - b0 )) s: $(podman image inspect -f '{{.Size}}' "$IMAGE") bytes"
podman image prune -f >>"$WORK/prune.log" 2>&1 || true
say "stale images removed: $(grep -c . "$WORK/prune.log" || true)"
for forbidden in cc1plus g++ chromium cmake; do
  if podman run --rm "$IMAGE" sh -c "command -v $forbidden || find / -xdev -name $forbidden -type f 2>/dev/null | head -n 1" \
      | grep -q .; then
    fail "the runtime image holds $forbidden (it must hold only the programs and their libraries)"
  fi
done

# ---- 3. one coordinator, three workers ----
remove_project   # what an interrupted earlier run left
say "compose up: coordinator and 3 workers on the internal network ${PROJECT}_ragmop"
RAGMOP_WORKERS=3 compose up -d >"$WORK/up.log" 2>&1 || { cat "$WORK/up.log"; fail "podman-compose up failed"; }
[ "$(podman network inspect -f '{{.Internal}}' "${PROJECT}_ragmop")" = true ] || fail "the compose network is not internal"

# Waits until `ragmop workers` (in the coordinator container) lists N workers.
wait_workers() {
  local n=$1 end=$(( $(date +%s) + 90 )) listing
  while [ "$(date +%s)" -lt "$end" ]; do
    listing=$(in_coordinator ragmop workers 2>&1 || true)
    if grep -q "^$n workers" <<<"$listing"; then echo "$listing"; return 0; fi
    sleep 2
  done
  echo "$listing"
  podman ps -a --filter "label=io.podman.compose.project=$PROJECT"
  podman logs "${PROJECT}_coordinator_1" 2>&1 | tail -n 20
  fail "no $n workers listed within 90 s"
}
wait_workers 3 >"$WORK/workers-3.txt"
say "3 workers joined"

# ---- 4. the README's commands, against the embedded answers of the same image ----
# compare.py GOT WANT: summaries (status, payoff, parameters, constraints) identical, or
# for a study folder every row (but wall_time_s) and every member's summary.
cat > "$WORK/compare.py" <<'EOF'
import json, os, sys
def load(p):
    with open(p) as f: return json.load(f)
def same_summary(g, w, what):
    for k in ("status", "payoff", "parameters", "constraints"):
        if g[k] != w[k]: sys.exit(f"{what}: {k} differs: {g[k]!r} != {w[k]!r}")
got, want = sys.argv[1], sys.argv[2]
if os.path.exists(os.path.join(want, "study.json")):
    g, w = load(os.path.join(got, "study.json")), load(os.path.join(want, "study.json"))
    if len(g["cases"]) != len(w["cases"]): sys.exit("study: different numbers of cases")
    for a, b in zip(g["cases"], w["cases"]):
        a.pop("wall_time_s", None); b.pop("wall_time_s", None)
        if a != b: sys.exit(f"study row differs: {a} != {b}")
        c = b["case"]
        same_summary(load(os.path.join(got, c, "summary.json")), load(os.path.join(want, c, "summary.json")), c)
    print(f"study: {len(w['cases'])} cases identical")
else:
    same_summary(load(os.path.join(got, "summary.json")), load(os.path.join(want, "summary.json")), got)
    print("case: identical")
EOF
fetch() { podman cp "${PROJECT}_coordinator_1:$1" "$WORK/$2"; }

say "submitting the two-stage demo (README command)"
in_coordinator ragmop submit /src/configs/cases/two-stage-demo.json --wait --out /results/demo \
  >"$WORK/submit-demo.log" 2>&1 || true
in_coordinator ragmop run /src/configs/cases/two-stage-demo.json --out /results/embedded-demo --quiet \
  >"$WORK/run-demo.log" 2>&1 || true
fetch /results/demo demo && fetch /results/embedded-demo embedded-demo \
  || { cat "$WORK/submit-demo.log"; fail "the demo's outputs are missing"; }
python3 "$WORK/compare.py" "$WORK/demo" "$WORK/embedded-demo" || { cat "$WORK/submit-demo.log"; fail "demo differs from embedded"; }

say "submitting the demo-grid study"
in_coordinator ragmop submit /src/configs/studies/demo-grid.json --wait --out /results/study \
  >"$WORK/submit-study.log" 2>&1 || true
in_coordinator ragmop study /src/configs/studies/demo-grid.json --out /results/embedded-study \
  >"$WORK/run-study.log" 2>&1 || true
fetch /results/study study && fetch /results/embedded-study embedded-study \
  || { cat "$WORK/submit-study.log"; fail "the study's outputs are missing"; }
python3 "$WORK/compare.py" "$WORK/study" "$WORK/embedded-study" || fail "study differs from embedded"

# ---- 5. three more workers, live ----
say "starting 3 more workers live"
new_hosts=()
for k in 4 5 6; do
  compose run -d --name "${PROJECT}_worker_extra_$k" worker >>"$WORK/scale.log" 2>&1 \
    || { cat "$WORK/scale.log"; fail "podman-compose run -d worker failed"; }
  new_hosts+=("$(podman inspect -f '{{.Config.Hostname}}' "${PROJECT}_worker_extra_$k")")
done
wait_workers 6 >"$WORK/workers-6.txt"
say "6 workers joined; submitting the study again"
in_coordinator ragmop submit /src/configs/studies/demo-grid.json --wait --out /results/study-6 \
  >"$WORK/submit-study-6.log" 2>&1 || true
fetch /results/study-6 study-6 || { cat "$WORK/submit-study-6.log"; fail "the second study's outputs are missing"; }
python3 "$WORK/compare.py" "$WORK/study-6" "$WORK/embedded-study" || fail "study on 6 workers differs from embedded"
listing=$(in_coordinator ragmop workers)
echo "$listing"
for h in "${new_hosts[@]}"; do
  jobs=$(awk -v h="$h" '$2 == h { print $6 }' <<<"$listing")
  [ -n "$jobs" ] && [ "$jobs" -gt 0 ] || fail "new worker on host $h did no job"
done
say "the 3 new workers did jobs"

# ---- 6. --network host: the multi-host pool's containers (README "Scaling") ----
# A coordinator and a worker container on the host's network, as on machines of a real
# pool; here with the loopback configuration (the only multi-host setting this one
# machine allows without leaving 127.0.0.1), a DDS domain of this test's own and no live
# view (the host's port 8470 may be taken). The demo submitted in the coordinator's
# container with `podman exec`, as README "Scaling" does.
domain=$(( 199 + ${RAGMOP_TEST_DOMAIN_OFFSET:-0} ))
host_net=(--network host -e CYCLONEDDS_URI=file:///src/configs/dds/loopback.xml -e RAGMOP_DDS_DOMAIN=$domain
          --label "io.podman.compose.project=$PROJECT")
say "--network host: a coordinator and a worker container on loopback, DDS domain $domain"
podman run -d --name "${PROJECT}_host_coordinator" "${host_net[@]}" "$IMAGE" \
  ragmop-coordinator --results /tmp/results --no-http >/dev/null
podman run -d --name "${PROJECT}_host_worker" "${host_net[@]}" "$IMAGE" ragmop-worker --slots 2 >/dev/null
podman exec "${PROJECT}_host_coordinator" ragmop submit /src/configs/cases/two-stage-demo.json --wait \
  --out /tmp/results/host-demo >"$WORK/host-submit.log" 2>&1 || true
podman cp "${PROJECT}_host_coordinator:/tmp/results/host-demo" "$WORK/host-demo" 2>/dev/null || true
python3 "$WORK/compare.py" "$WORK/host-demo" "$WORK/embedded-demo" \
  || { cat "$WORK/host-submit.log"; podman logs "${PROJECT}_host_coordinator" | tail -n 20; fail "--network host demo differs"; }

# ---- 7. tear down ----
remove_project
say "PASS (containers, network and volume removed)"
