#!/usr/bin/python3
"""A second building to check the localizer on: a floor that no setting was chosen on.

Writes into OUT a 50 m x 24 m science block (`science-block.toml`: four labs, a lobby with
glass doors, eight offices, a lecture hall, two seminar rooms, toilets, stairs and a workshop
around an east-west corridor and a north-south one; 16 APs of 3 BSSIDs each, K = 48; 49
survey points), with the default building's materials, and the default scenario's
experiment on it (`scenario.toml`: scenarios/three-months.toml with this floor's route, the
same kinds of AP change on its APs, its furniture and posters changed), plus three copies
that keep only some of day 90's AP changes, as issue 12's table has them: `apnone.toml`
(none), `ap07.toml` (AP-07 removed), `ap07m13.toml` (AP-07 removed and AP-13 moved).
The layout differs from the default building's in size, corridor widths (2.5 m), rooms,
AP count and placement; nothing in it was tuned to any result. BENCHMARKS.md, "Stop 23",
gives what the default recipe does on it. Plain python3; CI does not run it.

Usage: tools/bench/second_floor.py OUT
  wivi run --scenario OUT/scenario.toml --out RUN
  wivi collect --scenario OUT/ap07.toml --day day90 --out Q
  wivi test --model RUN/model --survey RUN/survey --data Q --out R
"""
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')
if len(sys.argv) != 2:
    sys.exit(__doc__)
OUT = sys.argv[1]
os.makedirs(OUT, exist_ok=True)
src = open(os.path.join(ROOT, 'scenes', 'teaching-building.toml')).read().split('\n')
start = next(i for i,l in enumerate(src) if l.startswith('[materials.concrete]'))
end = next(i for i,l in enumerate(src) if l.startswith('[[walls]]'))
# Back to the comment block before the first material.
while start > 0 and src[start-1].startswith('#'):
    start -= 1
mat = '\n'.join(src[start:end])
out = []
w = out.append
w('name = "science-block"')
w('description = "A science block: labs, offices, a lecture hall, a lobby"')
w('outline = [[0, 0], [50, 0], [50, 24], [0, 24]]')
w('ceiling_height_m = 3.0')
w('ceiling = "ceiling_tiles"')
w('')
w(mat)
def wall(id, pts, t, m):
    w(f'[[walls]]\nid = "{id}"\npoints = {pts}\nthickness_m = {t}\nmaterial = "{m}"\n')
wall('outer', [[0,0],[50,0],[50,24],[0,24]], 0.3, 'concrete'); out[-1] = out[-1].replace('material', 'closed = true\nmaterial')
wall('S-south-W', [[0,8],[20,8]], 0.2, 'concrete_painted')
wall('S-south-E', [[28,8],[50,8]], 0.2, 'concrete_painted')
wall('S-north-W', [[0,10.5],[32,10.5]], 0.2, 'concrete_painted')
wall('S-north-E', [[34.5,10.5],[50,10.5]], 0.2, 'concrete_painted')
wall('N-west', [[32,10.5],[32,24]], 0.2, 'concrete_painted')
wall('N-east', [[34.5,10.5],[34.5,24]], 0.2, 'concrete_painted')
for x,m in [(10,'plasterboard'),(20,'concrete'),(28,'concrete'),(38,'plasterboard')]:
    wall(f'south-{x}', [[x,0],[x,8]], 0.12 if m=='plasterboard' else 0.2, m)
wall('offices-back', [[0,16],[32,16]], 0.12, 'plasterboard')
for x in range(4,32,4):
    wall(f'office-{x}', [[x,10.5],[x,16]], 0.12, 'plasterboard')
for x in (16,24):
    wall(f'north-{x}', [[x,16],[x,24]], 0.12, 'plasterboard')
wall('east-15', [[34.5,15],[50,15]], 0.2, 'concrete')
wall('east-19', [[34.5,19],[50,19]], 0.2, 'concrete')
def door(id, at, leaf='door_wood', state='open', width=0.9, ext=False, h=2.1):
    w(f'[[doors]]\nid = "{id}"\nat = {at}\nwidth_m = {width}\nheight_m = {h}\nleaf = "{leaf}"\nstate = "{state}"' + ('\nexterior = true' if ext else '') + '\n')
door('entrance-W', [23,0], 'glass_door', 'closed', 1.6, True, 2.4)
door('entrance-E', [25,0], 'glass_door', 'closed', 1.6, True, 2.4)
for i,x in enumerate([5,15,33,44]):
    door(f'lab-{i+1}', [x,8], state='closed' if i%2 else 'open', width=1.2)
for i,x in enumerate(range(2,32,4)):
    door(f'office-{i+1}', [x,10.5], state='closed' if i in (1,4,5) else 'open')
door('seminar-2', [32,20])
door('lecture', [16.6,16], state='closed', width=1.6)
door('seminar-1', [23.4,16])
door('toilets', [34.5,12.75], state='closed')
door('stairs', [34.5,17], 'fire_door', 'closed', 1.2)
door('workshop', [34.5,21.5], state='closed', width=1.2)
def window(id, at, width, ext=True):
    w(f'[[windows]]\nid = "{id}"\nat = {at}\nwidth_m = {width}' + ('' if ext else '\nexterior = false') + '\n')
for x in [2.5,7.5,12.5,17.5,31,35,41,46.5]:
    window(f'win-S-{x}', [x,0], 2.0)
for x in [3,8,13,19,22,27,31,37,42,47]:
    window(f'win-N-{x}', [x,24], 2.0)
window('win-W-corr', [0,9.25], 1.5)
window('win-E-corr', [50,9.25], 1.5)
window('win-N-corr', [33.25,24], 1.5)
for y in [2.5,5.5]:
    window(f'win-W-{y}', [0,y], 1.8)
    window(f'win-E-{y}', [50,y], 1.8)
def room(name, kind, poly, floor, finish=None, sign=None, light=None):
    s = f'[[rooms]]\nname = "{name}"\nkind = "{kind}"\npolygon = {poly}\nfloor = "{floor}"'
    if finish: s += f'\nwall_finish = "{finish}"'
    if sign: s += f'\nsign = "{sign}"'
    if light: s += f'\nlight_level = {light}'
    w(s + '\n')
room('Lobby', 'hall', [[20,0],[28,0],[28,8],[20,8]], 'floor_tiles', 'paint_yellow', 'Science Block', 1.2)
room('Corridor S', 'corridor', [[0,8],[50,8],[50,10.5],[0,10.5]], 'linoleum', 'paint_white')
room('Corridor N', 'corridor', [[32,10.5],[34.5,10.5],[34.5,24],[32,24]], 'linoleum_blue', 'paint_grey')
for i,(a,b) in enumerate([(0,10),(10,20),(28,38),(38,50)]):
    room(f'Lab {i+1}', 'lab', [[a,0],[b,0],[b,8],[a,8]], 'linoleum', 'paint_white', f'Lab {i+1}')
for i,x in enumerate(range(0,32,4)):
    room(f'O2{i+1:02d}', 'office', [[x,10.5],[x+4,10.5],[x+4,16],[x,16]], 'carpet', None, f'O2{i+1:02d}')
room('Lecture Hall', 'classroom', [[0,16],[16,16],[16,24],[0,24]], 'carpet', 'paint_blue', 'Lecture Hall')
room('Seminar 1', 'classroom', [[16,16],[24,16],[24,24],[16,24]], 'linoleum', None, 'Seminar 1')
room('Seminar 2', 'classroom', [[24,16],[32,16],[32,24],[24,24]], 'linoleum', None, 'Seminar 2')
room('Toilets', 'toilet', [[34.5,10.5],[50,10.5],[50,15],[34.5,15]], 'floor_tiles', 'toilet_tiles')
room('Stairs', 'stairwell', [[34.5,15],[50,15],[50,19],[34.5,19]], 'stone')
room('Workshop', 'lab', [[34.5,19],[50,19],[50,24],[34.5,24]], 'concrete', None, 'Workshop')
def poster(id, at, facing, design, title, size=None):
    s = f'[[posters]]\nid = "{id}"\nat = {at}\nfacing_deg = {facing}\ndesign = {design}\ntitle = "{title}"'
    if size: s += f'\nsize_m = {size}'
    w(s + '\n')
titles = ['Safety First','Seminar Series','Lab Rules','PhD Defence','Journal Club','Chemistry Week','Hackathon','Biology Talk','Lost and Found','Open Lab']
k = 0
for i,x in enumerate([3.5, 8, 12.5, 18, 30, 36, 41, 47]):
    y, f = (8.1, 90) if i % 2 == 0 else (10.4, 270)
    poster(f'Q{k+1:02d}', [x, y], f, 300 + k, titles[k % len(titles)]); k += 1
for y in [13, 18.5, 22.5]:
    poster(f'Q{k+1:02d}', [32.1, y], 0, 300 + k, titles[k % len(titles)]); k += 1
poster(f'Q{k+1:02d}', [27.9, 5], 180, 399, 'Campus Map', [1.2, 0.9]); k += 1
def furn(id, kind, shape, at, size, mat, repeat=None, yaw=None, elev=None):
    s = f'[[furniture]]\nid = "{id}"\nkind = "{kind}"\nshape = "{shape}"\nat = {at}'
    if shape == 'box': s += f'\nsize_m = {size}'
    else: s += f'\nradius_m = {size[0]}\nheight_m = {size[1]}'
    s += f'\nmaterial = "{mat}"'
    if yaw is not None: s += f'\nyaw_deg = {yaw}'
    if elev is not None: s += f'\nelevation_m = {elev}'
    if repeat: s += f'\nrepeat = {{ count = {repeat[0]}, step_m = {repeat[1]} }}'
    w(s + '\n')
for i,a in enumerate([0,10,28,38]):
    furn(f'benches-lab{i+1}', 'table', 'box', [a+2, 2], [1.8, 0.8, 0.9], 'wood', ([3, 3], [2.6, 2.0]))
for i,x in enumerate(range(0,32,4)):
    furn(f'desk-O{i+1}', 'desk', 'box', [x+2, 14.5], [1.4, 0.7, 0.75], 'wood')
furn('lecture-seats', 'bench', 'box', [8, 18], [10, 0.5, 0.45], 'fabric', ([1, 5], [0, 1.2]))
furn('lockers-N', 'locker', 'box', [34.17, 22.5], [0.45, 0.4, 1.8], 'metal_locker', ([1, 3], [0, 0.42]))
furn('lockers-S', 'locker', 'box', [40, 10.17], [0.4, 0.45, 1.8], 'metal_locker_red', ([8, 1], [0.42, 0]))
furn('lobby-bench', 'bench', 'box', [22, 5], [1.8, 0.5, 0.45], 'wood')
furn('lobby-vending', 'vending_machine', 'box', [27.4, 6.5], [0.9, 0.8, 1.8], 'metal_vending')
furn('lobby-plant', 'plant', 'cylinder', [20.6, 7.3], [0.3, 1.2], 'plant')
furn('corr-S-bench', 'bench', 'box', [12, 8.35], [1.6, 0.45, 0.45], 'wood')
furn('corr-S-bin', 'bin', 'cylinder', [45, 10.18], [0.2, 0.7], 'metal')
furn('noticeboard-N', 'noticeboard', 'box', [34.38, 20.2], [0.02, 1.2, 0.9], 'pinboard', yaw=0, elev=1.0)
# 16 APs, 3 BSSIDs each.
aps = [(5,9.25),(17,9.25),(30,9.25),(43,9.25),(5,4),(24,4),(33,4),(47,4),(10,13),(22,13),(8,20),(20,20),(33.25,14),(33.25,21),(42,12.5),(42,21.5)]
for i,(x,y) in enumerate(aps):
    n = i + 1
    w(f'[[access_points]]\nid = "AP-{n:02d}"\nat = [{x}, {y}]\nheight_m = 2.7\ntx_2g4_dbm = 17\ntx_5g_dbm = 20\nbssids = [')
    w(f'  {{ bssid = "02:5c:b1:{n:02x}:00:10", band = "2.4GHz", ssid = "eduroam", channel = {[1,6,11][i%3]} }},')
    w(f'  {{ bssid = "02:5c:b1:{n:02x}:00:18", band = "5GHz", ssid = "eduroam", channel = {[36,44,52,60][i%4]} }},')
    w(f'  {{ bssid = "02:5c:b1:{n:02x}:00:19", band = "5GHz", ssid = "guest", channel = {[36,44,52,60][i%4]} }},')
    w(']\n')
w('[survey]\nareas = [\n  { room = "Corridor S", spacing_m = 1.5, margin_m = 1.0 },\n  { room = "Lobby", spacing_m = 1.8, margin_m = 1.0 },\n  { room = "Corridor N", spacing_m = 1.5, margin_m = 1.0 },\n]')
with open(os.path.join(OUT, 'science-block.toml'), 'w') as f:
    f.write('\n'.join(out) + '\n')


# The default scenario's experiment on this floor.
s = open(os.path.join(ROOT, 'scenarios', 'three-months.toml')).read()
s = s.replace('name = "three-months"', 'name = "science-block-three-months"')
s = s.replace('scene = "../scenes/teaching-building.toml"', 'scene = "science-block.toml"')
s = re.sub(r'route = \[.*?\n\]', """route = [
  "Lobby",
  [24.0, 9.25],
  [2.0, 9.25],
  [48.0, 9.25],
  [33.25, 9.25],
  [33.25, 23.0],
]""", s, flags=re.S)
s = s.replace('move = { ap = "AP-13", to = [22.0, 6.0] }', 'move = { ap = "AP-13", to = [26.0, 13.0] }')
s = s[:s.index('# The layout, partially changed.')] + """# The layout, partially changed.
[[days.changes.furniture]]
id = "lobby-bench"
at = [24.5, 6.0]
yaw_deg = 90

[[days.changes.furniture]]
id = "corr-S-bench"
at = [16.0, 8.35]

[[days.changes.furniture]]
id = "lobby-vending"
at = [27.4, 2.5]

[[days.changes.furniture]]
id = "lobby-plant"
at = [27.3, 7.3]

# New posters.
""" + ''.join(f"""[[days.changes.posters]]
id = "{p}"
design = {d}
title = "{t}"

""" for p, d, t in [('Q02', 902, 'Exam Timetable'), ('Q05', 905, 'Open Day'),
                     ('Q09', 909, 'Career Fair'), ('Q12', 912, 'Campus Map 2027')])
with open(os.path.join(OUT, 'scenario.toml'), 'w') as f:
    f.write(s)

# Copies that keep only some of day 90's AP changes (its light, people, furniture and
# posters stay).
head, *changes = s.split('\n[[days.changes.aps]]\n')
tail = changes[-1].split('\n', 1)[1]
changes = [c.split('\n', 1)[0] for c in changes]
for name, keep in [('apnone', ()), ('ap07', ('remove',)), ('ap07m13', ('remove', 'move'))]:
    kept = ''.join('\n[[days.changes.aps]]\n' + c + '\n' for c in changes if c.split(' ')[0] in keep)
    with open(os.path.join(OUT, name + '.toml'), 'w') as f:
        f.write(head + kept + tail)
print(f"wrote {OUT}/science-block.toml, scenario.toml, apnone.toml, ap07.toml, ap07m13.toml")
