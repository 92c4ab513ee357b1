"""docs/results.md's first-part tables (At a glance, Tables I, II, IV and the other worlds).

Usage: python3 docs/tools/results_tables.py DIR

DIR holds one sweep directory per world, each written by the commands at the top of
docs/results.md with `--out DIR/NAME` (NAME: paper-528, paper-obstacles, open-400,
room-corridor, experiment-16, stage-cave, stage-hospital, lab-rooms, paper-targets); each
table is read from that sweep's runs.jsonl journal.
"""
import json, statistics as st, sys, os
OUT = sys.argv[1] if len(sys.argv) > 1 else 'runs'
PAPER_T1 = {1: 20.51, 2: 11.62, 3: 8.56, 4: 6.73, 5: 5.97, 6: 5.0, 7: 4.42, 8: 4.37, 9: 4.09, 10: 4.0,
            11: 3.83, 12: 3.71, 13: 3.56, 14: 3.57, 15: 3.31}
PAPER_T4 = {1: 1.03, 2: 0.63, 3: 0.32}
PAPER_T2 = {1: 11.95, 3: 3.61, 5: 2.58, 10: 1.6}

def runs(name):
    return [json.loads(l) for l in open(f'{OUT}/{name}/runs.jsonl')]

def groups(name):
    g = {}
    for r in runs(name):
        g.setdefault((r['robots'], r['algorithm']), []).append(r['summary'])
    return g

def pct(x): return f'{100 * x:.1f} %'

def ended(s): return s['outcome'] in ('complete', 'finished_incomplete')

def row(n, a, ss, paper=None):
    t = [s['sim_time_s'] / 60 for s in ss if ended(s)]
    cov = [s['area_coverage'] for s in ss]
    vc = [s['vertex_coverage'] for s in ss]
    k = len(ss)
    cells = [str(n), f'`{a}`', f'{st.mean(t):.2f}' if t else '—']
    if paper is not None:
        cells.append(str(paper.get(n, '')) if a == 'trisearch' else '')
    cells += [f'{sum(ended(s) for s in ss)}/{k}', f"{sum(s['outcome'] == 'complete' for s in ss)}/{k}",
              pct(min(cov)), pct(st.mean(cov)), f'{sum(c >= 0.999 for c in cov)}/{k}',
              pct(min(vc)), pct(st.mean(vc)), f"{sum(s['grids'] == 1 for s in ss)}/{k}",
              f"{st.mean(s['grids_final'] for s in ss):.1f}"]
    return '| ' + ' | '.join(cells) + ' |'

def explore(name, paper=None):
    g = groups(name)
    head = '| robots | variant | mission time, mean (min) |' + (' paper (min) |' if paper else '') + \
        ' ended by itself | complete | area coverage min | mean | runs ≥ 99.9 % | vertex coverage min | mean | one grid after stage 1 | grids at the end, mean |'
    print(head)
    print('|' + '---|' * (head.count('|') - 1))
    for n in sorted({k[0] for k in g}):
        for a in ('trisearch', 'paper'):
            if (n, a) in g:
                print(row(n, a, g[(n, a)], paper))
    print()

def glance(name, label, sizes):
    g = groups(name)
    for a in ('trisearch', 'paper'):
        ss = [s for (n, al), v in g.items() if al == a for s in v]
        cov = [s['area_coverage'] for s in ss]
        k = len(ss)
        print(f"| {label} | {sizes} | `{a}` | {k} | {sum(ended(s) for s in ss)}/{k} | {sum(s['outcome']=='complete' for s in ss)}/{k} | {pct(min(cov))} | {pct(st.mean(cov))} | {sum(c >= 0.999 for c in cov)}/{k} | {pct(st.mean(s['vertex_coverage'] for s in ss))} | {sum(s['grids']==1 for s in ss)}/{k} |")

def targets(name):
    g = groups(name)
    print('| robots | paper\'s Table II | `paper` | `trisearch` | `trisearch` min – max | all found |')
    print('|---|---|---|---|---|---|')
    for n in sorted({k[0] for k in g}):
        def found(a):
            return [s for s in g[(n, a)] if s['targets_found'] == s['targets_total']]
        tt = [max(s['target_times_s']) / 60 for s in found('trisearch')]
        tp = [max(s['target_times_s']) / 60 for s in found('paper')]
        print(f"| {n} | {PAPER_T2.get(n, '')} | {st.mean(tp):.2f} | {st.mean(tt):.2f} | {min(tt):.2f} – {max(tt):.2f} | {len(tt)}/{len(g[(n,'trisearch')])} · {len(tp)}/{len(g[(n,'paper')])} |")
    print()

if __name__ == '__main__':
    print('## At a glance\n')
    for name, label, sizes in [('paper-528', 'paper-528', '1–15'), ('paper-obstacles', 'paper-obstacles', '3,8,15'),
                               ('open-400', 'open-400', '3,8,15'), ('experiment-16', 'experiment-16', '1,2,3'),
                               ('room-corridor', 'room-corridor', '3,8,15'), ('stage-cave', 'stage-cave', '3,8,15'),
                               ('stage-hospital', 'stage-hospital', '3,8,15')]:
        glance(name, label, sizes)
    print()
    for name, paper in [('paper-528', PAPER_T1), ('paper-obstacles', None), ('open-400', None),
                        ('room-corridor', None), ('experiment-16', PAPER_T4), ('stage-cave', None),
                        ('stage-hospital', None), ('lab-rooms', None)]:
        print(f'### {name}\n')
        explore(name, paper)
    targets('paper-targets')
