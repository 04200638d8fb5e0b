# paired.py COHORT A.csv B.csv: per-subject MAE difference A - B on the joints both measured (thumb CMC out), bootstrap over subjects
import csv, random, statistics, sys
cohort, a, b = sys.argv[1:4]
truth = {(r['subject'], r['finger'], r['joint']): float(r['angle_deg']) for r in csv.DictReader(open(cohort + '/truth_angles.csv'))}
def load(p):
    return {(r['subject'], r['finger'], r['joint']): float(r['angle_deg']) for r in csv.DictReader(open(p)) if r['angle_deg'] and r['joint'] != 'CMC'}
A, B = load(a), load(b)
keys = [k for k in A if k in B and k in truth]
subj = sorted({k[0] for k in keys})
d = {s: statistics.mean(abs(A[k] - truth[k]) for k in keys if k[0] == s) - statistics.mean(abs(B[k] - truth[k]) for k in keys if k[0] == s) for s in subj}
rng = random.Random(1); draws = sorted(statistics.mean(d[rng.choice(subj)] for _ in subj) for _ in range(2000))
print('%d subjects, %d joints: MAE A - B %.2f (95%% %.2f to %.2f), A better in %d' % (len(subj), len(keys), statistics.mean(d.values()), draws[49], draws[1949], sum(v < 0 for v in d.values())))
