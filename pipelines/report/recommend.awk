# SPDX-License-Identifier: GPL-3.0-or-later
# report.md from errors.csv: the runs, and the cheapest settings that reach 1 %, 2 % and 5 %.
# usage: awk -F, -v base_spheres=N -v base_rate=R -v base_safety=S -v cube_mm=L \
#            -f recommend.awk errors.csv
# Model (stated in the report): the error of a setting is the sum of the errors each factor
# shows alone in its sweep (each measured against that sweep's reference); its cost is its
# sphere-steps (the spheres times the steps of its sphere count at the base rate and factor,
# times the measured step ratios of its rate and its factor on the base specimen) over the
# median throughput of all runs, sphere-steps per wall second: a shared machine's load moves
# single wall times, not the steps.
function pct(x) { return x == "nan" ? "–" : sprintf("%.2f", 100 * x) }
function max3(a, b, c) { m = a > b ? a : b; return m > c ? m : c }
NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
{
    s = $col["sweep"]; v = $col["value"]; t = $col["test"]
    if (!(t in seen_test)) { seen_test[t] = 1; tests[++ntests] = t }
    key = s SUBSEP t SUBSEP v
    if (!(key in wall)) { levels[s, t] = levels[s, t] " " v }
    wall[key] = $col["wall_time_s"]; steps[key] = $col["steps"]
    throughput[++nthroughput] = $col["spheres"] * $col["steps"] / $col["wall_time_s"]
    E[key] = $col["young_modulus_GPa"]; nu[key] = $col["poisson_ratio"]; q[key] = $col["q_peak_MPa"]
    err[key, 1] = $col["error_young"]; err[key, 2] = $col["error_poisson"]; err[key, 3] = $col["error_q_peak"]
    ref[key] = $col["reference"]; specimens[key] = $col["specimens"]
    rows[++nrows] = key
}
function test_title(t) { return t == "uc" ? "uniaxial compression" : t == "tx200" ? "triaxial compression at 200 MPa" : t }
function sweep_title(s) { return s == "spheres" ? "(a) spheres" : s == "strain_rate" ? "(b) strain rate, 1/s" : "(c) time-step safety factor" }
function median(a, n,    i, j, x) {
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (a[j] < a[i]) { x = a[i]; a[i] = a[j]; a[j] = x }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
}
END {
    rate_of_work = median(throughput, nthroughput)
    print "# Error against run time"
    print ""
    printf "Sample concrete (`sample_data/`, segmented by the concrete pipeline), a %g mm cube, " \
           "illustrative material parameters (`pipelines/materials/`). Tests: uniaxial " \
           "compression, stopped just after its peak, and triaxial compression at 200 MPa, " \
           "stopped at 0.3 %% axial strain (its \"peak\" is the largest q up to there: the curve " \
           "still hardens beyond). Base setting: %d spheres, strain rate %g /s, time-step safety " \
           "factor %g. One factor varies at a time; each sweep's reference is its most accurate " \
           "run: (a) the most spheres at the base rate and factor, (b) the slowest rate and " \
           "(c) the smallest factor, both on the base specimen. Wall times are dem-run's own, " \
           "on this machine.\n\n", cube_mm, base_spheres, base_rate, base_safety
    print "![error against wall time](error-vs-time.png)"
    print ""
    for (it = 1; it <= ntests; it++) {
        t = tests[it]
        print "## " test_title(t)
        print ""
        print "| sweep | value | specimens | steps | wall time (s) | E (GPa) | ν | q peak (MPa) | error E (%) | error ν (abs. ×100) | error q (%) |"
        print "|---|---|---|---|---|---|---|---|---|---|---|"
        for (r = 1; r <= nrows; r++) {
            split(rows[r], k, SUBSEP)
            if (k[2] != t) continue
            printf "| %s | %s%s | %d | %d | %.1f | %.3g | %.3g | %.4g | %s | %s | %s |\n", sweep_title(k[1]), k[3],
                   ref[rows[r]] == "yes" ? " (reference)" : "", specimens[rows[r]], steps[rows[r]],
                   wall[rows[r]], E[rows[r]],
                   nu[rows[r]], q[rows[r]], pct(err[rows[r], 1]), pct(err[rows[r], 2]),
                   pct(err[rows[r], 3])
        }
        print ""
    }

    print "## Cheapest settings for a target error"
    print ""
    printf "Estimated from the sweeps (see below): the largest of the three errors (E, ν, q) " \
           "within the target, at the least estimated cost. A sweep's reference level is never " \
           "proposed: its own error is not measured. Cost: the setting's sphere-steps at the " \
           "median throughput of these runs, %.3g sphere-steps per second (dem-run with %s " \
           "thread(s) per run).\n", rate_of_work, threads == 0 ? "all" : threads
    print ""
    print "| target | test | spheres | strain rate (1/s) | safety factor | estimated wall time (s) | estimated error E (%) / ν (abs. ×100) / q (%) |"
    print "|---|---|---|---|---|---|---|"
    split("0.01 0.02 0.05", targets, " ")
    for (ig = 1; ig <= 3; ig++) {
        target = targets[ig]
        for (it = 1; it <= ntests; it++) {
            t = tests[it]
            best = -1
            nn = split(levels["spheres", t], Ns, " ")
            nr = split(levels["strain_rate", t], Rs, " ")
            ns = split(levels["time_step_safety", t], Ss, " ")
            rate_base = "strain_rate" SUBSEP t SUBSEP base_rate
            safety_base = "time_step_safety" SUBSEP t SUBSEP base_safety
            for (a = 1; a <= nn; a++) for (b = 1; b <= nr; b++) for (c = 1; c <= ns; c++) {
                kn = "spheres" SUBSEP t SUBSEP Ns[a]
                kr = "strain_rate" SUBSEP t SUBSEP Rs[b]
                ks = "time_step_safety" SUBSEP t SUBSEP Ss[c]
                # A reference level's own error is not measured: never recommend it.
                if (ref[kn] == "yes" || ref[kr] == "yes" || ref[ks] == "yes") continue
                cost = Ns[a] * steps[kn] * (steps[kr] / steps[rate_base]) * (steps[ks] / steps[safety_base])
                cost /= rate_of_work
                for (qk = 1; qk <= 3; qk++) e[qk] = err[kn, qk] + err[kr, qk] + err[ks, qk]
                if (max3(e[1], e[2], e[3]) <= target && (best < 0 || cost < best)) {
                    best = cost; bn = Ns[a]; br = Rs[b]; bs = Ss[c]
                    be1 = e[1]; be2 = e[2]; be3 = e[3]
                }
            }
            if (best < 0)
                printf "| %g %% | %s | not reached with the settings measured | | | | |\n", 100 * target, t
            else
                printf "| %g %% | %s | %d | %g | %g | %.0f | %s / %s / %s |\n", 100 * target, t, bn, br,
                       bs, best, pct(be1), pct(be2), pct(be3)
        }
    }
    print ""
    print "## How to read it"
    print ""
    print "- The error of ν is absolute (|ν − ν_ref|, shown ×100 and held to the same 1, 2 and 5 " \
          "targets: 5 % means within 0.05 of the reference): at 200 MPa ν is close to zero, " \
          "where a relative error says nothing. E and q errors are relative."
    print "- Errors are relative to each sweep's reference, not to a converged value: the " \
          "references carry their own error (the base specimen's size, the slowest rate's " \
          "dynamics, the smallest factor's time step). The trend of each sweep shows how far " \
          "its reference still is from convergence."
    print "- The estimate for a combined setting adds the errors each factor shows alone and " \
          "multiplies the cost ratios; it ignores interactions between the factors. Check the " \
          "setting chosen by running it against a finer one."
    print "- Sweep (a) uses a different packing for each sphere count, and below the " \
          "reference three specimens per count: the packing loaded along z, x and y " \
          "(`REPORT_TURNS`). E, ν and q are their means, the errors the root mean square of " \
          "each specimen's error: what one run should expect, specimen scatter included. The " \
          "reference is one specimen: its own scatter is in every error of (a)."
    print "- Wall times depend on the machine and its load; the cost ratios between settings " \
          "are more portable than the seconds."
    print ""
    print "The same report for the segmentation window size: `make segmentation-report` " \
          "(pipelines/segmentation-report.mk; it writes build/segmentation-report/)."
}
