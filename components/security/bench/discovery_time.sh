#!/usr/bin/env bash
# Time from starting a publisher to the first sample at an already running subscriber, with
# and without DDS Security, per vendor: process start, discovery, (secured) authentication
# handshake and key exchange, matching, first delivery. Plain and secured runs alternate.
#   components/security/bench/discovery_time.sh [RUNS] [DOMAIN]     (defaults 5, 33)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
peer=$root/build/tests/dds_peer
runs=${1:-5}
domain=${2:-33}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$root/build/bin/saviour" keystore create "$work/ks" >/dev/null
"$root/build/bin/saviour" keystore add "$work/ks" /robot1/navigation /robot2/navigation >/dev/null

now_ms() { date +%s%3N; }
one_run() {  # vendor secured -> prints milliseconds
  local vendor=$1 secured=$2 sec_sub=() sec_pub=()
  if [ "$secured" = 1 ]; then
    sec_sub=(--keystore "$work/ks" --enclave /robot2/navigation)
    sec_pub=(--keystore "$work/ks" --enclave /robot1/navigation)
  fi
  "$peer" sub --topic /robot1/status --qos events --expect 1 --timeout 60 --dds "$vendor" \
    --domain "$domain" "${sec_sub[@]}" >"$work/sub.out" 2>/dev/null &
  local sub=$!
  until grep -q subscribed "$work/sub.out" 2>/dev/null; do sleep 0.01; done
  local t0
  t0=$(now_ms)
  "$peer" pub --topic /robot1/status --qos events --count 1 --linger 5 --wait-subscribers 1 \
    --dds "$vendor" --domain "$domain" "${sec_pub[@]}" >/dev/null 2>&1 &
  local pub=$!
  until grep -q "first sample" "$work/sub.out" 2>/dev/null; do sleep 0.005; done
  local t1
  t1=$(now_ms)
  wait "$sub" || true
  kill "$pub" 2>/dev/null || true
  wait "$pub" 2>/dev/null || true
  echo $((t1 - t0))
}
for vendor in fastdds cyclonedds; do
  plain=() secured=()
  for ((i = 0; i < runs; i++)); do
    plain+=("$(one_run "$vendor" 0)")
    secured+=("$(one_run "$vendor" 1)")
  done
  median() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
  mp=$(median "${plain[@]}")
  ms=$(median "${secured[@]}")
  echo "$vendor: plain ${plain[*]} ms (median $mp), secured ${secured[*]} ms (median $ms), ratio $(awk -v a="$ms" -v b="$mp" 'BEGIN {printf "%.2f", a / b}')"
done
