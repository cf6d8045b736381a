#!/usr/bin/env bash
# A full disk is an error naming the file, never a silent exit 0 (issue "nothing lost"): each output
# of granular and slider is written onto a 64 kB tmpfs filled to the brim; the command must exit
# non-zero naming the file and "No space left on device", leave no file under the final name, and
# still print its result (the JSON) where it has one. Needs `mount -t tmpfs` (root): skipped (77)
# where the machine refuses it.
#   check_full_disk.sh GRANULAR SLIDER WORKDIR
set -uo pipefail
g="$1"; sl="$2"; w="$3"
rm -rf "$w"; mkdir -p "$w/full"
mount -t tmpfs -o size=64k tmpfs "$w/full" 2>/dev/null || { echo "check_full_disk: cannot mount a tmpfs here: skipped"; exit 77; }
trap 'umount "$w/full" 2>/dev/null' EXIT
"$g" prepare --N 64 --seed 4 --out "$w/p.cfg" > /dev/null 2>&1 || { echo "prepare of the input pack failed"; exit 1; }
fill() { rm -f "$w/full/"*; dd if=/dev/zero of="$w/full/fill" bs=1k count=64 2>/dev/null; sync; }
fails=0
expect() {  # name output-file json(yes/no) command...
  local name="$1" out="$2" wantjson="$3"; shift 3
  fill
  "$@" > "$w/stdout" 2> "$w/stderr"; local rc=$?
  local msg; msg=$(tail -c 600 "$w/stderr" | tr '\n' ' ')
  if [ $rc -eq 0 ]; then echo "FAIL $name: exit 0 on a full disk"; fails=$((fails + 1)); return; fi
  if ! grep -q "$(basename "$out")" "$w/stderr" || ! grep -q "No space left on device" "$w/stderr"; then
    echo "FAIL $name: exit $rc but the message does not name the file and the cause: $msg"; fails=$((fails + 1)); return; fi
  if [ -e "$out" ]; then echo "FAIL $name: a partial $out is left"; fails=$((fails + 1)); return; fi
  if [ "$wantjson" = yes ] && ! python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$w/stdout" 2>/dev/null; then
    echo "FAIL $name: the result (JSON on stdout) was lost"; fails=$((fails + 1)); return; fi
  echo "ok   $name: exit $rc, $(grep -o "[^:]*$(basename "$out")[^;]*" "$w/stderr" | head -1)"
}
f="$w/full"
expect "shear --series" "$f/s.csv" yes "$g" shear --from "$w/p.cfg" --I 0.1 --strain 0.2 --series "$f/s.csv" --json
expect "shear --out" "$f/o.cfg" yes "$g" shear --from "$w/p.cfg" --I 0.1 --strain 0.2 --out "$f/o.cfg" --json
expect "analyze --contacts" "$f/c.csv" yes "$g" analyze "$w/p.cfg" --contacts "$f/c.csv" --json
expect "analyze --grains" "$f/g.csv" yes "$g" analyze "$w/p.cfg" --grains "$f/g.csv" --json
expect "static --table" "$f/t.csv" yes "$g" static --from "$w/p.cfg" --tau-step 0.1 --tau-limit 0.2 --table "$f/t.csv" --json
expect "prepare --out" "$f/p.cfg" yes "$g" prepare --N 64 --seed 4 --out "$f/p.cfg" --json
expect "prepare --lammps" "$f/p.data" yes "$g" prepare --N 64 --seed 4 --lammps "$f/p.data" --json
expect "prepare --xyz" "$f/p.xyz" yes "$g" prepare --N 64 --seed 4 --xyz "$f/p.xyz" --json
expect "sweep --out" "$f/sw.csv" no "$g" sweep --from "$w/p.cfg" --I 0.1 --strain 0.2 --out "$f/sw.csv"
expect "slider --sweep-out" "$f/sw.csv" yes "$sl" --profile sine --sweep-I log:1e-2:1e-1:2 --sweep-out "$f/sw.csv" --json
expect "slider --timeseries" "$f/t.csv" yes "$sl" --profile sine --I 1e-2 --timeseries "$f/t.csv" --json
[ $fails -eq 0 ] || { echo "$fails of the full-disk cases failed"; exit 1; }
echo "check_full_disk: every output on a full disk is an error naming the file, the result kept"
