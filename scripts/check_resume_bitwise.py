#!/usr/bin/python3
"""A run killed by SIGKILL and resumed against the unbroken run, dataset by dataset (docs/restart.md).

    scripts/check_resume_bitwise.py build/beltlab data/scenes/trough.toml --threads 2 \\
        --every 100 --kill 1:0 --kill 2:0 [--kill-in 1:800] [--set key=value ...] [--unbroken-twice]

1. the unbroken run (--out full.h5);
2. for each --kill PHASE:STEP, the same run writing a restart file every --every solver steps,
   killed by SIGKILL as soon as its restart file is in phase PHASE (0-based, the scene's phase
   list; docs/restart.md) or later at solver step STEP or later (counted from the run's start);
   for each --kill-in PHASE:K, as soon as it is K or more steps into phase PHASE, or in a later
   phase (PHASE was shorter: the line printed says where it was); for each --kill-after F, as
   soon as a restart file written after F times the unbroken run's wall time exists;
3. `beltlab run --resume` of that file;
4. every dataset under /results, /time_series and /fields of the resumed run's HDF5 file against
   the unbroken run's, byte for byte, except the wall-clock figures and
   memory_bytes_per_particle (docs/restart.md lists them). --unbroken-twice compares a second
   unbroken run first: a scene that is not deterministic cannot resume bitwise.

Prints one line per comparison and exits 1 if a comparison fails. --save-unbroken FILE keeps a
copy of the unbroken run's HDF5 file (the trough's is the slice's stored belt,
scripts/check_resume_all_scenes.sh). The files go to a temporary
folder that is removed at the end (--keep to keep it).
"""
import argparse
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

import h5py

CLOCK = ('wall_time', 'cpu_time', 'insertion_time', 'steps_per_s', 'steps_per_cpu_s',
         'memory_bytes', 'factorise_time', 'analyse_time', 'time_share', 'measure_steps')


def restart_position(path):
    """(phase, steps done in the phase, solver step) of a restart file
    (fullmodel/io/restart_file.cpp's layout)."""
    with open(path, 'rb') as f:
        b = f.read()
    if b[:8] != b'BELTRST1':
        raise ValueError(path + ': not a restart file')
    pos = 8

    def string():
        nonlocal pos
        (n,) = struct.unpack_from('<Q', b, pos)
        pos += 8 + n

    for _ in range(3):  # scene name, source, resolved TOML
        string()
    pos += 8 + 4 + 8  # seed, threads, checkpoint_every
    string()  # checkpoint file
    (notes,) = struct.unpack_from('<Q', b, pos)
    pos += 8
    for _ in range(2 * notes):
        string()
    phase, in_phase, _start, step_count = struct.unpack_from('<iqdq', b, pos)
    return phase, in_phase, step_count


def datasets(path):
    out = {}
    with h5py.File(path) as f:
        def walk(g, prefix):
            for k in g:
                p = prefix + '/' + k
                if isinstance(g[k], h5py.Group):
                    walk(g[k], p)
                elif not any(c in k for c in CLOCK):
                    v = g[k][()]
                    if getattr(v, 'dtype', None) is not None and v.dtype.kind == 'O':
                        out[p] = repr(v.tolist()).encode()
                    else:
                        out[p] = v.tobytes() if hasattr(v, 'tobytes') else repr(v).encode()
        for top in ('results', 'time_series', 'fields'):
            if top in f:
                walk(f[top], top)
        out['stats/steps'] = repr(f['stats'].attrs['steps']).encode()
    return out


def compare(a, b):
    """'' if every dataset agrees, else the first difference."""
    da, db = datasets(a), datasets(b)
    if sorted(da) != sorted(db):
        return 'datasets differ: %s' % sorted(set(da) ^ set(db))
    differ = [k for k in sorted(da) if da[k] != db[k]]
    if differ:
        return '%d of %d datasets differ, first %s' % (len(differ), len(da), differ[0])
    compare.count = len(da)
    return ''


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument('beltlab')
    ap.add_argument('scene')
    ap.add_argument('--set', action='append', default=[])
    ap.add_argument('--threads', type=int, default=2)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--every', type=int, required=True, help='solver steps between restart files')
    ap.add_argument('--kill', action='append', default=[],
                    help='PHASE:STEP, where to kill the run (repeatable; default 0:1)')
    ap.add_argument('--kill-in', action='append', default=[],
                    help='PHASE:K, kill the run K steps into phase PHASE (repeatable)')
    ap.add_argument('--kill-after', action='append', type=float, default=[],
                    help='F: kill at the first restart file written after F x the unbroken '
                         "run's wall time (repeatable)")
    ap.add_argument('--unbroken-twice', action='store_true')
    ap.add_argument('--keep', action='store_true')
    ap.add_argument('--save-unbroken', metavar='FILE',
                    help="copy the unbroken run's HDF5 file to FILE (a slice's stored belt)")
    a = ap.parse_args()

    work = tempfile.mkdtemp(prefix='beltlab_resume_check_')
    base = [a.beltlab, 'run', a.scene, '--threads', str(a.threads), '--seed', str(a.seed), '--quiet']
    for s in a.set:
        base += ['--set', s]
    failed = False
    try:
        full, again = os.path.join(work, 'full.h5'), os.path.join(work, 'again.h5')
        t0 = time.time()
        subprocess.run(base + ['--out', full], check=True)
        unbroken_s = time.time() - t0
        print('unbroken run: %.1f s' % unbroken_s, flush=True)
        if a.save_unbroken:
            shutil.copyfile(full, a.save_unbroken)
        if a.unbroken_twice:
            subprocess.run(base + ['--out', again], check=True)
            d = compare(full, again)
            print('second unbroken run: ' + (d or 'identical (%d datasets)' % compare.count),
                  flush=True)
            failed |= bool(d)

        kills = [('step', k) for k in a.kill] + [('in', k) for k in a.kill_in] + \
            [('time', f) for f in a.kill_after]
        for how, kill in kills or [('step', '0:1')]:
            kill_phase, kill_step = (int(v) for v in kill.split(':')) if how != 'time' else (0, 0)
            ckpt, resumed = os.path.join(work, 'run.restart'), os.path.join(work, 'resumed.h5')
            for f in (ckpt, resumed):
                if os.path.exists(f):
                    os.remove(f)
            started = time.time()
            p = subprocess.Popen(base + ['--out', resumed, '--checkpoint-every', str(a.every),
                                         '--checkpoint', ckpt])
            while p.poll() is None:
                if os.path.exists(ckpt):
                    phase, in_phase, step = restart_position(ckpt)
                    if how == 'time':
                        late = os.path.getmtime(ckpt) >= started + kill * unbroken_s
                    elif how == 'in':
                        late = phase > kill_phase or (phase == kill_phase and in_phase >= kill_step)
                    else:
                        late = phase >= kill_phase and step >= kill_step
                    if late:
                        p.send_signal(signal.SIGKILL)
                        break
                time.sleep(0.005)
            p.wait()
            if p.returncode != -signal.SIGKILL:
                print('the run ended (exit %d) before it was killed (%s %s)'
                      % (p.returncode, how, kill))
                failed = True
                continue
            phase, in_phase, step = restart_position(ckpt)
            killed_s = time.time() - started
            t0 = time.time()
            subprocess.run([a.beltlab, 'run', '--resume', ckpt, '--quiet'], check=True)
            d = compare(full, resumed)
            print('killed by SIGKILL after %.1f s, restart file at phase %d, step %d of the phase '
                  '(solver step %d); resumed in %.1f s: %s'
                  % (killed_s, phase, in_phase, step, time.time() - t0,
                     d or 'identical to the unbroken run (%d datasets)' % compare.count),
                  flush=True)
            failed |= bool(d)
    finally:
        if a.keep:
            print('files kept in ' + work)
        else:
            shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
