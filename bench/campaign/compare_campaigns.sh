#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Two runs of the campaign's tests against each other: each test's cost (wall seconds and steps
# from 06-tests/<test>/report.json) and every limit-state and stage figure of the first run
# relative to the second's (08-figures/limit-states.csv and stages.csv, as extract-curves
# writes them), then the largest error. bench_campaign compares its fast run with its reference
# so; any two OUT directories of pipelines/concrete.mk compare the same way, e.g. a fast run
# with a reference run separately, or two settings of a lever.
#
#   compare_campaigns RUN REFERENCE [TESTS]     TESTS: the tests to list (default: RUN's)
#
# Errors: moduli, stresses and strains relative to the reference's value; the volumetric strain
# at a state relative to the reference's axial strain there, since it may cross zero; Poisson's
# ratio as a difference. A limit of another kind than the reference's is said so.
set -euo pipefail
[ $# -ge 2 ] || {
    sed -n '/^#   compare_campaigns/p' "$0" | sed 's/^#   /usage: /' >&2
    exit 2
}
run=$1 reference=$2
for d in "$run" "$reference"; do
    [ -f "$d/08-figures/limit-states.csv" ] || {
        echo "compare_campaigns: $d/08-figures/limit-states.csv is missing: not a finished campaign" >&2
        exit 2
    }
done
tests=${3:-$(ls "$run/06-tests" 2>/dev/null || true)}

printf '%-11s %9s %9s %10s %10s\n' test wall_s ref_wall_s steps ref_steps
for t in $tests; do
    f=$run/06-tests/$t/report.json r=$reference/06-tests/$t/report.json
    [ -f "$f" ] && [ -f "$r" ] || continue
    printf '%-11s %9.1f %9.1f %10d %10d\n' "$t" "$(jq .wall_time_s "$f")" "$(jq .wall_time_s "$r")" \
        "$(jq .steps "$f")" "$(jq .steps "$r")"
done
echo
# compare FILE KEYS...: every numeric figure of the run's rows against the reference's row of
# the same keys.
compare() {
    local file=$1
    shift
    awk -F, -v keys="$*" '
        function rel(a, b) { return b == 0 ? (a == 0 ? 0 : 1) : (a - b) / (b < 0 ? -b : b) }
        FNR == 1 { run++ }
        /^#/ { next }
        !header[run]++ { for (i = 1; i <= NF; ++i) col[run, $i] = i; next }
        {
            n = split(keys, k, " "); id = $(col[run, k[1]])
            if (k[2] != "") id = id "/" $(col[run, k[2]])
            for (i = 1; i <= NF; ++i) value[run, id, i] = $i
            if (run == 1) ids[++count] = id
            else seen[id] = 1
        }
        END {
            worst = 0
            for (j = 1; j <= count; ++j) {
                id = ids[j]
                if (!(id in seen)) { printf "%-16s not in the reference\n", id; continue }
                line = sprintf("%-16s", id)
                split("young_modulus_GPa poisson_ratio bulk_modulus_GPa q_limit_MPa eps_a_limit " \
                      "eps_v_limit q_transition_MPa eps_a_transition eps_v_transition " \
                      "modulus_GPa eps_v_end residual_eps_v", names, " ")
                for (m = 1; m in names; ++m) {
                    name = names[m]
                    if (!((1, name) in col) || !((2, name) in col)) continue
                    a = value[1, id, col[1, name]]; b = value[2, id, col[2, name]]
                    if (a == "nan" || b == "nan" || a == "" || b == "") continue
                    if (name == "poisson_ratio") e = a - b
                    else if (name == "eps_v_limit") e = (a - b) / value[2, id, col[2, "eps_a_limit"]]
                    else if (name == "eps_v_transition") e = (a - b) / value[2, id, col[2, "eps_a_transition"]]
                    else e = rel(a, b)
                    if (e != e) continue
                    line = line sprintf(" %s %+.2f%%", name, 100 * e)
                    # A broad top fixes the limit strain only to its band (extract-curves).
                    if (name == "eps_a_limit" && (2, "eps_a_limit_from") in col) {
                        lo = value[2, id, col[2, "eps_a_limit_from"]]; hi = value[2, id, col[2, "eps_a_limit_to"]]
                        if (lo != "nan" && hi != "nan")
                            line = line sprintf(" [%s the reference band %.2f-%.2f %%]",
                                                a + 0 >= lo + 0 && a + 0 <= hi + 0 ? "inside" : "outside",
                                                100 * lo, 100 * hi)
                    }
                    if ((e < 0 ? -e : e) > worst) { worst = e < 0 ? -e : e; where = id " " name }
                }
                if ((1, "limit_kind") in col) {
                    ka = value[1, id, col[1, "limit_kind"]]; kb = value[2, id, col[2, "limit_kind"]]
                    if (ka != kb) line = line " (limit " ka ", reference " kb ")"
                }
                print line
            }
            printf "largest error: %.2f %% (%s)\n", 100 * worst, where == "" ? "none" : where
        }' "$run/08-figures/$file" "$reference/08-figures/$file"
}
echo "## limit states (against the reference)"
compare limit-states.csv test
if [ -f "$run/08-figures/stages.csv" ] && [ -f "$reference/08-figures/stages.csv" ]; then
    echo "## stages of the loading paths"
    compare stages.csv test stage
fi
