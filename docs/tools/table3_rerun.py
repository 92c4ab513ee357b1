"""docs/results.md's "Table III rerun" tables from the 20-seed sweeps.

Usage: python3 docs/tools/table3_rerun.py DIR

DIR holds the sweep directories the section's commands write with `--out DIR/NAME`
(NAME: open-400, open-400-levy, paper-528, paper-528-levy, open-400-targets,
paper-targets); each table is read from the sweeps' runs.jsonl journals.
"""
import json, statistics as st, sys, os
OUT = sys.argv[1] if len(sys.argv) > 1 else 'runs'

def runs(name):
    p = f'{OUT}/{name}/runs.jsonl'
    if not os.path.exists(p):
        return []
    return [json.loads(l) for l in open(p)]

def label(s):
    a = s['algorithm']
    if a == 'levy' and 'alpha' in s.get('params', {}):
        a += f" α = {s['params']['alpha']:g}"
    return a

def cell_time(group, key):
    n = len(group)
    times = [g['summary']['area_coverage_times_s'].get(key) for g in group]
    k = sum(t is not None for t in times)
    ordered = sorted(t if t is not None else float('inf') for t in times)
    med = st.median(ordered) if n else float('nan')
    if med == float('inf'):
        ends = [g['summary']['area_coverage_times_s']['censored_at_s'] for g in group]
        return f'>{st.median(ends):.0f} ({k}/{n})'
    return f'{med:.0f}' + ('' if k == n else f' ({k}/{n})')

def grouped(names):
    """The runs of the sweeps `names` by (algorithm label, robots), and the labels in order of appearance."""
    groups = {}
    for name in names:
        for r in runs(name):
            groups.setdefault((label(r['summary']), r['robots']), []).append(r)
    return groups, list(dict.fromkeys(a for a, _ in groups))

def explore_table(names, sizes=(1, 5, 10)):
    groups, algos = grouped(names)
    lines = ['| algorithm | 90 %, 1 robot | 5 robots | 10 robots | 99 %, 1 robot | 5 robots | 10 robots | area at the end, 1 / 5 / 10 |',
             '|---|---|---|---|---|---|---|---|']
    for a in algos:
        cells = []
        for key in ('90', '99'):
            for n in sizes:
                g = groups.get((a, n), [])
                cells.append(cell_time(g, key) if g else '—')
        ends = []
        for n in sizes:
            g = groups.get((a, n), [])
            ends.append(f"{100 * st.mean(x['summary']['area_coverage'] for x in g):.1f}" if g else '—')
        counts = '/'.join(str(len(groups.get((a, n), []))) for n in sizes)
        lines.append(f'| `{a}` ({counts} runs) | ' + ' | '.join(cells) + ' | ' + ' / '.join(ends) + ' % |')
    return '\n'.join(lines)

def targets_table(name, sizes=(1, 5, 10)):
    groups, algos = grouped([name])
    lines = ['| robots | ' + ' | '.join(f'`{a}`' for a in algos) + ' |', '|---|' + '---|' * len(algos)]
    for n in sizes:
        cells = []
        for a in algos:
            g = groups.get((a, n), [])
            if not g:
                cells.append('—'); continue
            found = [max(x['summary']['target_times_s']) for x in g
                     if x['summary']['targets_total'] and x['summary']['targets_found'] == x['summary']['targets_total']]
            k = len(found)
            cells.append((f'{st.mean(found):.0f}' if found else 'none') + ('' if k == len(g) else f' ({k}/{len(g)})'))
        lines.append(f'| {n} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)

def mean_99_table(names, sizes=(1, 5, 10)):
    """Mean time to 99 % over the runs that got there, with how many did (censored runs left out)."""
    groups, algos = grouped(names)
    lines = ['| algorithm | 1 robot | 5 robots | 10 robots |', '|---|---|---|---|']
    for a in algos:
        cells = []
        for n in sizes:
            g = groups.get((a, n), [])
            t = [x['summary']['area_coverage_times_s']['99'] for x in g]
            t = [v for v in t if v is not None]
            cells.append((f'{st.mean(t):.0f}' if t else 'none') + f' ({len(t)}/{len(g)})')
        lines.append(f'| `{a}` | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)

if __name__ == '__main__':
    for world in ('open-400', 'paper-528'):
        print(f'\n**{world}**\n')
        print(explore_table([world, world + '-levy']))
        print(f'\n**{world}: mean time to 99 % over the runs that got there**\n')
        print(mean_99_table([world, world + '-levy']))
    for name in ('open-400-targets', 'paper-targets'):
        print(f'\n**{name}**\n')
        print(targets_table(name))
