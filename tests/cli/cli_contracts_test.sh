#!/usr/bin/env bash
# Pins the smasense-cli contracts that scripts rely on. Usage: cli_contracts_test.sh <smasense-cli> <workdir>
set -u
CLI="$1"; W="$2"
rm -rf "$W"; mkdir -p "$W"; cd "$W" || exit 1
pass=0; fail=0
check() { # name, condition (as a command)
  if eval "$2"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAILED: $1"; fi
}
json_has() { python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if all(k in d for k in '$2'.split()) else 1)"; }

# Usage errors exit 2, input errors exit 1.
"$CLI" >/dev/null 2>&1; check "no command exits 2" "[ $? -eq 2 ]"
"$CLI" simulate --bogus >/dev/null 2>&1; check "unknown option exits 2" "[ $? -eq 2 ]"
"$CLI" simulate --dt abc >/dev/null 2>&1; check "bad number exits 2" "[ $? -eq 2 ]"
"$CLI" simulate --waveform /nonexistent.json >/dev/null 2>err.txt; rc=$?
check "missing waveform file exits 1" "[ $rc -eq 1 ]"
check "missing waveform error names the file" "grep -q nonexistent.json err.txt"
for sub in simulate estimate "params show" "params check"; do
  $CLI $sub --help >/dev/null 2>&1; check "$sub --help exits 0" "[ $? -eq 0 ]"
done

# simulate: summary JSON keys and the recording's columns.
"$CLI" simulate --params thesis-table-3.1 --system spring --waveform thesis-full --out full.csv --json > sim.json
check "simulate --json exits 0" "[ $? -eq 0 ]"
check "simulate JSON keys" "json_has sim.json 'sigma_max_MPa T_max_C sigma_final_MPa delta_min_mm delta_max_mm R_min_ohm R_max_ohm'"
check "sigma_max near the thesis" "python3 -c \"import json; d=json.load(open('sim.json')); assert abs(d['sigma_max_MPa']-155.4) < 1.554\""
check "recording header" "grep -q '^t_s,V_cmd_V,V_T_V,V_sma_V,R_meas_ohm,delta_meas_mm,T_true_C,sigma_true_MPa,xi_true,xiS_true,R_true_ohm,delta_true_mm' full.csv"
check "recording metadata" "grep -q '^# start_time_utc: ' full.csv && grep -q '^# params: thesis-table-3.1' full.csv"
"$CLI" simulate --waveform thesis-full --system beam --json > beam.json
check "beam simulates" "[ $? -eq 0 ] && json_has beam.json 'sigma_max_MPa'"

# A CSV waveform works everywhere a waveform is taken.
printf 't_s,V\n0,0\n5,6\n10,0\n' > wave.csv
"$CLI" simulate --waveform wave.csv --json > csvwave.json; check "CSV waveform" "[ $? -eq 0 ]"
printf 't_s,V\n0,0\n5,6\n4,0\n' > badwave.csv
"$CLI" simulate --waveform badwave.csv >/dev/null 2>err.txt; rc=$?
check "non-ascending CSV waveform exits 1 naming file and line" "[ $rc -eq 1 ] && grep -q 'badwave.csv:4' err.txt"

# params show | check
"$CLI" params show thesis-table-3.1 > p.json; check "params show" "[ $? -eq 0 ] && json_has p.json 'material spring beam initial_state'"
"$CLI" params check p.json >/dev/null; check "valid set passes check" "[ $? -eq 0 ]"
python3 - <<'PY'
import json
d = json.load(open('p.json'))
d['material']['Mf_C'] = 70   # above Ms
d['material']['Da_MPa'] = -1
json.dump(d, open('bad.json', 'w'))
PY
"$CLI" params check bad.json > /dev/null 2>err.txt; rc=$?
check "invalid set exits 1" "[ $rc -eq 1 ]"
check "check names every bad field" "grep -q 'material.Mf_C' err.txt && grep -q 'material.Da_MPa' err.txt"
printf '{"name": "x", "material": {\n  "Cva_J_per_K_mm3": 5e-3,,\n}}' > broken.json
"$CLI" params check broken.json > /dev/null 2>err.txt; rc=$?
check "malformed JSON names the line" "[ $rc -eq 1 ] && grep -q 'broken.json:2' err.txt"

# estimate: metrics JSON keys, estimates CSV, bad recordings.
"$CLI" estimate --in full.csv --filter all --json > est.json; check "estimate all exits 0" "[ $? -eq 0 ]"
check "estimate JSON per filter" "python3 -c \"import json; d=json.load(open('est.json'))['filters']; assert 'selfsense' in d and 'openloop' in d; assert all(k in d['selfsense'] for k in ['rmse_mm','max_err_mm','mean_nis','us_per_step','rmse_true_mm','max_err_true_mm','cover2sigma_true'])\""
"$CLI" estimate --in full.csv --filter selfsense --out est.csv > /dev/null; check "estimate --out" "[ $? -eq 0 ] && head -40 est.csv | grep -q 'T_est_C,sigma_est_MPa,xi_est,xiS_est,delta_est_mm'"
check "estimate --out: learned parameters with their sds" "head -40 est.csv | grep -q 'h_scale_est,.*,h_scale_sd,cv_scale_sd'"
"$CLI" estimate --in full.csv --filter nosuch > /dev/null 2>&1; check "unknown filter exits 2" "[ $? -eq 2 ]"
printf 't_s,V_sma_V,R_meas_ohm\n0,0,19.9\n0.01,0.1,abc\n' > badrec.csv
"$CLI" estimate --in badrec.csv > /dev/null 2>err.txt; rc=$?
check "malformed recording exits 1 naming file and line" "[ $rc -eq 1 ] && grep -q 'badrec.csv:3' err.txt"
printf 't_s,V_sma_V\n0,0\n' > nocol.csv
"$CLI" estimate --in nocol.csv > /dev/null 2>err.txt; rc=$?
check "missing column names it" "[ $rc -eq 1 ] && grep -q 'R_meas_ohm' err.txt"
head -c -20 full.csv > cut.csv
"$CLI" estimate --in cut.csv --filter openloop > /dev/null 2>err.txt; rc=$?
check "cut-off recording opens with a warning" "[ $rc -eq 0 ] && grep -qi 'warning' err.txt"

# bayes-oracle: JSON keys, the oracle knows R_s, bad settings.
"$CLI" bayes-oracle --waveform square-2s --samples 16 --stages 1 --final-samples 16 --threads 1 --json > oracle.json
check "bayes-oracle --json exits 0" "[ $? -eq 0 ]"
check "bayes-oracle JSON keys" "json_has oracle.json 'rmse_true_mm max_err_true_mm rmse_true_mm_halves min_ess theta_true posterior_mean posterior_sd plant_runs'"
"$CLI" bayes-oracle --waveform square-2s --samples 16 --stages 1 --final-samples 16 --threads 1 --out oracle.csv > /dev/null
check "bayes-oracle --out writes the estimate per sample" "head -1 oracle.csv | grep -q '^t_s,delta_oracle_mm,delta_true_mm,ess,delta_oracle_sd_mm$' && [ \$(wc -l < oracle.csv) -gt 100 ]"
check "bayes-oracle counts its plant runs" "python3 -c \"import json; assert json.load(open('oracle.json'))['plant_runs'] == 32\""
"$CLI" bayes-oracle --waveform square-2s --samples 16 --stages 1 --final-samples 16 --threads 1 --unknowns 5 --smoothed --json > oracle5.json
check "bayes-oracle --unknowns 5 learns R_s and the stiffness too" "[ $? -eq 0 ] && python3 -c \"import json; d=json.load(open('oracle5.json')); o=json.load(open('oracle.json')); assert d['unknowns'] == 5 and d['learned'] == ['ln_h_scale','ln_cv_scale','dTtr_C','Rs_ohm','ln_Ks_scale'] and o['unknowns'] == 3 and o['learned'] == ['ln_h_scale','ln_cv_scale','dTtr_C']; assert d['posterior_sd']['Rs_ohm'] > 0 and o['posterior_sd']['Rs_ohm'] == 0 and o['posterior_mean']['ln_Ks_scale'] == o['theta_true']['ln_Ks_scale']; assert 'smoothed_rmse_true_mm' in d and 'series_heating_ohm' in d\""
"$CLI" bayes-oracle --unknowns 4 > /dev/null 2>err.txt; rc=$?
check "bayes-oracle --unknowns 4 exits 2 naming the option" "[ $rc -eq 2 ] && grep -q -- '--unknowns' err.txt"
"$CLI" bayes-oracle --waveform square-2s --samples 16 --stages 1 --final-samples 16 --threads 1 --unknowns 5 --prior selfsense --json > oracle5s.json
check "bayes-oracle --prior selfsense names its prior" "[ $? -eq 0 ] && python3 -c \"import json; d=json.load(open('oracle5s.json')); o=json.load(open('oracle5.json')); assert d['prior'] == 'selfsense' and o['prior'] == 'set' and d['unknowns'] == 5\""
"$CLI" bayes-oracle --prior selfsense > /dev/null 2>err.txt; rc=$?
check "bayes-oracle --prior selfsense without --unknowns 5 exits 2 naming the options" "[ $rc -eq 2 ] && grep -q -- '--unknowns 5' err.txt"
"$CLI" bayes-oracle --samples 3 > /dev/null 2>err.txt; rc=$?
check "bayes-oracle too few samples exits 2 naming the option" "[ $rc -eq 2 ] && grep -q -- '--samples' err.txt"

# run --record-truth and evaluate (built with the devices: the simulated rig).
if "$CLI" run --help >/dev/null 2>&1; then
  # identifiability on the rig's noise: blind where the rig reports no R, the wire cases present.
  "$CLI" identifiability --chain rig --waveform thesis-full --json > idrig.json
  check "identifiability --chain rig JSON" "python3 -c \"import json; d=json.load(open('idrig.json')); assert d['chain'] == 'rig' and 0 < d['samples_without_R'] < d['samples']; assert 0 < d['rig_noise_ohm']['min'] <= d['rig_noise_ohm']['median'] <= d['rig_noise_ohm']['max']; b={x['prior'] for x in d['bounds']}; assert {'A', 'A+wire', 'A+rho', 'A+sigma0'} <= b\""
  "$CLI" identifiability --chain rig --rig /nonexistent-rig.json >/dev/null 2>err.txt; rc=$?
  check "identifiability --chain rig with a missing rig file exits 1 naming it" "[ $rc -eq 1 ] && grep -q nonexistent-rig.json err.txt"
  "$CLI" run --rig simulated --waveform square-2s --filter openloop --as-fast-as-possible --record-truth --quiet --out rt.csv > /dev/null 2>err.txt
  check "run --record-truth exits 0" "[ $? -eq 0 ]"
  check "run --record-truth writes the truth columns" "grep -m1 '^t_s,' rt.csv | grep -q 'T_true_C,sigma_true_MPa,xi_true,xiS_true,R_true_ohm,delta_true_mm'"
  # The default simulated rig is seeded: selfsense reaches 0.0113 mm RMSE against its truth here.
  "$CLI" estimate --in rt.csv --filter selfsense --json > rt.json
  check "a simulated-rig recording is scored against its truth" "python3 -c \"import json; d=json.load(open('rt.json'))['filters']['selfsense']; assert d['rmse_true_mm'] < 0.025 and 0 <= d['cover1sigma_true'] <= d['cover2sigma_true'] <= 1\""
  printf '{"name": "sim-file", "daq": {"type": "simulated"}, "drive": {"sense_voltage_V": 1.0}}' > simrig.json
  "$CLI" run --rig simrig.json --waveform square-2s --filter openloop --as-fast-as-possible --record-truth --quiet --out rf.csv > /dev/null 2>&1
  check "run --record-truth on a rig file with a simulated DAQ" "[ $? -eq 0 ] && grep -m1 '^t_s,' rf.csv | grep -q 'delta_true_mm'"
  "$CLI" run --rig full.csv --record-truth --out x.csv > /dev/null 2>err.txt; rc=$?
  check "--record-truth on a replay exits 2" "[ $rc -eq 2 ] && grep -q 'record-truth' err.txt"
  "$CLI" evaluate --plants matched,h0.9 --waveforms square-2s --seeds 1 --threads 2 --quiet --json > ev.json
  check "evaluate --json exits 0" "[ $? -eq 0 ]"
  check "evaluate JSON: runs, pooled, verdict" "python3 -c \"import json; d=json.load(open('ev.json')); assert len(d['runs']) == 2; p=d['pooled']; assert set(p) == {'selfsense','openloop'}; assert all(k in p['selfsense'] for k in ['rmse_true_mm','max_err_true_mm','cover1sigma_true','cover2sigma_true','mean_nis','us_per_step']); assert 'runs_passed' in d['verdict'] and 'band_pass' in d['verdict']\""
  "$CLI" evaluate --chain constant --plants matched --waveforms square-2s --seeds 1 --quiet > ev.txt
  check "evaluate --chain constant prints the table" "[ $? -eq 0 ] && grep -q '^pooled:' ev.txt && grep -q 'targets (selfsense)' ev.txt"
  "$CLI" evaluate --chain constant --plants h0.9 --waveforms square-2s --seeds 1 --quiet --json --save-runs runs > ev2.json
  check "evaluate --save-runs writes each run with the truth and the band" "[ $? -eq 0 ] && head -n 40 runs/h0.9_square-2s_seed1.csv | grep -v '^#' | head -n 1 | grep -q 'delta_true_mm.*delta_selfsense_mm,delta_sd_selfsense_mm,zone_selfsense'"
  check "evaluate --save-runs: the saved run scores as evaluate did" "\"$CLI\" estimate --in runs/h0.9_square-2s_seed1.csv --params thesis-table-3.1 --filter selfsense --r 0.0025 --json > est2.json && python3 -c \"import json; a=json.load(open('ev2.json'))['runs'][0]['filters']['selfsense']['rmse_true_mm']; e=json.load(open('est2.json')); b=e['filters']['selfsense']['rmse_true_mm']; assert abs(a-b) < 1e-9, (a, b)\""
  "$CLI" bayes-oracle --in runs/h0.9_square-2s_seed1.csv --plant h0.9 --samples 64 --stages 1 --final-samples 64 --json > oracle3.json 2> /dev/null
  check "bayes-oracle --in judges a saved run, the plant named as a case" "[ $? -eq 0 ] && python3 -c \"import json; d=json.load(open('oracle3.json')); assert d['in'] == 'runs/h0.9_square-2s_seed1.csv' and abs(d['theta_true']['ln_h_scale'] - __import__('math').log(0.9)) < 1e-9 and d['samples'] == 3001\""
  "$CLI" bayes-oracle --in runs/h0.9_square-2s_seed1.csv --plant h0.9 --samples 64 --stages 1 --final-samples 64 --unknowns 5 --smoothed --json > oracle4.json 2> /dev/null
  check "bayes-oracle --in --unknowns 5 --smoothed on a saved run" "[ $? -eq 0 ] && python3 -c \"import json; d=json.load(open('oracle4.json')); assert d['unknowns'] == 5 and d['posterior_sd']['Rs_ohm'] > 0 and d['smoothed_ess'] >= 1\""
  "$CLI" bayes-oracle --in runs/h0.9_square-2s_seed1.csv --plant prior > /dev/null 2>&1; check "bayes-oracle --plant prior exits 2" "[ $? -eq 2 ]"
  "$CLI" evaluate --plants h0.8 > /dev/null 2>err.txt; rc=$?
  check "evaluate unknown plant exits 2 naming it" "[ $rc -eq 2 ] && grep -q 'h0.8' err.txt"
  "$CLI" evaluate --chain wire > /dev/null 2>&1; check "evaluate bad chain exits 2" "[ $? -eq 2 ]"
fi

# calibrate wire: --in repeats; a recording without the laser is an input error naming the file.
"$CLI" calibrate wire --params thesis-table-3.1 --out cw.json > /dev/null 2>&1; check "calibrate wire without --in exits 2" "[ $? -eq 2 ]"
printf 't_s,V_sma_V,R_meas_ohm\n0,1,20\n' > nolaser.csv
"$CLI" calibrate wire --in full.csv --in nolaser.csv --params thesis-table-3.1 --out cw.json > /dev/null 2>err.txt; rc=$?
check "calibrate wire without the laser exits 1" "[ $rc -eq 1 ]"
check "calibrate wire names the file and the column" "grep -q 'nolaser.csv.*delta_meas_mm' err.txt"
check "calibrate wire writes nothing on bad input" "[ ! -e cw.json ]"
"$CLI" calibrate wire --in full.csv --params thesis-table-3.1 --fix bogus --out cw.json > /dev/null 2>&1; check "calibrate wire --fix unknown key exits 2" "[ $? -eq 2 ]"

# Batch (issue 24): several --in and folders, one table / JSON / CSV, bad recordings named and skipped.
mkdir -p batch && cp full.csv batch/one.csv && cp badrec.csv batch/two.csv
"$CLI" simulate --waveform square-2s --seed 3 --out sq.csv > /dev/null
"$CLI" estimate --in sq.csv --in batch --in sq.csv --filter all --json > batch.json 2> err.txt; rc=$?
check "estimate batch with a bad recording exits 1" "[ $rc -eq 1 ]"
check "estimate batch: a row per recording and filter, the bad one skipped by name, the repeat noted" "python3 -c \"import json; d=json.load(open('batch.json')); assert d['recordings'] == 2; assert len(d['rows']) == 14 and {r['in'] for r in d['rows']} == {'sq.csv', 'batch/one.csv'}; assert [s['in'] for s in d['skipped']] == ['batch/two.csv'] and 'badrec' not in d['skipped'][0]['error'] and 'two.csv:3' in d['skipped'][0]['error']; assert any('named twice' in w for w in d['warnings'])\""
"$CLI" estimate --in sq.csv --in batch/one.csv --filter openloop --out batch.csv > batch.txt 2> err.txt
check "estimate batch --out: one CSV row per recording and filter" "[ $? -eq 0 ] && head -1 batch.csv | grep -q '^in,filter,params,system,steps,us_per_step,rmse_mm' && [ \$(wc -l < batch.csv) -eq 3 ] && grep -q 'sq.csv' batch.txt && grep -q 'batch/one.csv' batch.txt"
"$CLI" estimate --in full.csv --filter ukf --r 1e-6 --json > warn.json 2> /dev/null
check "estimate: a mean NIS outside the chi-square band is in the filter's warnings" "python3 -c \"import json; d=json.load(open('warn.json')); assert any('mean NIS' in w for w in d['filters']['ukf']['warnings']); assert any(w.startswith('ukf: mean NIS') for w in d['warnings'])\""
"$CLI" estimate --in full.csv --filter ukf --r 1e-6 > /dev/null 2> err.txt
check "estimate: the suspect result is a warning line" "grep -q '^warning: ukf: mean NIS' err.txt"
"$CLI" calibrate noise --in full.csv --nominal-ohm 20 --json > noise.json 2> /dev/null
check "calibrate noise on a heated recording warns" "python3 -c \"import json; w=json.load(open('noise.json'))['warnings']; assert any('not a constant-resistance recording' in x and 'record a known resistor' in x for x in w)\""
"$CLI" calibrate noise --in full.csv --in sq.csv --in batch --nominal-ohm 20 --out noise.csv > noise.txt 2> err.txt; rc=$?
check "calibrate noise batch: a CSV row per recording, the bad one named" "[ $rc -eq 1 ] && [ \$(wc -l < noise.csv) -eq 5 ] && grep -q '^skipped: batch/two.csv:3' err.txt && grep -q 'noise of 3 recording' noise.txt"
"$CLI" calibrate heat --in sq.csv --params thesis-table-3.1 --substep 0.005 > heat.txt 2>&1
check "calibrate heat without --out prints the fit and writes nothing" "[ $? -eq 0 ] && grep -q 'rmse' heat.txt && grep -q 'not written' heat.txt"
touch taken.json
"$CLI" calibrate heat --in sq.csv --params thesis-table-3.1 --out taken.json > /dev/null 2> err.txt; rc=$?
check "an existing --out names --force" "[ $rc -eq 1 ] && grep -q -- '--force' err.txt"
"$CLI" calibrate noise --help > help.txt
check "--help marks required options" "grep -q -- '--in <rec.csv|dir>  (required)' help.txt && grep -q -- '--nominal-ohm <R>  (required)' help.txt"
"$CLI" calibrate noise --in full.csv > /dev/null 2> err.txt; rc=$?
check "a missing required option exits 2 naming it" "[ $rc -eq 2 ] && grep -q -- '--nominal-ohm is required' err.txt"
"$CLI" calibrate stiffness --in a.csv --in b.csv > /dev/null 2> err.txt; rc=$?
check "a repeated single --in is refused, not cut to the last" "[ $rc -eq 2 ] && grep -q 'given 2 times' err.txt"
"$CLI" params list --json > plist.json
check "params list --json" "python3 -c \"import json; d=json.load(open('plist.json')); assert [p['name'] for p in d['params']][:1] == ['thesis-table-3.1'] and all(p['description'] for p in d['params'])\""
"$CLI" bayes-oracle --waveform square-2s --samples 16 --stages 1 --final-samples 16 --threads 1 --json > oracle2.json 2> err.txt
check "bayes-oracle warns below its trusted effective sample size" "grep -q 'least effective sample size' err.txt && python3 -c \"import json; assert any('effective sample size' in w for w in json.load(open('oracle2.json'))['warnings'])\""

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
