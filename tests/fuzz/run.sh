#!/bin/sh
# Runs each fuzz target for SECONDS over its corpus, one process at a time (the cores are
# shared), and keeps any crashing input in tests/fuzz/crashes/<target>/.
#   tests/fuzz/run.sh BUILD_DIR SECONDS
# Each corpus is seeded from tests/data/<kind> (dictionaries, fields, options, ply, vdb;
# fuzz_mesh from mesh and ply, each file behind the byte that picks its format). Corpora
# grow in BUILD_DIR/fuzz-corpus/<target>. FUZZ_TARGETS="fuzz_ply fuzz_vdb" runs only those;
# FUZZ_FLAGS adds libFuzzer options.
set -eu
if [ $# -ne 2 ]; then
    echo "usage: $0 BUILD_DIR SECONDS" >&2
    exit 2
fi
build=$1
seconds=$2
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
status=0
# OpenVDB's own leaks on corrupt files are suppressed (lsan.supp says why). readFloatGrid
# checks every node block's size before OpenVDB reads it, since OpenVDB allocates the size a
# file gives (ASan reports such an allocation even with allocator_may_return_null=1, for
# operator new with clang 14, where a normal build throws std::bad_alloc).
export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
for target in ${FUZZ_TARGETS:-fuzz_dictionary fuzz_field fuzz_options fuzz_ply fuzz_mesh fuzz_vdb}; do
    exe="$build/fuzz/$target"
    if [ ! -x "$exe" ]; then
        echo "run.sh: $target not built in $build, skipped"
        continue
    fi
    corpus="$build/fuzz-corpus/$target"
    crashes="$here/crashes/$target"
    mkdir -p "$corpus" "$crashes"
    # -max_len: the seeds are small; longer inputs only slow the search down. A .vdb holds
    # a few kilobytes of node masks even for one voxel.
    max_len=4096
    case $target in
        fuzz_dictionary) seeds="$source_dir/tests/data/dictionaries" ;;
        fuzz_field) seeds="$source_dir/tests/data/fields" ;;
        fuzz_options) seeds="$source_dir/tests/data/options" ;;
        fuzz_ply) seeds="$source_dir/tests/data/ply" ;;
        fuzz_mesh) seeds="$source_dir/tests/data/mesh $source_dir/tests/data/ply" ;;
        fuzz_vdb) seeds="$source_dir/tests/data/vdb" max_len=32768 ;;
        *) seeds= ;;
    esac
    for dir in $seeds; do
        [ -d "$dir" ] || continue
        find "$dir" -type f | while read -r f; do
            seed="$corpus/seed-$(basename "$(dirname "$f")")-$(basename "$f")"
            if [ "$target" = fuzz_mesh ]; then
                # fuzz_mesh's first byte is the index of the format in its extension list.
                case $f in
                    *.obj) byte='\000' ;; *.stl) byte='\001' ;; *.off) byte='\002' ;;
                    *.ply) byte='\003' ;; *) continue ;;
                esac
                { printf "$byte"; cat "$f"; } > "$seed"
            else
                cp "$f" "$seed"
            fi
        done
    done
    echo "run.sh: $target for ${seconds}s, corpus $corpus, crashes to $crashes"
    # -rss_limit_mb: the readers bound their memory, so exceeding 2 GB is a finding.
    # FUZZ_FLAGS adds libFuzzer options, e.g. "-fork=1 -ignore_crashes=1" to go on past a
    # finding (in a child process) and collect them all.
    # shellcheck disable=SC2086
    if ! "$exe" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
            -artifact_prefix="$crashes/" -print_final_stats=1 ${FUZZ_FLAGS:-} "$corpus"; then
        echo "run.sh: $target found a failing input; see $crashes" >&2
        status=1
    fi
done
exit $status
