#!/bin/sh
# submit.sh - runs a motornet campaign as a SLURM job array of N shards (docs/CLUSTER.md):
# checks the job, freezes a copy of it in DIR, writes DIR/motornet.sbatch from
# motornet-array.sbatch and submits it with sbatch. Resubmitting into the same DIR resumes:
# only the shards not complete are submitted, and never while a job of DIR is still queued
# or running. --dry-run prints the script and writes nothing.
set -u
command_line="$0 $*"
usage() {
    cat <<USAGE
usage: tools/slurm/submit.sh JOB.yaml --shards N [--partition P] [--time T] [--cpus C]
                             [--dir DIR] [--copy-interval S] [--grow] [--dry-run]
                             [-- SBATCH_ARGS...]

  --shards N         array tasks, one shard each (required; N <= realizations per point
                     balances best: motornet validate JOB --shards N shows the estimate)
  --partition P      sbatch --partition (default: the cluster's default)
  --time T           sbatch --time per task, e.g. 2:00:00 (default: the partition's)
  --cpus C           --cpus-per-task, = OMP_NUM_THREADS of each task (default 1)
  --dir DIR          where job.yaml, the script, logs/ and shard_I.db go
                     (default ./motornet_NAME, NAME the campaign's)
  --copy-interval S  copy each shard back every S seconds (default 600)
  --grow             JOB.yaml is a grown job of the campaign in DIR (more values or
                     realizations, same name and seed): it replaces DIR/job.yaml and every
                     shard runs again from what it holds
  --dry-run          print the script and the sbatch command; write nothing
  MOTORNET=PATH      the motornet binary (default: motornet on PATH, else build/motornet)
USAGE
}
die() { echo "submit.sh: $*" >&2; exit 2; }
job= shards= partition= time= cpus=1 dir= interval=600 dry=0 grow=0
while [ $# -gt 0 ]; do
    case $1 in
    --shards) shards=${2-}; shift ;;
    --partition) partition=${2-}; shift ;;
    --time) time=${2-}; shift ;;
    --cpus) cpus=${2-}; shift ;;
    --dir) dir=${2-}; shift ;;
    --copy-interval) interval=${2-}; shift ;;
    --dry-run) dry=1 ;;
    --grow) grow=1 ;;
    -h | --help) usage; exit 0 ;;
    --) shift; break ;;
    -*) usage >&2; die "unknown option '$1'" ;;
    *) [ -z "$job" ] || die "one job file only (got '$job' and '$1')"; job=$1 ;;
    esac
    shift
done
[ -n "$job" ] || { usage >&2; exit 2; }
[ -f "$job" ] || die "$job: no such file"
case $shards in '' | *[!0-9]* | 0*) die "--shards needs a positive integer, got '$shards'" ;; esac
case $cpus in '' | *[!0-9]* | 0*) die "--cpus needs a positive integer, got '$cpus'" ;; esac
case $interval in '' | *[!0-9]* | 0*) die "--copy-interval needs a positive integer, got '$interval'" ;; esac

here=$(cd "$(dirname "$0")" && pwd)
if [ -z "${MOTORNET:-}" ]; then
    MOTORNET=$(command -v motornet || echo "$here/../../build/motornet")
fi
[ -x "$MOTORNET" ] || die "no motornet binary at '$MOTORNET' (set MOTORNET)"
MOTORNET=$(cd "$(dirname "$MOTORNET")" && pwd)/$(basename "$MOTORNET")

# the whole job checked, and the estimate per shard
report=$("$MOTORNET" validate "$job" --shards "$shards" --threads "$cpus") || exit 2
echo "$report" | grep -v '^  shard '
echo "$report" | grep -q '^warning: .* get no realization' &&
    die "--shards $shards leaves shards without a realization (see the warning): use fewer"
name=$(echo "$report" | sed -n "s/^campaign '\(.*\)', seed .*/\1/p")
adaptive=0
echo "$report" | grep -q '(adaptive: ' && adaptive=1
[ -n "$dir" ] || dir=$(pwd)/motornet_$name
case $dir in /*) ;; *) dir=$(pwd)/$dir ;; esac
case $dir in *[\ \'\"\\\$\`]*) die "$dir: a directory without spaces or quotes, please" ;; esac
# the job is frozen in DIR: every task, requeue and resubmission runs the same file
if [ -f "$dir/job.yaml" ] && ! cmp -s "$job" "$dir/job.yaml" && [ $grow = 0 ]; then
    die "$dir holds another job file (job.yaml): use another --dir, or --grow for a grown job of the same campaign"
fi
if [ -f "$dir/nshards" ] && [ "$(cat "$dir/nshards")" != "$shards" ]; then
    die "$dir holds shards of a $(cat "$dir/nshards")-way partition: use --shards $(cat "$dir/nshards") or another --dir"
fi
# one live submission per DIR: two arrays would run the same shards into the same files
if [ -s "$dir/jobids" ] && command -v squeue >/dev/null; then
    for j in $(cat "$dir/jobids"); do # one at a time: squeue refuses a list with a purged id
        live=$(squeue -h -o '%i %T' -j "$j" 2>/dev/null | head -1)
        [ -z "$live" ] || die "$dir has job $j still queued or running ($live): wait for it, or scancel $j first"
    done
fi
# a resubmission runs only the shards not complete (an adaptive campaign's rounds: all)
array=1-$shards
if [ $adaptive = 0 ] && [ $grow = 0 ] && [ -f "$dir/nshards" ]; then
    array=
    for i in $(seq 1 "$shards"); do
        case $(cat "$dir/logs/shard_$i.status" 2>/dev/null) in 0 | 3) ;; *) array=$array${array:+,}$i ;; esac
    done
    if [ -z "$array" ]; then
        echo "every shard in $dir is complete: nothing to submit"
        echo "merge:  $MOTORNET merge --rollback-journal $dir/campaign.db $dir/shard_*.db"
        exit 0
    fi
fi

opts=""
[ -n "$partition" ] && opts="#SBATCH --partition=$partition"
[ -n "$time" ] && opts="$opts${opts:+
}#SBATCH --time=$time"
script() {
    NAME="motornet-$name" NSHARDS=$shards CPUS=$cpus DIR=$dir MOTORNET=$MOTORNET SIGNAL_S=120 \
    COPY_INTERVAL=$interval SBATCH_OPTIONS=$opts ADAPTIVE=$adaptive \
    RESUME="$(echo "$command_line" | sed 's/ --grow//; s/ --dry-run//' | tr -d '"$`\\') (the same submit.sh command, from the same directory)" awk '
        BEGIN { n = split("NAME NSHARDS CPUS DIR MOTORNET SIGNAL_S COPY_INTERVAL SBATCH_OPTIONS ADAPTIVE RESUME", k, " ") }
        {
            for (i = 1; i <= n; i++) {
                key = "{{" k[i] "}}"; out = ""
                while ((p = index($0, key)) > 0) {
                    out = out substr($0, 1, p - 1) ENVIRON[k[i]]; $0 = substr($0, p + length(key))
                }
                $0 = out $0
            }
            print
        }' "$here/motornet-array.sbatch"
}
if [ $dry = 1 ]; then
    script
    echo "dry run (nothing written): sbatch --parsable --array=$array $* $dir/motornet.sbatch"
    exit 0
fi

mkdir -p "$dir/logs" || die "cannot create $dir"
cp "$job" "$dir/job.yaml"
echo "$shards" >"$dir/nshards"
[ $grow = 1 ] && rm -f "$dir"/logs/shard_*.status # every shard has new realizations to run
script >"$dir/motornet.sbatch" || die "cannot write $dir/motornet.sbatch"
echo "wrote $dir/motornet.sbatch"
command -v sbatch >/dev/null || die "no sbatch on PATH (is this a SLURM login node?)"
id=$(sbatch --parsable --array="$array" "$@" "$dir/motornet.sbatch") || die "sbatch failed"
id=${id%%;*}
echo "$id" >>"$dir/jobids"
echo "submitted job array $id: tasks $array of $shards"
echo "watch:  squeue -j $id      (logs in $dir/logs/)"
echo "merge:  $MOTORNET merge --rollback-journal $dir/campaign.db $dir/shard_*.db   (any time; again when more are done)"
echo "resume: the same command again (only the shards not complete are submitted)"
