"""What resumability costs: a 5000-step run of the 4 × 1 strip (dt 2 ms, t_end 10 s, VTK every
10 steps, no figures) with and without checkpoints (ancf.resume), and the time spent in them.

    OMP_NUM_THREADS=1 python bench/bench_checkpoint.py [REPEATS]
"""
import statistics
import sys
import tempfile
import time
from pathlib import Path

import tomllib

from ancf import resume
from ancf.case import load_case, parse_case
from ancf.commands import simulate
from ancf.system import system_of

text = (Path(load_case("free_plate").source).read_text().replace("n1 = 6", "n1 = 4").replace("n2 = 2", "n2 = 1")
        .replace("t_end = 1.0", "t_end = 10.0"))
case = parse_case(tomllib.loads(text))
model, o = system_of(case), case.output
spent, writes = [0.0], [0]
save, write = resume.Checkpoints.save, resume.atomic_write


def timed_save(self, *args, **kwargs):
    t = time.perf_counter()
    save(self, *args, **kwargs)
    spent[0] += time.perf_counter() - t


def counted_write(*args, **kwargs):
    writes[0] += 1
    return write(*args, **kwargs)


resume.Checkpoints.save, resume.atomic_write = timed_save, counted_write
walls = {False: [], True: []}
with tempfile.TemporaryDirectory() as tmp:
    for _ in range(int(sys.argv[1]) if len(sys.argv) > 1 else 4):
        for checkpoints in (False, True):     # interleaved: the machine's drift hits both
            t = time.perf_counter()
            simulate(model, case.solver, o.points, Path(tmp) / str(checkpoints), o.vtk_every, o.every, False,
                     False,
                     case=case if checkpoints else None)
            walls[checkpoints].append(time.perf_counter() - t)
for checkpoints, w in walls.items():
    print(f"{'with' if checkpoints else 'without':7s} checkpoints: {' '.join(f'{x:.2f}' for x in w)} s, "
          f"median {statistics.median(w):.2f} s")
runs = len(walls[True])
print(f"in Checkpoints.save: {spent[0]:.3f} s of {sum(walls[True]):.2f} s ({100 * spent[0] / sum(walls[True]):.2f}%); "
      f"{writes[0] - runs} checkpoints + {runs} case.json written ({1e3 * spent[0] / max(writes[0] - runs, 1):.2f} ms "
      "per checkpoint, counting the calls at every row that wrote nothing)")
