#!/usr/bin/python3
"""The FDE's calibration against the simulator's truth, from `bench fdie --out DIR` runs.

Reads DIR/*/truth_scans_<fde>.csv (one per run, written by bench/fdie_bench_scan_csv.cpp) and
prints per segment type and over all runs, on converged scans with an INS/GNSS epoch:
  - the 2D RMSE of the NDT pose, the INS/GNSS state and of a per-scan oracle (the smaller of
    the two errors: the bound of any arbitrator that outputs one of them),
  - the correlation of the NDT and INS/GNSS horizontal errors,
  - the 3-dof NEES of what the FDE compares, d = NDT - INS/GNSS (its error against the
    truth: e_ndt - e_ins), against the test's position covariance P_ins + P_ndt, the share of
    scans beyond 3 sigma (chi2_3 = 14.16) and the false accepts (scans the FDE did not exclude
    with d beyond 3 sigma),
  - the 3-dof NEES of the NDT pose against the truth with ScanMatch::covariance alone
    (absolute) and with P_ins + P_ndt (relative_to_prior).
usage: scripts/fde_calibration_report.py DIR [--fde NAME] [--runs SUBSTR,...]
"""
import csv
import glob
import os
import sys

import numpy as np

THREE_SIGMA_3DOF = 14.156
ACCEPTED = ('ins_more_accurate', 'ndt_consistent', 'fused', 'ins_unusable_ndt_untested')


def load(path):
    rows = list(csv.DictReader(open(path)))
    out = {}
    for key in rows[0]:
        values = [r[key] for r in rows]
        try:
            out[key] = np.array([float(v) if v != '' else np.nan for v in values])
        except ValueError:
            out[key] = np.array(values)
    return out


def covariance(c, prefix):
    def get(a, b):
        return c[prefix + a + b] if prefix + a + b in c else c[prefix + b + a]
    axes = 'xyz'
    return np.stack([np.stack([get(axes[i], axes[j]) if i <= j else get(axes[j], axes[i])
                               for j in range(3)], -1) for i in range(3)], -2)


def nees(e, p):
    return np.einsum('ni,nij,nj->n', e, np.linalg.inv(p), e)


def band(n, dof):
    """Two-sided 95 % band of the mean NEES of n scans (normal approximation of chi2_{n dof})."""
    k = n * dof
    half = 1.96 * np.sqrt(2.0 * k)
    return (k - half) / n, (k + half) / n


def table(c, label):
    usable = (c['converged'] == 1) & np.isfinite(c['ins_e']) & np.isfinite(c['ins_xx'])
    e_ndt = np.stack([c['ndt_e'], c['ndt_n'], c['ndt_u']], -1)
    e_ins = np.stack([c['ins_e'], c['ins_n'], c['ins_u']], -1)
    p_ndt, p_ins = covariance(c, 'cov_'), covariance(c, 'ins_')
    accepted = np.isin(c['reason'], ACCEPTED)
    print('\n%s\n' % label)
    print('| segment | scans | NDT 2D RMSE [m] | INS/GNSS 2D RMSE [m] | oracle 2D RMSE [m] | '
          'corr(e_ndt, e_ins) | NEES of d vs P_ins+P_ndt [95 % band] | d > 3 sigma [%] | '
          'accepted [%] | false accepts [% of accepted] | NDT NEES, absolute | '
          'NDT NEES, P_ins+P_ndt |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    for segment in sorted(set(c['segment'][usable])) + ['all']:
        m = usable & ((c['segment'] == segment) if segment != 'all' else True)
        if m.sum() < 3:
            continue
        a = np.linalg.norm(e_ndt[m, :2], axis=1)
        b = np.linalg.norm(e_ins[m, :2], axis=1)
        d = e_ndt[m] - e_ins[m]
        v = nees(d, p_ins[m] + p_ndt[m])
        lo, hi = band(m.sum(), 3)
        acc = accepted[m]
        fa = np.sum(acc & (v > THREE_SIGMA_3DOF))
        print('| %s | %d | %.3f | %.3f | %.3f | %.2f | %.2f [%.2f, %.2f] %s | %.1f | %.1f | %d (%.1f) | '
              '%.1f | %.2f |' % (
                  segment, m.sum(), np.sqrt(np.mean(a**2)), np.sqrt(np.mean(b**2)),
                  np.sqrt(np.mean(np.minimum(a, b)**2)),
                  np.corrcoef(e_ndt[m, :2].ravel(), e_ins[m, :2].ravel())[0, 1],
                  v.mean(), lo, hi, 'in' if lo <= v.mean() <= hi else 'out',
                  100 * np.mean(v > THREE_SIGMA_3DOF), 100 * acc.mean(), fa,
                  100 * fa / max(acc.sum(), 1), nees(e_ndt[m], p_ndt[m]).mean(),
                  nees(e_ndt[m], p_ins[m] + p_ndt[m]).mean()))


def main(argv):
    if len(argv) < 2 or argv[1] in ('-h', '--help'):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    fde, runs = 'ndt_fdie', None
    args = argv[2:]
    while args:
        flag, value, args = args[0], args[1], args[2:]
        if flag == '--fde':
            fde = value
        elif flag == '--runs':
            runs = value.split(',')
        else:
            print('unknown option ' + flag, file=sys.stderr)
            return 2
    paths = sorted(glob.glob(os.path.join(argv[1], '*', 'truth_scans_%s.csv' % fde)))
    if runs:
        paths = [p for p in paths if any(p.split(os.sep)[-2].endswith('_' + r) for r in runs)]
    if not paths:
        print('no truth_scans_%s.csv under %s' % (fde, argv[1]), file=sys.stderr)
        return 1
    loaded = [load(p) for p in paths]
    for path, c in zip(paths, loaded):
        table(c, 'run ' + path.split(os.sep)[-2])
    merged = {k: np.concatenate([c[k] for c in loaded]) for k in loaded[0]}
    table(merged, 'all %d runs' % len(loaded))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
