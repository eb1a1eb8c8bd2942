#!/usr/bin/env bash
# 150 `ragmop submit --wait` clients at once against one coordinator: every one is
# eventually served (a case id of its own, then the case's final status), waiting its
# turn within its --timeout instead of failing. With instant answers the optimizer sees
# a flat problem and the demo ends "infeasible" (exit 1, as `ragmop run` would); what
# counts here is that each client got its case through, not the answer. The workers
# answer instantly (--test-instant-answers: one real flight per case, then that answer),
# so the load is the clients, the coordinator and DDS, not 150 optimisations.
# DDS domain 195 (+ RAGMOP_TEST_DOMAIN_OFFSET).
# The clients' participants take ephemeral ports (they never discover each other), so
# the cost is 150 discoveries, not 150 x 150: on the 2-core VM, quiet, all 150 are served
# in about 27 s (load up to 23); shared with other builds, 173 to 243 s (before: 31 in 10
# minutes, load 378). It runs alone (RUN_SERIAL, tests/service/CMakeLists.txt). The
# clients' own share is small (0.33 s of CPU each at 150); the rest is the coordinator
# working through 150 x ~50 job round trips on the two 1-slot workers.
# RAGMOP_MANY_CLIENTS sets the number of clients.
# Usage: bash many_clients.sh BIN_DIR SOURCE_DIR
set -u
bin=${1:?usage: many_clients.sh BIN_DIR SOURCE_DIR}
src=${2:?usage: many_clients.sh BIN_DIR SOURCE_DIR}
n=${RAGMOP_MANY_CLIENTS:-150}
export RAGMOP_DDS_DOMAIN=$((195 + ${RAGMOP_TEST_DOMAIN_OFFSET:-0}))
work=$(mktemp -d)
pids=()
cleanup() {
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
    wait 2>/dev/null
    rm -rf "$work"
}
trap cleanup EXIT

"$bin/ragmop-coordinator" --results "$work/results" --no-http >"$work/coordinator.log" 2>&1 &
pids+=("$!")
for k in 1 2; do
    "$bin/ragmop-worker" --slots 1 --test-instant-answers --id "w$k" >"$work/worker-$k.log" 2>&1 &
    pids+=("$!")
done
for _ in $(seq 600); do
    [ "$(grep -c 'joined with' "$work/coordinator.log")" -ge 2 ] && break
    sleep 0.1
done

clients=()
for k in $(seq "$n"); do
    "$bin/ragmop" submit "$src/configs/cases/two-stage-demo.json" --wait --timeout 900 \
        >"$work/client-$k.out" 2>"$work/client-$k.err" &
    clients+=("$!")
done
ok=0
for k in "${!clients[@]}"; do
    wait "${clients[$k]}"
    rc=$?
    i=$((k + 1))
    id=$(head -n 1 "$work/client-$i.out")
    # Served: its case id, then "<id>: <final status>" (exit 0 converged, 1 otherwise).
    if [ -n "$id" ] && [ "$rc" -le 1 ] && grep -q "^$id: " "$work/client-$i.err"; then
        ok=$((ok + 1))
    else
        echo "client $i not served (exit $rc): $(tail -n 3 "$work/client-$i.err")" >&2
    fi
done
ids=$(for k in $(seq "$n"); do head -n 1 "$work/client-$k.out"; done | grep -c .)
unique=$(for k in $(seq "$n"); do head -n 1 "$work/client-$k.out"; done | grep . | sort -u | wc -l)
echo "many_clients: $ok of $n clients served, $unique distinct case ids of $ids"
[ "$ok" -eq "$n" ] && [ "$unique" -eq "$n" ] || { tail -n 20 "$work/coordinator.log" >&2; exit 1; }
