#!/usr/bin/env bash
# Deployment (docs/telemetry.md, "Transports and domain"): the loopback profile
# (config/dds/loopback.xml) is discovered by a peer restricted to 127.0.0.1, which a robot on
# the default transports is not (on a host with an external address), and all its traffic
# stays on 127.0.0.1 (a packet capture); the state stream ends with the run's final state
# (done, stopped); a second `ddmr run` with a robot id already on the domain refuses to start
# (exit 2), or with telemetry.duplicate_robot_id: warn starts and warns.
# Usage: deployment_test.sh DDMR SOURCE_DIR
set -uo pipefail
ddmr=$1
src=$2
domain=$((30 + $$ % 20))  # this test's range: docs/testing.md, "DDS domains"
source "$src/tests/support/shell_test.sh"
echo "domain $domain"
lo=$src/config/dds/loopback.xml
cfg() {  # cfg ROBOT_ID SLOW(0|1) EXTRA_TELEMETRY_LINES > FILE
  local slow=""
  [ "$2" = 1 ] && slow='s/^  kind: limited$/  kind: limited\n  v_max_m_s: 0.05/'
  sed -e "${slow:-s/^\$//}" \
      -e "s|^run:$|telemetry:\n  domain_id: $domain\n  robot_id: $1$3\nrun:|" "$src/tests/data/short-run.yaml"
}

# 1. Loopback only: a localhost-only peer (ddmr monitor on the same profile) reads the
#    robot; every packet is 127.0.0.1 to 127.0.0.1.
cfg lo1 0 "\n  profile_file: $lo" >"$work/lo.yaml"
grep -q "profile_file: $lo" "$work/lo.yaml" || fail "tests/data/short-run.yaml changed shape"
command -v tcpdump >/dev/null || fail "tcpdump is missing (scripts/install-deps installs it)"
# Only this domain's ports (RTPS: 7400 + 250 domain + 0..249): other tests run beside this one;
# not DNS (port 53), whose queries from other programs may take an ephemeral port in the range
# (CI, 2026-12-21: one query of 192.0.2.2 to its resolver 10.255.255.53 failed this test).
ports="$((7400 + 250 * domain))-$((7400 + 250 * domain + 249))"
tcpdump -Z root -i any --immediate-mode -U -w "$work/lo.pcap" "udp portrange $ports and not port 53" >"$work/tcpdump.log" 2>&1 & cap=$!
bg_pids+=($cap)
wait_until 20 grep -q "listening on" "$work/tcpdump.log" || fail "tcpdump did not start"
"$ddmr" monitor --domain $domain --profile "$lo" --robot lo1 --timeout 30 >"$work/lo_mon.txt" 2>&1 & mon=$!
bg_pids+=($mon)
"$ddmr" run --config "$work/lo.yaml" --quiet >"$work/lo.log" 2>"$work/lo.err" || fail "the loopback run failed"
wait_until 30 grep -q "state=done" "$work/lo_mon.txt" || fail "the monitor never saw state=done: $(tail -3 "$work/lo_mon.txt")"
kill -INT $mon; wait $mon
kill -INT $cap; wait $cap
n=$(grep -c "^state robot=lo1 " "$work/lo_mon.txt")
[ "$n" -ge 100 ] || fail "a localhost-only peer got only $n samples of the loopback robot"
[ "$(grep '^state ' "$work/lo_mon.txt" | tail -1 | sed -E 's/.* state=//')" = done ] ||
  fail "the last state sample is not the final state: $(grep '^state ' "$work/lo_mon.txt" | tail -1)"
tcpdump -nn -r "$work/lo.pcap" 2>/dev/null | grep -o "IP [0-9.]* > [0-9.]*" |
  sed -E 's/\.[0-9]+( |$)/\1/g' | sort | uniq -c >"$work/addresses.txt"
grep -q " IP 127.0.0.1 > 127.0.0.1$" "$work/addresses.txt" || fail "no loopback traffic captured"
grep -v " IP 127.0.0.1 > 127.0.0.1$" "$work/addresses.txt" &&
  fail "the loopback profile sent to other addresses: $(cat "$work/addresses.txt")"
echo "ok: a localhost-only peer read $n samples ending with state=done; all traffic: $(cat "$work/addresses.txt")"

# 2. The default transports advertise the external address only: a localhost-only peer
#    never discovers such a robot (only meaningful with an external address).
if ip -4 -o addr show scope global 2>/dev/null | grep -q inet; then
  cfg def1 1 "" >"$work/def.yaml"
  "$ddmr" run --config "$work/def.yaml" --quiet >"$work/def.log" 2>&1 & run=$!; bg_pids+=($run)
  "$ddmr" monitor --domain $domain --profile "$lo" --robot def1 --count 1 --timeout 8 \
    >"$work/def_mon.txt" 2>&1 && fail "a localhost-only peer discovered a robot on the default transports"
  grep -q "(0 writers matched)" "$work/def_mon.txt" || fail "def: $(cat "$work/def_mon.txt")"
  kill -INT $run; wait $run
  echo "ok: on the default transports a localhost-only peer matched nothing (the gap the profile closes)"
fi

# 3. Duplicate robot id; the final state of a stopped run.
cfg dup 1 "" >"$work/dup.yaml"
cfg dup 1 "\n  duplicate_robot_id: warn" >"$work/dupwarn.yaml"
"$ddmr" monitor --domain $domain --robot dup --timeout 60 >"$work/dup_mon.txt" 2>&1 & mon=$!; bg_pids+=($mon)
"$ddmr" run --config "$work/dup.yaml" --quiet --csv "$work/dup.csv" >"$work/dup.log" 2>"$work/dup.err" & run=$!
bg_pids+=($run)
wait_until 60 rows_at_least "$work/dup.csv" 50 || fail "the first robot did not start"
"$ddmr" run --config "$work/dup.yaml" --quiet >"$work/dup2.log" 2>"$work/dup2.err"; rc=$?
[ $rc -eq 2 ] || fail "a second robot with the same id exited $rc, expected 2"
grep -q "^ddmr run: error: robot id 'dup' is already on DDS domain $domain: another robot publishes it" \
  "$work/dup2.err" || fail "dup2: $(cat "$work/dup2.err")"
grep -q "tracking started\|^result" "$work/dup2.log" && fail "the second robot ran"
"$ddmr" run --config "$work/dupwarn.yaml" --quiet --csv "$work/dup3.csv" >"$work/dup3.log" 2>"$work/dup3.err" & run3=$!
bg_pids+=($run3)
wait_until 30 grep -q "^ddmr run: WARNING: robot id 'dup' is already on DDS domain $domain" "$work/dup3.err" ||
  fail "no warning: $(cat "$work/dup3.err")"
wait_until 60 rows_at_least "$work/dup3.csv" 20 || fail "the warned robot did not start"
kill -INT $run3; wait $run3
kill -INT $run; wait $run
wait_until 30 grep -q "state=stopped" "$work/dup_mon.txt" || fail "the monitor never saw state=stopped"
kill -INT $mon; wait $mon
echo "ok: a second robot 'dup' refused: $(cat "$work/dup2.err"); with warn it ran; the stopped run's last state: stopped"

# 4. Two robots with one id started at the same moment: exactly one keeps the id and the other
#    refuses (exit 2), saying why. Each sees the other's claim, or (a loaded host: one look
#    ended before the other's claim arrived) the other's keeping event; the lower GUID keeps
#    the id and both say so naming the other. Or one look saw the other robot already running
#    (its keeping event or states): "already on DDS domain". Never both run.
cfg twin 1 "" >"$work/twin.yaml"
"$ddmr" run --config "$work/twin.yaml" --quiet >"$work/twin1.log" 2>"$work/twin1.err" & t1=$!
"$ddmr" run --config "$work/twin.yaml" --quiet >"$work/twin2.log" 2>"$work/twin2.err" & t2=$!
bg_pids+=($t1 $t2)
pids=(0 $t1 $t2)
refused() { grep -qE "this robot refuses|is already on DDS domain" "$work/twin$1.err"; }
# The loser ends within its look; then the winner is stopped.
wait_until 60 eval 'refused 1 || refused 2' ||
  fail "neither twin refused the id: $(cat "$work/twin1.err" "$work/twin2.err")"
if refused 1; then loser=1; else loser=2; fi
winner=$((3 - loser))
wait ${pids[$loser]}; rc=$?
[ $rc -eq 2 ] || fail "the twin that lost exited $rc, expected 2"
how="it saw the other past its look"
if grep -q "whose GUID is lower: it keeps the id and this robot refuses" "$work/twin$loser.err"; then
  how=$(grep -oE "was claimed at the same moment" "$work/twin$loser.err" | head -1)
  wait_until 30 grep -q "whose GUID is higher: this robot keeps the id and that one refuses" \
    "$work/twin$winner.err" || fail "the twin that kept the id did not say so: $(cat "$work/twin$winner.err")"
elif grep -q "which kept it first: it keeps the id and this robot refuses" "$work/twin$loser.err"; then
  how=$(grep -oE "was kept [0-9.]+ ms before this robot" "$work/twin$loser.err" | head -1)
fi
kill -0 ${pids[$winner]} 2>/dev/null || fail "both twins ended: $(cat "$work/twin$winner.err")"
! refused $winner || fail "both twins refused: $(cat "$work/twin1.err" "$work/twin2.err")"
kill -INT ${pids[$winner]} 2>/dev/null
wait ${pids[$winner]}; rc=$?
[ $rc -eq 130 ] || [ $rc -eq 0 ] || fail "the twin that kept the id exited $rc"
echo "ok: two robots 'twin' at the same moment: twin $winner kept the id, twin $loser refused (exit 2; $how)"
echo "1 passed, 0 failed"
