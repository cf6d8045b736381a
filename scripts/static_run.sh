# Sourced by calibrate_static.sh and static_engine_check.sh: the command line of one resumable
# procedure-S run, for `xargs bash -c`. A run with a checkpoint (written after every equilibrated tau)
# resumes there; a fresh one starts from PACK, first running PREPARE if PACK is missing and PREPARE is
# given. A finished run's OUT.tmp becomes OUT.json and its checkpoint files go.
#   static_run_cmd GRANULAR PACK CHECKPOINT "OPTIONS" OUT [PREPARE]
static_run_cmd() {
  local g="$1" p="$2" ck="$3" opts="$4" out="$5" prep="${6:-}"
  local fresh="$g static --from $p --checkpoint $ck $opts > $out.tmp 2> $out.log"
  [ -n "$prep" ] && fresh="{ [ -s $p ] || $prep; } && $fresh"
  printf '%s' "if [ -s $ck.static ]; then $g static --resume $ck $opts > $out.tmp 2>> $out.log; else $fresh; fi \
&& mv $out.tmp $out.json && rm -f $ck $ck.static $ck.at_max"
}
