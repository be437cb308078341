#!/bin/sh
# submit.sh - runs a motornet campaign as a SLURM job array of N shards (docs/CLUSTER.md):
# checks the job, freezes a copy of it in DIR, writes DIR/motornet.sbatch from
# motornet-array.sbatch and submits it with sbatch. Resubmitting into the same DIR resumes.
set -u
usage() {
    cat <<USAGE
usage: tools/slurm/submit.sh JOB.yaml --shards N [--partition P] [--time T] [--cpus C]
                             [--dir DIR] [--copy-interval S] [--dry-run] [-- SBATCH_ARGS...]

  --shards N         array tasks, one shard each (required; N <= realizations per point
                     balances best: motornet validate JOB --shards N shows the estimate)
  --partition P      sbatch --partition (default: the cluster's default)
  --time T           sbatch --time per task, e.g. 2:00:00 (default: the partition's)
  --cpus C           --cpus-per-task, = OMP_NUM_THREADS of each task (default 1)
  --dir DIR          where job.yaml, the script, logs/ and shard_I.db go
                     (default ./motornet_NAME, NAME the campaign's)
  --copy-interval S  copy each shard back every S seconds (default 600)
  --dry-run          write DIR/motornet.sbatch and print it and the sbatch command only
  MOTORNET=PATH      the motornet binary (default: motornet on PATH, else build/motornet)
USAGE
}
die() { echo "submit.sh: $*" >&2; exit 2; }
job= shards= partition= time= cpus=1 dir= interval=600 dry=0
while [ $# -gt 0 ]; do
    case $1 in
    --shards) shards=${2-}; shift ;;
    --partition) partition=${2-}; shift ;;
    --time) time=${2-}; shift ;;
    --cpus) cpus=${2-}; shift ;;
    --dir) dir=${2-}; shift ;;
    --copy-interval) interval=${2-}; shift ;;
    --dry-run) dry=1 ;;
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
name=$(echo "$report" | sed -n "s/^campaign '\(.*\)', seed .*/\1/p")
[ -n "$dir" ] || dir=$(pwd)/motornet_$name
mkdir -p "$dir/logs" || die "cannot create $dir"
dir=$(cd "$dir" && pwd)
case $dir in *[\ \'\"\\\$\`]*) die "$dir: a directory without spaces or quotes, please" ;; esac
# the job is frozen in DIR: every task, requeue and resubmission runs the same file
if [ -f "$dir/job.yaml" ] && ! cmp -s "$job" "$dir/job.yaml"; then
    die "$dir holds another job file (job.yaml): use another --dir, or remove it"
fi
cp "$job" "$dir/job.yaml"
if [ -f "$dir/nshards" ] && [ "$(cat "$dir/nshards")" != "$shards" ]; then
    die "$dir holds shards of a $(cat "$dir/nshards")-way partition: use --shards $(cat "$dir/nshards") or another --dir"
fi
echo "$shards" >"$dir/nshards"

opts=""
[ -n "$partition" ] && opts="#SBATCH --partition=$partition"
[ -n "$time" ] && opts="$opts${opts:+
}#SBATCH --time=$time"
NAME="motornet-$name" NSHARDS=$shards CPUS=$cpus DIR=$dir MOTORNET=$MOTORNET SIGNAL_S=120 \
COPY_INTERVAL=$interval SBATCH_OPTIONS=$opts awk '
    BEGIN { n = split("NAME NSHARDS CPUS DIR MOTORNET SIGNAL_S COPY_INTERVAL SBATCH_OPTIONS", k, " ") }
    {
        for (i = 1; i <= n; i++) {
            key = "{{" k[i] "}}"; out = ""
            while ((p = index($0, key)) > 0) {
                out = out substr($0, 1, p - 1) ENVIRON[k[i]]; $0 = substr($0, p + length(key))
            }
            $0 = out $0
        }
        print
    }' "$here/motornet-array.sbatch" >"$dir/motornet.sbatch" || die "cannot write $dir/motornet.sbatch"

echo "wrote $dir/motornet.sbatch"
if [ $dry = 1 ]; then
    cat "$dir/motornet.sbatch"
    echo "dry run: sbatch --parsable $* $dir/motornet.sbatch"
    exit 0
fi
command -v sbatch >/dev/null || die "no sbatch on PATH (is this a SLURM login node?)"
id=$(sbatch --parsable "$@" "$dir/motornet.sbatch") || die "sbatch failed"
id=${id%%;*}
echo "$id" >>"$dir/jobids"
echo "submitted job array $id: $shards tasks"
echo "watch:  squeue -j $id      (logs in $dir/logs/)"
echo "merge:  $MOTORNET merge $dir/campaign.db $dir/shard_*.db   (any time; again when more are done)"
echo "resume: the same command again (finished shards return at once)"
