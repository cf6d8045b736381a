#!/usr/bin/env bash
# Signals mid-run (docs/reliability.md): SIGINT / SIGTERM stop a run cleanly — exit 128 + signal,
# a message saying what was kept, no temporary or partial file left — and a checkpointed run
# resumed afterwards ends exactly where the uninterrupted run ends.
#   check_signals.sh GRANULAR SLIDER PACK WORKDIR
set -uo pipefail
G=$1; S=$2; PACK=$3; W=$4
HERE=$(cd "$(dirname "$0")" && pwd)
rm -rf "$W"; mkdir -p "$W"; cd "$W" || exit 2
fail() { echo "FAIL: $*"; exit 1; }
# start a command in the background; wait until FILE exists (or T seconds), then send SIG; leaves rc in $rc
signal_when() {  # signal_when SIG FILE T cmd...
  local sig=$1 file=$2 t=$3; shift 3
  "$@" > out.txt 2> err.txt &
  local pid=$! k=0
  while [ ! -e "$file" ] && [ $k -lt $((t * 20)) ] && kill -0 $pid 2>/dev/null; do sleep 0.05; k=$((k + 1)); done
  kill -0 $pid 2>/dev/null || fail "$* finished before the signal could be sent (make the run longer)"
  kill -"$sig" $pid
  wait $pid; rc=$?
}
no_leftovers() { local l; l=$(find . -name '*.tmp*' -o -name '.*.tmp*'); [ -z "$l" ] || fail "temporary files left: $l"; }

# 1. procedure D: SIGINT after the first checkpoint; the resumed run equals the uninterrupted one
"$G" shear --from "$PACK" --I 0.01 --strain 12 --json > ref.json 2>/dev/null || fail "reference shear"
signal_when INT ck.cfg.samples 60 "$G" shear --from "$PACK" --I 0.01 --strain 12 --checkpoint ck.cfg --checkpoint-every 1 --series s.csv --json
[ $rc -eq 130 ] || fail "shear: SIGINT gave exit $rc, not 130: $(cat err.txt)"
grep -q "interrupted by SIGINT: procedure D stopped at strain .* checkpoint 'ck.cfg' written" err.txt || fail "shear message: $(tail -1 err.txt)"
[ ! -e s.csv ] || fail "shear: the partial --series was renamed into place"
no_leftovers
"$G" shear --resume ck.cfg --I 0.01 --strain 12 --json > resumed.json 2>/dev/null || fail "resume after SIGINT"
for k in strain_total samples_steady mu mu_err phi phi_err z sigma22_mean; do
  a=$(grep "\"$k\":" ref.json | head -1); b=$(grep "\"$k\":" resumed.json | head -1)
  [ -n "$a" ] && [ "$a" = "$b" ] || fail "shear resumed after SIGINT differs: $a vs $b"
done
echo "ok: shear SIGINT -> exit 130, checkpoint, resumed run identical ($(grep '"mu":' ref.json | head -1))"

# 2. procedure S: SIGTERM after the first equilibrated tau; the resumed staircase has the same table
rm -f ck* out.txt err.txt
"$G" static --from "$PACK" --tau-step 0.005 --tau-limit 0.08 --table ref.csv > /dev/null 2>&1 || fail "reference static"
signal_when TERM cks.cfg.static 60 "$G" static --from "$PACK" --tau-step 0.005 --tau-limit 0.08 --checkpoint cks.cfg --table t.csv
[ $rc -eq 143 ] || fail "static: SIGTERM gave exit $rc, not 143: $(cat err.txt)"
grep -q "interrupted by SIGTERM: .*procedure S stopped at tau/P = .*--resume cks.cfg" err.txt || fail "static message: $(tail -1 err.txt)"
[ ! -e t.csv ] || fail "static: a table was written by the interrupted run"
no_leftovers
"$G" static --resume cks.cfg --tau-step 0.005 --tau-limit 0.08 --table t.csv > /dev/null 2>&1 || fail "static resume after SIGTERM"
cmp -s ref.csv t.csv || fail "static resumed after SIGTERM: the table differs from the uninterrupted run's"
echo "ok: static SIGTERM -> exit 143, resumed staircase identical ($(($(wc -l < ref.csv) - 1)) tau steps)"

# 3. procedure O: SIGINT mid-compression: no pack, no temporary
signal_when INT /nonexistent 1 "$G" prepare --N 500 --out p.cfg --lammps p.data
[ $rc -eq 130 ] || fail "prepare: SIGINT gave exit $rc: $(cat err.txt)"
grep -q "interrupted by SIGINT: procedure O stopped at step" err.txt || fail "prepare message: $(tail -1 err.txt)"
[ ! -e p.cfg ] && [ ! -e p.data ] || fail "prepare: an output was written by the interrupted run"
no_leftovers
echo "ok: prepare SIGINT -> exit 130, nothing written"

# 4. the slider: SIGTERM mid-run: no time series
signal_when TERM /nonexistent 1 "$S" --periods 100000 --timeseries ts.csv
[ $rc -eq 143 ] || fail "slider: SIGTERM gave exit $rc: $(cat err.txt)"
grep -q "slider: interrupted by SIGTERM" err.txt || fail "slider message: $(tail -1 err.txt)"
[ ! -e ts.csv ] || fail "slider: the partial time series was renamed into place"
no_leftovers
echo "ok: slider SIGTERM -> exit 143, no partial time series"

# 5. a campaign: SIGTERM to the parent stops its running task at a checkpoint; the same command resumes
PLAN=$HERE/data/campaign_tiny.toml
COST=$HERE/../docs/data/cost_table.csv
mkdir camp && cd camp || exit 2
signal_when TERM campaign_tiny/O_N64_k8400_s4.json 60 "$G" campaign "$PLAN" --jobs 1 --cost-table "$COST"
[ $rc -eq 143 ] || fail "campaign: SIGTERM gave exit $rc: $(tail -3 err.txt)"
grep -q "granular: interrupted by SIGTERM: the campaign stopped" err.txt || fail "campaign message: $(tail -1 err.txt)"
no_leftovers
"$G" campaign "$PLAN" --jobs 1 --cost-table "$COST" > /dev/null 2>&1 || fail "campaign restarted after SIGTERM"
[ "$(grep -c ',done,' campaign_tiny/summary.csv)" -eq 4 ] || fail "campaign after SIGTERM: $(cat campaign_tiny/summary.csv)"
echo "ok: campaign SIGTERM -> exit 143, restarted campaign finished all 4 runs"

# 6. a large procedure O still placing its random gas (minutes at N = 2e6) stops at once on SIGTERM
cd "$W" || exit 2
"$G" prepare --N 2000000 --out big.cfg > out.txt 2> err.txt &
pid=$!
sleep 2
kill -0 $pid 2>/dev/null || fail "prepare --N 2000000 ended within 2 s: $(tail -1 err.txt)"
t0=$(date +%s.%N)
kill -TERM $pid
wait $pid; rc=$?
t1=$(date +%s.%N)
[ $rc -eq 143 ] || fail "prepare in set-up: SIGTERM gave exit $rc: $(tail -1 err.txt)"
grep -q "interrupted by SIGTERM: procedure O stopped" err.txt || fail "prepare set-up message: $(tail -1 err.txt)"
python3 -c "import sys; sys.exit(0 if float(sys.argv[2]) - float(sys.argv[1]) < 3 else 1)" "$t0" "$t1" || fail "prepare took more than 3 s to stop after SIGTERM"
[ ! -e big.cfg ] || fail "prepare in set-up left a pack"
no_leftovers
echo "ok: prepare in set-up SIGTERM -> exit 143 within 3 s, no pack"
