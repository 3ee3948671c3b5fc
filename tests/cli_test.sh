#!/usr/bin/env bash
# The command-line contract of the example tools: output format, exit codes, error lines.
# usage: cli_test.sh BUILD_EXAMPLES_DIR
set -uo pipefail
bin="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check NAME CONDITION...
  local name="$1"; shift
  if "$@"; then echo "ok: $name"; else echo "FAILED: $name"; fail=1; fi
}

# A 4x4 grid as OFF, with vertex 0 at a corner.
{
  echo OFF; echo "25 32 0"
  for j in 0 1 2 3 4; do for i in 0 1 2 3 4; do echo "$i $j 0"; done; done
  for j in 0 1 2 3; do for i in 0 1 2 3; do
    a=$((j*5+i)); b=$((a+1)); c=$((a+6)); d=$((a+5))
    echo "3 $a $b $c"; echo "3 $a $c $d"
  done; done
} > "$tmp/grid.off"

out=$("$bin/bilateral_descriptors" "$tmp/grid.off" --points 0,24,4 --bins 5)
check "one line per ordered pair" test "$(printf '%s\n' "$out" | wc -l)" -eq 6
check "lines are 'p q h1..h5'" test "$(printf '%s\n' "$out" | awk 'NF!=7' | wc -l)" -eq 0
check "pairs in row order" test "$(printf '%s\n' "$out" | awk '{print $1" "$2}' | tr '\n' ',')" = "0 24,0 4,24 0,24 4,4 0,4 24,"
check "bins sum to 1" test "$(printf '%s\n' "$out" | awk '{s=0; for(i=3;i<=NF;i++) s+=$i; if (s<0.999999||s>1.000001) bad++} END{print bad+0}')" -eq 0
out=$("$bin/bilateral_descriptors" "$tmp/grid.off" --points 0,24,4 --bins 5 --sides 2 --across 2)
check "oriented: 'p q' and bins x sides x across values" test "$(printf '%s\n' "$out" | awk 'NF!=22' | wc -l)" -eq 0
check "oriented: bins sum to 1" test "$(printf '%s\n' "$out" | awk '{s=0; for(i=3;i<=NF;i++) s+=$i; if (s<0.999999||s>1.000001) bad++} END{print bad+0}')" -eq 0
"$bin/bilateral_descriptors" "$tmp/grid.off" --points 0,24 --sides 3 2> "$tmp/err" > /dev/null
check "--sides 3 is a usage error" test $? -eq 2
"$bin/bilateral_descriptors" "$tmp/grid.off" --points 0,24 --sides 2 --region fuzzy 2> "$tmp/err" > /dev/null
check "sides with the fuzzy region exits non-zero" test $? -eq 1
check "sides with the fuzzy region: the error says why" grep -q "sides = 2 needs the path region" "$tmp/err"
out=$("$bin/bilateral_descriptors" "$tmp/grid.off" --points 3,3)
check "undefined map prints 'p q' alone" test "$out" = "$(printf '3 3\n3 3')"
check "built-in shape, default 50 features" test "$("$bin/bilateral_descriptors" --features 5 | wc -l)" -eq 20

"$bin/bilateral_descriptors" "$tmp/grid.off" --points 0,99 > "$tmp/out" 2> "$tmp/err"
check "out-of-range point exits non-zero" test $? -ne 0
check "error names the point" grep -q "vertex 99 is out of range" "$tmp/err"
check "nothing on stdout after an error" test ! -s "$tmp/out"

printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n' > "$tmp/bad.off"
"$bin/bilateral_descriptors" "$tmp/bad.off" 2> "$tmp/err" > /dev/null
check "bad file exits non-zero" test $? -ne 0
check "bad file: one line naming file and line" test "$(cat "$tmp/err")" = "bilateral_descriptors: $tmp/bad.off:6: face 0 refers to vertex 5, but there are 3 vertices"

# Three faces on one edge: an error without --repair, dropped with it.
printf 'OFF\n5 3 0\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n0.5 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n' > "$tmp/fin.off"
"$bin/bilateral_descriptors" "$tmp/fin.off" --points 2,3 2> "$tmp/err" > /dev/null
check "non-manifold edge is an error" test $? -ne 0
check "error suggests --repair" grep -q "edge (0, 1) is shared by 3 faces (0, 1, 2); at most two are allowed (--repair drops such faces)" "$tmp/err"
"$bin/bilateral_descriptors" "$tmp/fin.off" --points 2,3 --repair 2> "$tmp/err" > "$tmp/out"
check "--repair succeeds" test $? -eq 0
check "--repair reports what it dropped" grep -q "1 faces on non-manifold edges were dropped" "$tmp/err"
"$bin/bilateral_descriptors" --bogus 2> /dev/null; check "unknown flag exits 2" test $? -eq 2
check "--help on stdout" bash -c "'$bin/bilateral_descriptors' --help | grep -q usage"

out=$("$bin/bilateral_distances" "$tmp/grid.off" --source 0)
check "distances: one 'v d' line per vertex, in order" test "$(printf '%s\n' "$out" | awk 'NF!=2 || $1!=NR-1' | wc -l)-$(printf '%s\n' "$out" | wc -l)" = "0-25"
check "distances: the source is at 0, the far corner at 4 sqrt 2" test "$(printf '%s\n' "$out" | awk 'NR==1{a=$2} NR==25{b=$2} END{print a, b}')" = "0 5.65685425"
out=$("$bin/bilateral_distances" "$tmp/grid.off" --source 4 --graph unfolded)
check "distances: unfolded arcs shorten the way across the diagonals" test "$(printf '%s\n' "$out" | awk 'NR==21{print ($2 < 8 && $2 > 5.65) ? "shorter" : $2}')" = "shorter"
printf 'OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 5 0\n6 5 0\n5 6 0\n3 0 1 2\n3 3 4 5\n' > "$tmp/two.off"
out=$("$bin/bilateral_distances" "$tmp/two.off" --source 0 --graph strips)
check "distances: 'inf' where the source cannot reach" test "$(printf '%s\n' "$out" | awk '$2=="inf"' | wc -l)" -eq 3
"$bin/bilateral_distances" "$tmp/grid.off" --source 25 2> "$tmp/err" > /dev/null
check "distances: an out-of-range source exits 1" test $? -eq 1
check "distances: the error names the vertex" grep -q "source vertex 25 is out of range: the mesh has 25 vertices" "$tmp/err"
"$bin/bilateral_distances" "$tmp/grid.off" 2> /dev/null; check "distances: no --source is a usage error" test $? -eq 2
"$bin/bilateral_distances" "$tmp/grid.off" --source 0 --graph curved 2> /dev/null; check "distances: bad --graph is a usage error" test $? -eq 2
# The grid with one square taken out: around its rim, or across it with --bridge-holes.
grep -v "^3 6 7 12$\|^3 6 12 11$" "$tmp/grid.off" | sed "2s/.*/25 30 0/" > "$tmp/holed.off"
out=$("$bin/bilateral_distances" "$tmp/holed.off" --source 6)
check "distances: around a hole" test "$(printf '%s\n' "$out" | awk 'NR==13{print $2}')" = "2"
out=$("$bin/bilateral_distances" "$tmp/holed.off" --source 6 --bridge-holes 2)
check "distances: across a bridged hole" test "$(printf '%s\n' "$out" | awk 'NR==13{print $2}')" = "1.41421356"
"$bin/bilateral_distances" "$tmp/holed.off" --source 6 --bridge-holes -1 2> /dev/null; check "distances: a negative --bridge-holes is a usage error" test $? -eq 2

out=$("$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --features 6 --top 1)
check "match: 'va vb score' lines (consistent correspondence, the default)" test "$(printf '%s\n' "$out" | awk 'NF!=3' | wc -l)" -eq 0
check "match: scores in [0, 1], best first" test "$(printf '%s\n' "$out" | awk '$3<0 || $3>1 || (NR>1 && $3>last) {bad++} {last=$3} END{print bad+0}')" -eq 0
check "match: a shape matches itself" test "$(printf '%s\n' "$out" | awk '$1!=$2' | wc -l)" -eq 0
out=$("$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --features 6 --top 1 --method bilateral)
check "match --method bilateral: 'va vb votes', votes whole" test "$(printf '%s\n' "$out" | awk 'NF!=3 || $3!=int($3)' | wc -l)" -eq 0
check "match --method bilateral: a shape matches itself" test "$(printf '%s\n' "$out" | awk '$1!=$2' | wc -l)" -eq 0
out=$("$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --features 6 --top 1 --sides 1 --across 1)
check "match: the paper's layout on request" test "$(printf '%s\n' "$out" | awk 'NF!=3' | wc -l)" -eq 0
check "match: --help" bash -c "'$bin/bilateral_match' --help | grep -q usage"
out=$("$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --features 8 --top 1 --sides 1 --across 1 --dense)
check "match --dense: one line per vertex of A" test "$(printf '%s\n' "$out" | wc -l)" -eq 25
check "match --dense: 'va vb' in A's order" test "$(printf '%s\n' "$out" | awk '$1!=NR-1 || NF!=2' | wc -l)" -eq 0
"$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --features 8 --top 1 --sides 1 --across 1 --dense --svg "$tmp/dense.svg" --ply "$tmp/dense" > /dev/null
check "match --dense --svg --ply: the picture and both PLY files" test -s "$tmp/dense.svg" -a -s "$tmp/dense_a.ply" -a -s "$tmp/dense_b.ply"
out=$("$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --features 8 --top 1 --sides 1 --across 1 --dense --surface)
check "match --dense --surface: 'va vb c0 c1 c2 w0 w1 w2' or 'va -', in A's order" \
  test "$(printf '%s\n' "$out" | awk '$1!=NR-1 || (NF!=8 && !(NF==2 && $2=="-"))' | wc -l)" -eq 0
check "match --dense --surface: weights in [0, 1] summing to 1, the image among the corners" \
  test "$(printf '%s\n' "$out" | awk 'NF==8 { s=$6+$7+$8; if (s<0.999999||s>1.000001||$6<0||$7<0||$8<0||($2!=$3&&$2!=$4&&$2!=$5)) bad++ } END{print bad+0}')" -eq 0
"$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --surface 2> /dev/null
check "match --surface without --dense is a usage error" test $? -eq 2
out=$("$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --features 8 --top 1 --sides 1 --across 1 --dense --refine none)
check "match --dense --refine none: one line per vertex of A" test "$(printf '%s\n' "$out" | awk '$1!=NR-1 || NF!=2' | wc -l)" -eq 0
"$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --dense --refine zoomin 2> /dev/null
check "match --refine other than spectral or none is a usage error" test $? -eq 2
# A 20x20 grid (800 faces): above --proxy-faces 200 it is matched on a coarse proxy (when the
# build has meshoptimizer), and the dense map is made on the full grid all the same.
{
  echo OFF; echo "441 800 0"
  for j in $(seq 0 20); do for i in $(seq 0 20); do echo "$i $j 0"; done; done
  for j in $(seq 0 19); do for i in $(seq 0 19); do
    a=$((j*21+i)); b=$((a+1)); c=$((a+22)); d=$((a+21))
    echo "3 $a $b $c"; echo "3 $a $c $d"
  done; done
} > "$tmp/big.off"
out=$("$bin/bilateral_match" "$tmp/big.off" "$tmp/big.off" --features 12 --proxy-faces 200 --dense 2> "$tmp/err")
check "match --proxy-faces --dense: one line per vertex of the full A" test "$(printf '%s\n' "$out" | wc -l)" -eq 441
check "match --proxy-faces --dense: vertices of the full B" test "$(printf '%s\n' "$out" | awk '$1!=NR-1 || ($2!="-" && ($2<0 || $2>440))' | wc -l)" -eq 0
check "match --proxy-faces: says what it matched on" grep -q -e "matched on a proxy of" -e "no meshoptimizer" "$tmp/err"
out=$("$bin/bilateral_match" "$tmp/big.off" "$tmp/big.off" --features 12 --proxy-faces 200 --top 1 2> /dev/null)
check "match on a proxy: 'va vb score', vertices of the full meshes" test "$(printf '%s\n' "$out" | awk 'NF!=3 || $1<0 || $1>440 || $2<0 || $2>440' | wc -l)" -eq 0
check "match on a proxy: matches found" test "$(printf '%s\n' "$out" | wc -l)" -ge 4
"$bin/bilateral_match" "$tmp/big.off" "$tmp/big.off" --proxy-faces x 2> /dev/null
check "--proxy-faces x is a usage error" test $? -eq 2
"$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --dense --method geodesic 2> /dev/null
check "match --dense with the geodesic baseline is a usage error" test $? -eq 2
"$bin/bilateral_match" "$tmp/grid.off" 2> /dev/null; check "match: one mesh is a usage error" test $? -eq 2
out=$("$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --features 6 --top 1 --method sihks 2> "$tmp/err"); rc=$?
if [ $rc -eq 0 ]; then  # built with Eigen and Spectra
  check "match --method sihks: 'va vb distance', one line per feature" test "$(printf '%s\n' "$out" | awk 'NF==3' | wc -l)" -eq 6
  check "match --method sihks: a shape against itself, every distance 0" test "$(printf '%s\n' "$out" | awk '$3!=0' | wc -l)" -eq 0
else
  check "match --method sihks without Eigen and Spectra exits 1" test $rc -eq 1
  check "match --method sihks without Eigen and Spectra says so" grep -q "no eigen-solver" "$tmp/err"
fi
"$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --method heat 2> /dev/null
check "match --method heat is a usage error" test $? -eq 2
sed "s/^\([0-9]\) \([0-9]\) 0$/\1 \2 0.5/" "$tmp/grid.off" > "$tmp/bent.off"
out=$("$bin/bilateral_retrieve" --points 5 "$tmp/grid.off" "$tmp/bent.off" "$tmp/grid.off")
check "retrieve: one line per mesh with all the others" test "$(printf '%s\n' "$out" | awk 'NF!=3' | wc -l)" -eq 0
out=$("$bin/bilateral_retrieve" --points 5 --sides 2 --across 2 "$tmp/grid.off" "$tmp/bent.off" "$tmp/grid.off")
check "retrieve: oriented signatures" test "$(printf '%s\n' "$out" | awk 'NF!=3' | wc -l)" -eq 0
out=$("$bin/bilateral_retrieve" --points 5 "$tmp/grid.off" "$tmp/missing.off" "$tmp/bent.off" 2> "$tmp/err")
check "retrieve: an unreadable mesh exits 3" test $? -eq 3
check "retrieve: ... says it was skipped" grep -q "missing.off: skipped" "$tmp/err"
check "retrieve: ... and ranks the others" test "$(printf '%s\n' "$out" | awk 'NF==2' | wc -l)" -eq 2
"$bin/bilateral_retrieve" --points 5 --ranking csls --save "$tmp/c.bmc" "$tmp/grid.off" "$tmp/bent.off" "$tmp/grid.off" > /dev/null
check "retrieve --save writes a collection" test -s "$tmp/c.bmc"
cp "$tmp/bent.off" "$tmp/new.off"
out=$("$bin/bilateral_retrieve" --collection "$tmp/c.bmc" "$tmp/new.off" "$tmp/bent.off")
check "retrieve --collection: a new query gets every member" test "$(printf '%s\n' "$out" | head -1 | awk '{print NF}')" -eq 4
check "retrieve --collection: a member is left out of its own ranking" test "$(printf '%s\n' "$out" | tail -1 | awk '{print NF}')" -eq 3
out=$("$bin/bilateral_retrieve" --collection "$tmp/c.bmc" --partial "$tmp/new.off" 2> "$tmp/err")
check "retrieve --collection --partial: a query gets every member" test "$(printf '%s\n' "$out" | awk '{print NF}')" -eq 4
check "retrieve --partial: says it ranked by the partial distance" grep -q "ranked by the partial distance" "$tmp/err"
"$bin/bilateral_retrieve" --collection "$tmp/c.bmc" "$tmp/new.off" > /dev/null 2> "$tmp/err"
check "retrieve --collection: says it ranked by the collection's ranking" grep -q "ranked by eq. (5) with CSLS" "$tmp/err"
out=$("$bin/bilateral_retrieve" --points 5 --ranking partial "$tmp/grid.off" "$tmp/bent.off" "$tmp/grid.off")
check "retrieve --ranking partial: one line per mesh with all the others" test "$(printf '%s\n' "$out" | awk 'NF!=3' | wc -l)" -eq 0
"$bin/bilateral_retrieve" --points 5 --ranking nearest "$tmp/grid.off" "$tmp/bent.off" 2> /dev/null
check "retrieve --ranking nearest is a usage error" test $? -eq 2
head -c 100 "$tmp/c.bmc" > "$tmp/cut.bmc"
"$bin/bilateral_retrieve" --collection "$tmp/cut.bmc" "$tmp/grid.off" > /dev/null 2> "$tmp/err"
check "retrieve: a truncated collection exits 1" test $? -eq 1
check "retrieve: ... and says so" grep -q "cut.bmc: the file is truncated" "$tmp/err"

# One job per mesh (--signature), then the collection assembled from the files: the very file
# --save makes of the same meshes in the same order.
mkdir "$tmp/sig"
for m in grid bent new; do "$bin/bilateral_retrieve" --points 5 --ranking csls --signature "$tmp/$m.off" -o "$tmp/sig/$m.bms"; done
check "retrieve --signature writes a signature file" test -s "$tmp/sig/grid.bms"
check "... and leaves no temporary file" test "$(ls "$tmp/sig" | wc -l)" -eq 3
"$bin/bilateral_retrieve" --ranking csls --assemble -o "$tmp/a.bmc" "$tmp/sig/grid.bms" "$tmp/sig/bent.bms" "$tmp/sig/new.bms"
"$bin/bilateral_retrieve" --points 5 --ranking csls --save "$tmp/s.bmc" "$tmp/grid.off" "$tmp/bent.off" "$tmp/new.off" > /dev/null
check "retrieve --assemble: the same bytes as --save" cmp -s "$tmp/a.bmc" "$tmp/s.bmc"
printf '%s\n' "$tmp/sig/grid.bms" "$tmp/sig/bent.bms" > "$tmp/sig.list"
"$bin/bilateral_retrieve" --assemble -o "$tmp/l.bmc" --list "$tmp/sig.list"
out=$("$bin/bilateral_retrieve" --collection "$tmp/l.bmc" "$tmp/bent.off")
check "retrieve --assemble --list: members named by their meshes" test "$out" = "$tmp/bent.off $tmp/grid.off"
"$bin/bilateral_retrieve" --points 6 --signature "$tmp/grid.off" -o "$tmp/sig/other.bms"
"$bin/bilateral_retrieve" --assemble -o "$tmp/x.bmc" "$tmp/sig" 2> "$tmp/err"
check "retrieve --assemble: another recipe exits 1" test $? -eq 1
check "... names the file and why" grep -q "other.bms: signature '$tmp/grid.off' has 6 points; the collection's recipe has 5 (nothing written)" "$tmp/err"
check "... and writes nothing" test ! -e "$tmp/x.bmc"
rm "$tmp/sig/other.bms"
head -c 200 "$tmp/sig/new.bms" > "$tmp/sig/new_cut.bms"
"$bin/bilateral_retrieve" --assemble -o "$tmp/x.bmc" "$tmp/sig" 2> "$tmp/err"
check "retrieve --assemble: a truncated file is refused by name" grep -q "new_cut.bms: the file is truncated" "$tmp/err"
rm "$tmp/sig/new_cut.bms"
cp "$tmp/c.bmc" "$tmp/sig/c.bms"
"$bin/bilateral_retrieve" --assemble -o "$tmp/x.bmc" "$tmp/sig" 2> "$tmp/err"
check "retrieve --assemble: a collection is not a signature" grep -q "c.bms: this is not a signature file" "$tmp/err"
# Members denser than the queries, recorded in the collection.
"$bin/bilateral_retrieve" --points 5 --query-points 3 --ranking partial --save "$tmp/q.bmc" "$tmp/grid.off" "$tmp/bent.off" "$tmp/new.off" > /dev/null
"$bin/bilateral_retrieve" --query-points 3 --ranking partial --assemble -o "$tmp/qa.bmc" "$tmp/sig/grid.bms" "$tmp/sig/bent.bms" "$tmp/sig/new.bms"
check "retrieve --query-points: recorded alike by --save and --assemble" cmp -s "$tmp/q.bmc" "$tmp/qa.bmc"
check "... and not the collection without it" test "$(cmp -s "$tmp/q.bmc" "$tmp/s.bmc"; echo $?)" -ne 0
out=$("$bin/bilateral_retrieve" --collection "$tmp/q.bmc" "$tmp/new.off")
check "retrieve --collection: queries of the recorded points rank every other member" test "$out" = "$tmp/new.off $tmp/grid.off $tmp/bent.off" -o "$out" = "$tmp/new.off $tmp/bent.off $tmp/grid.off"
"$bin/bilateral_retrieve" --query-points 1 --save "$tmp/x.bmc" "$tmp/grid.off" "$tmp/bent.off" 2> /dev/null
check "retrieve --query-points 1 is a usage error" test $? -eq 2

# The radii in blocks, computed apart and merged: the same file again.
sigs=("$tmp/sig/grid.bms" "$tmp/sig/bent.bms" "$tmp/sig/new.bms")
mkdir "$tmp/blocks"
for i in 1 2; do "$bin/bilateral_retrieve" --ranking csls --assemble --block $i/2 -o "$tmp/blocks/$i.bmb" "${sigs[@]}"; done
"$bin/bilateral_retrieve" --ranking csls --assemble --merge "$tmp/blocks" -o "$tmp/m.bmc" "${sigs[@]}"
check "retrieve --assemble --block, --merge: the same bytes as --save" cmp -s "$tmp/m.bmc" "$tmp/s.bmc"
"$bin/bilateral_retrieve" --ranking csls --assemble --merge "$tmp/blocks/1.bmb" -o "$tmp/x.bmc" "${sigs[@]}" 2> "$tmp/err"
check "retrieve --merge: a missing block is refused" grep -q "block 2 of 2 is missing (nothing written)" "$tmp/err"
"$bin/bilateral_retrieve" --ranking csls --assemble --merge "$tmp/blocks" --merge "$tmp/blocks/2.bmb" -o "$tmp/x.bmc" "${sigs[@]}" 2> "$tmp/err"
check "retrieve --merge: a block given twice is refused by name" grep -q "2.bmb: block 2 is also in .*2.bmb" "$tmp/err"
"$bin/bilateral_retrieve" --assemble --merge "$tmp/blocks" -o "$tmp/x.bmc" "${sigs[@]}" 2> "$tmp/err"
check "retrieve --merge: blocks of another ranking are refused" grep -q "1.bmb: a block of another assembly" "$tmp/err"
head -c 100 "$tmp/blocks/2.bmb" > "$tmp/cut.bmb"
"$bin/bilateral_retrieve" --ranking csls --assemble --merge "$tmp/blocks/1.bmb" --merge "$tmp/cut.bmb" -o "$tmp/x.bmc" "${sigs[@]}" 2> "$tmp/err"
check "retrieve --merge: a truncated block is refused by name" grep -q "cut.bmb: the file is truncated or corrupted" "$tmp/err"
"$bin/bilateral_retrieve" --assemble --block 3/2 -o "$tmp/x.bmb" "${sigs[@]}" 2> /dev/null
check "retrieve --block 3/2 is a usage error" test $? -eq 2
"$bin/bilateral_retrieve" --assemble --points 5 -o "$tmp/x.bmc" "$tmp/sig" 2> /dev/null
check "retrieve --assemble with a recipe option is a usage error" test $? -eq 2
check "... and no collection was written by any refusal" test ! -e "$tmp/x.bmc"

# A Moebius strip (12 quads, a half twist): refused as it is, mapped with --repair.
{
  echo OFF; echo "24 24 0"
  awk 'BEGIN { pi = 3.14159265358979; for (i = 0; i < 12; i++) { a = 2 * pi * i / 12;
    for (s = -1; s <= 1; s += 2) { w = 0.3 * s; printf "%.9f %.9f %.9f\n", (1 + w * cos(a / 2)) * cos(a), (1 + w * cos(a / 2)) * sin(a), w * sin(a / 2) } } }'
  for i in $(seq 0 11); do
    a0=$((2*i)); a1=$((a0+1)); b0=$((2*((i+1)%12))); b1=$((b0+1))
    if [ "$i" -eq 11 ]; then t=$b0; b0=$b1; b1=$t; fi
    echo "3 $a0 $b0 $b1"; echo "3 $a0 $b1 $a1"
  done
} > "$tmp/moebius.off"
"$bin/bilateral_descriptors" "$tmp/moebius.off" --features 4 > /dev/null 2> "$tmp/err"
check "a Moebius strip is refused without --repair" test $? -eq 1
check "... with a hint" grep -q "not orientable.*(--repair makes such edges seams)" "$tmp/err"
out=$("$bin/bilateral_descriptors" "$tmp/moebius.off" --features 4 --repair 2> "$tmp/err")
check "a Moebius strip with --repair gives paper-layout maps" test "$(printf '%s\n' "$out" | awk 'NF==22' | wc -l)" -eq 12
check "... and the seam is reported" grep -q "1 edges are orientation seams" "$tmp/err"
"$bin/bilateral_descriptors" "$tmp/moebius.off" --features 4 --repair --sides 2 --across 2 > /dev/null 2> "$tmp/err"
check "oriented maps on it are refused" test $? -eq 1
check "... saying why" grep -q "sides = 2 needs an orientable surface" "$tmp/err"
"$bin/bilateral_match" "$tmp/moebius.off" "$tmp/moebius.off" --features 4 --repair > "$tmp/out" 2> "$tmp/err"
check "bilateral_match on it gives both one-sided maps, not a refusal" test $? -eq 0
check "... saying so" grep -q "a shape has orientation seams: both got one-sided maps" "$tmp/err"
"$bin/bilateral_match" "$tmp/moebius.off" "$tmp/moebius.off" --features 4 --repair --method bilateral > "$tmp/out" 2> "$tmp/err"
check "... and so does its voting method" test $? -eq 0
"$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --dense > "$tmp/out" 2> "$tmp/err"
check "bilateral_match: a mesh of fewer vertices than --features gets them all" test $? -eq 0
check "... and its dense map has a line per vertex" test "$(wc -l < "$tmp/out")" -eq 25
"$bin/bilateral_match" "$tmp/grid.off" "$tmp/grid.off" --method bilateral > /dev/null 2> "$tmp/err"
check "... with voting too" test $? -eq 0
# The grid as a triangle soup (each triangle its own three vertices, as STL files are): a hint
# to weld, and the one call's low confidence said on stderr; welded, the grid's own map.
awk 'NR==2{nv=$1; nf=$2} NR>2 && NR<=2+nv{p[NR-3]=$0} NR>2+nv{t[NR-3-nv]=$2" "$3" "$4}
     END{print "OFF"; print 3*nf, nf, 0
         for (f=0; f<nf; f++) {split(t[f], c, " "); for (k=1; k<=3; k++) print p[c[k]]}
         for (f=0; f<nf; f++) print 3, 3*f, 3*f+1, 3*f+2}' "$tmp/grid.off" > "$tmp/soup.off"
"$bin/bilateral_match" "$tmp/soup.off" "$tmp/grid.off" --dense > "$tmp/out" 2> "$tmp/err"
check "bilateral_match on a triangle soup answers" test $? -eq 0
check "... with a hint to weld" grep -q "32 pieces, and 71 vertices at the point of another.*(--repair welds them)" "$tmp/err"
check "... and says the answer is of low confidence" grep -q "low confidence: .*covers little of A" "$tmp/err"
"$bin/bilateral_match" "$tmp/soup.off" "$tmp/grid.off" --dense --repair > "$tmp/out" 2> "$tmp/err"
check "welded (--repair), it is not flagged" test "$(grep -c -e "low confidence" -e "pieces" "$tmp/err")" -eq 0
"$bin/bilateral_retrieve" --bridge-holes 2 "$tmp/grid.off" > /dev/null 2> "$tmp/err"
check "retrieve refuses --bridge-holes (not in signature recipes)" test $? -eq 2
exit $fail
