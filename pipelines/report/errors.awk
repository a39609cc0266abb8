# SPDX-License-Identifier: GPL-3.0-or-later
# errors.csv from runs.csv: each setting of the one-factor sweeps, with its errors against that
# sweep's reference (most spheres, slowest rate, smallest safety factor): relative for E and q,
# absolute for Poisson's ratio, which is near zero at high confinement (a relative error of
# ν = 0.01 against 0.005 says nothing about the curve). A sphere count run on several specimens
# (its packing turned, report.mk) gets the root mean square of their errors (what one run should
# expect, its specimen-to-specimen scatter included) and their mean values, steps and wall time.
# usage: awk -F, -v base_spheres=N -v base_rate=R -v base_safety=S -f errors.awk runs.csv
function abs(x) { return x < 0 ? -x : x }
function rel(x, ref) { return ref == 0 ? "nan" : abs(x / ref - 1) }
NR == 1 { next }
{
    n++; test[n] = $1; N[n] = $2 + 0; rate[n] = $3 + 0; safety[n] = $4 + 0; wall[n] = $5
    steps[n] = $6
    E[n] = $7; nu[n] = $8; q[n] = $9
    unturned = $11 == 1
    sweeps[n] = ""
    if (rate[n] == base_rate && safety[n] == base_safety) sweeps[n] = sweeps[n] " spheres"
    if (unturned && N[n] == base_spheres && safety[n] == base_safety) sweeps[n] = sweeps[n] " strain_rate"
    if (unturned && N[n] == base_spheres && rate[n] == base_rate) sweeps[n] = sweeps[n] " time_step_safety"
}
function value(i, sweep) {
    return sweep == "spheres" ? N[i] : sweep == "strain_rate" ? rate[i] : safety[i]
}
function better(i, j, sweep) { # run i more accurate than run j in this sweep
    return sweep == "spheres" ? N[i] > N[j] : value(i, sweep) < value(j, sweep)
}
function mean(key, what) { return sum[key, what] / count[key] }
function rms(key, what) { return sum[key, what] == "nan" ? "nan" : sprintf("%.6g", sqrt(sum[key, what] / count[key])) }
function add_squared(key, what, e) { sum[key, what] = (e == "nan" || sum[key, what] == "nan") ? "nan" : sum[key, what] + e * e }
END {
    print "sweep,value,test,spheres,steps,wall_time_s,young_modulus_GPa,poisson_ratio," \
          "q_peak_MPa,error_young,error_poisson,error_q_peak,reference,specimens"
    split("spheres strain_rate time_step_safety", order, " ")
    for (k = 1; k <= 3; k++) {
        sweep = order[k]
        for (i = 1; i <= n; i++) {
            if (index(sweeps[i] " ", " " sweep " ") == 0) continue
            ref = i
            for (j = 1; j <= n; j++)
                if (test[j] == test[i] && index(sweeps[j] " ", " " sweep " ") && better(j, ref, sweep))
                    ref = j
            key = sweep SUBSEP test[i] SUBSEP value(i, sweep)
            if (!(key in count)) keys[sweep, test[i]] = keys[sweep, test[i]] " " value(i, sweep)
            count[key]++
            sum[key, "steps"] += steps[i]; sum[key, "wall"] += wall[i]
            sum[key, "E"] += E[i]; sum[key, "nu"] += nu[i]; sum[key, "q"] += q[i]
            add_squared(key, "eE", rel(E[i], E[ref]))
            add_squared(key, "enu", abs(nu[i] - nu[ref]))
            add_squared(key, "eq", rel(q[i], q[ref]))
            spheres_of[key] = N[i]
            is_reference[key] = ref == i ? "yes" : "no"
            tests[test[i]] = 1
        }
    }
    # Sorted by sweep, test and value, so each sweep draws as one line.
    for (k = 1; k <= 3; k++)
        for (t in tests) {
            m = split(keys[order[k], t], v, " ")
            for (a = 1; a <= m; a++)
                for (b = a + 1; b <= m; b++)
                    if (v[b] + 0 < v[a] + 0) { x = v[a]; v[a] = v[b]; v[b] = x }
            for (a = 1; a <= m; a++) {
                key = order[k] SUBSEP t SUBSEP v[a]
                printf "%s,%s,%s,%d,%.0f,%.6g,%.6g,%.6g,%.6g,%s,%s,%s,%s,%d\n", order[k], v[a], t,
                       spheres_of[key], mean(key, "steps"), mean(key, "wall"), mean(key, "E"),
                       mean(key, "nu"), mean(key, "q"), rms(key, "eE"), rms(key, "enu"),
                       rms(key, "eq"), is_reference[key], count[key]
            }
        }
}
