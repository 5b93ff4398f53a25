#!/usr/bin/env bash
# peel-mpi's failures: a bad value in the last rank's share (NPY, read by
# record range; text and ascii PLY, read by line-aligned byte range) stops every rank with exit 1
# and peel's message, and a spill folder that one rank cannot use (MPMD: that
# rank alone gets another --tmp: a missing folder, and as root a full 1 MB
# tmpfs) does too; no output is left behind. A rank killed mid-run makes
# mpirun fail and leaves nothing behind.
# usage: faults.sh PEEL PEEL_MPI MPIEXEC WORKDIR
set -uo pipefail
peel=$1 peel_mpi=$2 mpiexec=$3 work=$4/faults
rm -rf "$work" && mkdir -p "$work/tmp" && cd "$work" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

# Runs peel --stream and peel-mpi on 3 ranks on the inputs; both must exit 1 with the same message.
same_failure() {
    local name=$1
    shift
    "$peel" reconstruct "$@" --stream --block-points 300 -q -o "peel_$name.edges" 2> peel.err
    local peel_rc=$?
    "$mpiexec" --oversubscribe -np 3 "$peel_mpi" reconstruct "$@" --block-points 300 -q -o "mpi_$name.edges" \
        2> mpi.err
    local mpi_rc=$?
    [ "$peel_rc" = 1 ] || fail "$name: peel exited $peel_rc"
    [ "$mpi_rc" = 1 ] || fail "$name: peel-mpi exited $mpi_rc: $(cat mpi.err)"
    local expected
    expected=$(sed -n 's/^peel: //p' peel.err)
    [ -n "$expected" ] || fail "$name: peel printed no message"
    grep -qxF "peel-mpi: $expected" mpi.err || fail "$name: peel-mpi said '$(cat mpi.err)', peel said '$expected'"
    [ "$(grep -c '^peel-mpi: ' mpi.err)" = 1 ] || fail "$name: peel-mpi printed the message more than once"
    [ ! -e "mpi_$name.edges" ] || fail "$name: peel-mpi left an output"
    [ -z "$(ls -A tmp)" ] || fail "$name: peel-mpi left spill files"
    echo "$name: exit 1, '$expected', no output"
}

# A NaN x at record 2900 of 3000: in the last of 3 ranks' shares.
"$peel" generate circles -o npy --points 3000 --seed 4 --npy --no-truth -q
/usr/bin/env python3 - <<'PY'
import struct
with open("npy.npy", "r+b") as f:
    head = f.read(10)
    header = 10 + struct.unpack("<H", head[8:10])[0]
    f.seek(header + 2900 * 16)
    f.write(struct.pack("<d", float("nan")))
PY
same_failure npy npy.npy --tmp tmp

# A line that is no point near the end of a text file, alone and after a good NPY file.
"$peel" generate mixed -o good --points 3000 --seed 8 --npy --no-truth -q
"$peel" generate mixed -o good --points 3000 --seed 8 --no-truth -q
"$peel" generate arcs -o text --points 3000 --seed 6 --no-truth -q
sed -i '2950s/.*/1.5 not-a-number/' text.xy
same_failure text good.npy text.xy --tmp tmp
same_failure text_only text.xy --tmp tmp

# Text whose line numbers are not its point numbers (a header, comments, blank lines, CRLF): a bad
# line in the last rank's byte range; a file of comments alone before it (peel's "no points" comes first).
awk 'BEGIN { printf "x y\r\n" } { printf "%s %s%s", $1, $2, NR % 4 ? "\r\n" : " # c\n\n" }' text.xy > crlf.xy
sed -i '3100s/.*/2.5 3.5 # fine\r/; 3300s/.*/nan 1\r/' crlf.xy
same_failure crlf crlf.xy --tmp tmp
printf '# nothing\n\n# here\n' > comments.xy
same_failure no_points good.npy comments.xy crlf.xy --tmp tmp
# An ascii PLY file whose vertex line near the end has a word too many.
{ printf 'ply\nformat ascii 1.0\nelement vertex 3000\nproperty float x\nproperty float y\nend_header\n'
  awk '{ print $1, $2 (NR == 2900 ? " 7" : "") }' good.xy; } > bad.ply
same_failure ply_ascii bad.ply --tmp tmp

# One rank's spill folder is missing: every rank stops, no output.
"$mpiexec" --oversubscribe -np 2 "$peel_mpi" reconstruct good.npy --block-points 300 -q -o mpmd.edges --tmp tmp \
    : -np 1 "$peel_mpi" reconstruct good.npy --block-points 300 -q -o mpmd.edges --tmp "$work/missing" 2> mpmd.err
rc=$?
[ "$rc" = 1 ] || fail "a missing --tmp on one rank: exit $rc: $(cat mpmd.err)"
grep -q "^peel-mpi: .*$work/missing" mpmd.err || fail "a missing --tmp on one rank: the message does not name it: $(cat mpmd.err)"
[ ! -e mpmd.edges ] || fail "a missing --tmp on one rank left an output"
echo "missing --tmp on rank 2: exit 1, '$(grep '^peel-mpi: ' mpmd.err)', no output"

# A rank that dies once its points are routed (PEEL_MPI_TEST_KILL_RANK, test only: SIGKILL): mpirun
# exits non-zero, and neither the output, nor a temporary beside it, nor a spill file is left.
mkdir -p out
for rank in 1 0; do
    PEEL_MPI_TEST_KILL_RANK=$rank "$mpiexec" --oversubscribe -np 3 "$peel_mpi" reconstruct good.npy good.xy \
        --block-points 300 -q -o out/killed.edges --tmp tmp > /dev/null 2> killed.err
    rc=$?
    [ "$rc" != 0 ] || fail "rank $rank killed: mpirun exited 0"
    grep -q "signal 9" killed.err || fail "rank $rank killed: mpirun did not report it: $(cat killed.err)"
    [ -z "$(ls -A out)" ] || fail "rank $rank killed: left $(ls -A out) in the output folder"
    [ -z "$(ls -A tmp)" ] || fail "rank $rank killed: left spill files $(ls -A tmp)"
    echo "rank $rank killed after routing: mpirun exit $rc, nothing left in the output or spill folder"
done

# One rank's spill folder is a full disk: a 1 MB tmpfs (root only, as test_faults does).
"$peel" generate mixed -o big --points 300000 --seed 10 --npy --no-truth -q
mkdir -p full
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=1m tmpfs full 2> /dev/null; then
    "$mpiexec" --oversubscribe -np 2 "$peel_mpi" reconstruct big.npy --block-points 20000 -q -o full.edges --tmp tmp \
        : -np 1 "$peel_mpi" reconstruct big.npy --block-points 20000 -q -o full.edges --tmp "$work/full" 2> full.err
    rc=$?
    left=$(ls -A full)
    umount full
    [ "$rc" = 1 ] || fail "a full --tmp on one rank: exit $rc: $(cat full.err)"
    grep -q "^peel-mpi: spill file in $work/full: .*No space left on device" full.err ||
        fail "a full --tmp on one rank: $(cat full.err)"
    [ ! -e full.edges ] || fail "a full --tmp on one rank left an output"
    [ -z "$left" ] || fail "a full --tmp on one rank left spill files there"
    echo "full --tmp on rank 2: exit 1, '$(grep '^peel-mpi: ' full.err)', no output"
else
    echo "WARNING: cannot mount a 1 MB tmpfs here (needs root): a full --tmp on one rank not checked"
fi
