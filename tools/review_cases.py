#!/usr/bin/env python3
"""Reproduces every case of the reliability review (README "Input validation and
limits", "Failure modes") against the built `cosim` and prints one row per case:
case, exit code, wall seconds, the first stderr line, and a verdict:

  clean error          non-zero exit, one line on stderr naming what to change
  correct              exit 0 and the result checked (see the case)
  documented incomplete  stopped, and the files left are the ones the README describes
  FAIL                 anything else (a crash, a hang, a wrong result, a message of
                       more than one line, a file left that should not be)

Usage: tools/review_cases.py [--cosim build/cosim] [--only SUBSTRING] [--timeout 60]
Exit code: the number of FAIL rows (0 = all closed). Needs h5py; the full-disk case
needs root (a tmpfs mount) and is skipped otherwise. Runs in about a minute.
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# A 1 cm rubber cube (2 x 2 x 2 hexes) 1 mm over a static plane: the base of most cases.
CUBE = """simulation: {end_time_s: 0.01, gravity: [0, -9.81, 0]}
fe_bodies:
  - name: box
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2], origin_m: [-0.005, 0, -0.005]}}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    hourglass: {stiffness: 1.0}
    damping: {alpha: 300}
    placement: {translation_m: [0, 0.001, 0]}
rigid_bodies:
  - {name: ground, type: static, shape: {plane: {}}}
contacts:
  - {pair: [box, ground], penalty_scale: 0.1, damping_ratio: 0.5}
probes:
  - {name: center, kind: body_center, body: box}
output: {every_s: 1.0e-3, plots: false}
"""

# Two FE cubes, the second 4 mm into the first.
TWO_BOXES = """simulation: {end_time_s: 0.01}
fe_bodies:
  - name: a
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2]}}
  - name: b
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2]}}
    placement: {translation_m: [0.006, 0, 0]}
contacts:
  - {pair: [a, b]}
output: {plots: false}
"""

# A rigid 2 cm cube starting 8 mm inside the ground.
RIGID_CUBE_IN_GROUND = """simulation: {end_time_s: 0.01, gravity: [0, -9.81, 0]}
fe_bodies:
  - name: pad
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [1, 1, 1]}}
    placement: {translation_m: [1, 1, 1]}
rigid_bodies:
  - {name: ground, type: static, shape: {plane: {}}}
  - name: cube
    type: dynamic
    mass_kg: 0.1
    shape: {box: {half_extents_m: [0.01, 0.01, 0.01]}}
    pose: {translation_m: [0, 0.002, 0]}
contacts:
  - {pair: [cube, ground]}
output: {plots: false}
"""

ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + k)}: &{chr(98 + k)} [*{chr(97 + k)}, *{chr(97 + k)}, *{chr(97 + k)}, *{chr(97 + k)}, "
    f"*{chr(97 + k)}, *{chr(97 + k)}, *{chr(97 + k)}, *{chr(97 + k)}, *{chr(97 + k)}, *{chr(97 + k)}]\n"
    for k in range(9))

TWO_HEXES_BAD_COUNT = None  # filled from tests/data/two_hexes.msh


class Row:
    def __init__(self, case, code, wall, line, verdict, note=""):
        self.case, self.code, self.wall, self.line, self.verdict, self.note = case, code, wall, line, verdict, note


def run(cosim, args, cwd, timeout, env=None):
    t0 = time.monotonic()
    try:
        p = subprocess.run([cosim] + args, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
        return p.returncode, time.monotonic() - t0, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        return None, time.monotonic() - t0, e.stdout or "", e.stderr or ""


def error_lines(stderr):
    """The lines of stderr that are not the progress bar or a note."""
    lines = [l for l in stderr.replace("\r", "\n").split("\n") if l.strip()]
    return [l for l in lines if l.startswith("cosim:") or "error" in l.lower()]


def verdict_error(code, stderr, must_contain=(), expect_code=None):
    if code is None:
        return "FAIL", "timed out"
    if code < 0 or code >= 128 and code not in (129, 130, 143):
        return "FAIL", f"crashed (exit {code})"
    if code == 0:
        return "FAIL", "exit 0"
    if expect_code is not None and code != expect_code:
        return "FAIL", f"exit {code}, expected {expect_code}"
    errs = error_lines(stderr)
    if len(errs) != 1:
        return "FAIL", f"{len(errs)} error lines"
    for s in must_contain:
        if s not in errs[0]:
            return "FAIL", f"message lacks '{s}'"
    return "clean error", ""


def first_line(stderr):
    errs = error_lines(stderr)
    lines = errs or [l for l in stderr.split("\n") if l.strip()]
    return (lines[0] if lines else "")[:150]


def write(dirpath, name, text):
    p = Path(dirpath) / name
    p.write_text(text)
    return str(p)


def h5_attrs(path):
    import h5py
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cosim", default=str(ROOT / "build" / "cosim"))
    ap.add_argument("--only", default="")
    ap.add_argument("--timeout", type=float, default=60.0)
    a = ap.parse_args()
    cosim = str(Path(a.cosim).resolve())
    rows = []
    tmp = Path(tempfile.mkdtemp(prefix="cosim_review_"))
    cube = write(tmp, "cube.yaml", CUBE)

    def case(name):
        return a.only in name

    def err_case(name, args, must=(), code=None, timeout=None, cwd=tmp, env=None):
        if not case(name):
            return
        rc, wall, out, err = run(cosim, args, cwd, timeout or a.timeout, env)
        v, note = verdict_error(rc, err, must, code)
        rows.append(Row(name, rc, wall, first_line(err), v, note))

    def check_case(name, args, check, timeout=None, cwd=tmp, env=None):
        """check(rc, out, err) -> (verdict, note)."""
        if not case(name):
            return
        rc, wall, out, err = run(cosim, args, cwd, timeout or a.timeout, env)
        if rc is None:
            v, note = "FAIL", "timed out"
        else:
            try:
                v, note = check(rc, out, err)
            except Exception as e:  # a check that cannot read the result fails the case
                v, note = "FAIL", f"check: {e}"
        rows.append(Row(name, rc, wall, first_line(err), v, note))

    # --- Full disk -------------------------------------------------------------------
    if case("full disk"):
        if os.geteuid() == 0:
            disk = tmp / "disk"
            disk.mkdir()
            if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", str(disk)]).returncode == 0:
                try:
                    for keep in ("false", "true"):
                        args = ["run", cube, "--quiet", "--out", str(disk / f"o{keep}"), "--set",
                                "output.every_s=1e-6", "--set", "simulation.end_time_s=0.05",
                                "--set", f"output.keep_partial={keep}"]
                        rc, wall, out, err = run(cosim, args, tmp, a.timeout)
                        v, note = verdict_error(rc, err, ("No space",), 1)
                        left = sorted(p.name for p in (disk / f"o{keep}").glob("*")) if (disk / f"o{keep}").exists() else []
                        if v != "FAIL" and keep == "false" and left:
                            v, note = "FAIL", f"left {left}"
                        if v != "FAIL" and keep == "true":
                            partial = [p for p in (disk / f"o{keep}").glob("*.partial")]
                            if not partial and "not readable" in err:
                                rows.append(Row(f"full disk, keep_partial {keep}", rc, wall, first_line(err),
                                                "clean error", "the unreadable .partial removed, said so"))
                                continue
                            try:
                                attrs = h5_attrs(partial[0]) if partial else {}
                                v, note = ("documented incomplete", f"kept {partial[0].name}, complete={attrs.get('complete')}") \
                                    if partial and attrs.get("complete") == 0 else ("FAIL", "kept .partial unreadable")
                            except Exception as e:
                                v, note = "FAIL", f"kept .partial unreadable: {e}"
                        rows.append(Row(f"full disk, keep_partial {keep}", rc, wall, first_line(err), v, note))
                        for p in (disk / f"o{keep}").glob("*") if (disk / f"o{keep}").exists() else []:
                            p.unlink()
                finally:
                    subprocess.run(["umount", str(disk)])
        else:
            rows.append(Row("full disk", "-", 0, "", "skipped", "needs root"))

    # --- Hangs -----------------------------------------------------------------------
    def samples_every_step(rc, out, err):
        if rc != 0:
            return "FAIL", f"exit {rc}"
        return ("correct", "one sample per step, said on stderr") if "one sample per step" in err else ("FAIL", "no note")

    check_case("output.every_s 1e-20", ["run", cube, "--quiet", "--out", str(tmp / "o1"), "--set",
                                        "output.every_s=1e-20"], samples_every_step)
    check_case("output.fields.every_s 1e-20", ["run", cube, "--quiet", "--out", str(tmp / "o2"), "--set",
                                               "output.fields.every_s=1e-20", "--set",
                                               "simulation.end_time_s=0.002"], samples_every_step)
    err_case("finger hourglass 0 struck hard",
             ["run", str(ROOT / "scenes/finger_impulse_4p5in.yaml"), "--quiet", "--out", str(tmp / "o3"),
              "--set", "fe_bodies.0.hourglass.stiffness=0", "--set", "strike.impulse_N_s=0.5",
              "--set", "strike.duration_s=1e-4", "--set", "simulation.end_time_s=0.02",
              "--set", "output.fields.every_s=0"], ("step",), 3)
    err_case("YAML alias bomb (check-scene)", ["check-scene", write(tmp, "bomb.yaml", ALIAS_BOMB)], ("bomb.yaml:",))
    err_case("1e8-element box", ["check-scene", cube, "--set", "fe_bodies.0.mesh.box.divisions=[1000,1000,100]"],
             ("fe_bodies.0.mesh",), timeout=20)
    err_case("1e8-element box (run)", ["run", cube, "--out", str(tmp / "o4"), "--set",
                                       "fe_bodies.0.mesh.box.divisions=[1000,1000,100]"], ("fe_bodies.0.mesh",),
             timeout=20)
    err_case("memory_limit_gib refuses a 1e6-element box",
             ["check-scene", cube, "--set", "fe_bodies.0.mesh.box.divisions=[100,100,100]",
              "--set", "simulation.memory_limit_gib=0.5"], ("memory_limit_gib",), timeout=20)

    if case("threads 2 under load"):
        # Two busy loops load both cores; 6 short runs with two threads must each end
        # within 10 s (the stall was > 20 s in the start-up step estimate).
        busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
        try:
            walls, worst_rc = [], 0
            for k in range(6):
                rc, wall, out, err = run(cosim, ["run", str(ROOT / "scenes/finger_impulse_4p5in.yaml"), "--quiet",
                                                 "--out", str(tmp / f"t{k}"), "--set", "simulation.threads=2",
                                                 "--set", "simulation.end_time_s=0.002", "--set",
                                                 "output.fields.every_s=0"], tmp, 30)
                walls.append(wall)
                worst_rc = rc if rc != 0 else worst_rc
            ok = worst_rc == 0 and max(walls) < 10
            rows.append(Row("threads 2 under load, 6 runs", worst_rc, max(walls), f"walls {min(walls):.1f}..{max(walls):.1f} s",
                            "correct" if ok else "FAIL", "" if ok else "a run stalled"))
        finally:
            for b in busy:
                b.kill()
                b.wait()

    # --- Signals ---------------------------------------------------------------------
    def signal_case(sig, fmt, keep):
        name = f"{sig.name} ({fmt}, keep_partial {keep})"
        if not case(name):
            return
        out = tmp / f"sig_{sig.name}_{fmt}_{keep}"
        args = [cosim, "run", cube, "--quiet", "--out", str(out), "--set", "simulation.end_time_s=5",
                "--set", "output.every_s=1e-4", "--set", f"output.fields.every_s=1e-3",
                "--set", f"output.fields.format={fmt}", "--set", f"output.keep_partial={keep}"]
        t0 = time.monotonic()
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 30
        while not (out / "cube.h5.partial").exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)
        p.send_signal(sig)
        try:
            so, se = p.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            so, se = p.communicate()
            rows.append(Row(name, None, time.monotonic() - t0, "", "FAIL", "did not stop"))
            return
        wall = time.monotonic() - t0
        rc = p.returncode
        left = sorted(str(x.relative_to(out)) for x in out.rglob("*")) if out.exists() else []
        if sig == signal.SIGKILL:
            rc2, wall2, so2, se2 = run(cosim, args[1:] + ["--set", "simulation.end_time_s=0.002"], tmp, a.timeout)
            stale = [l for l in se2.split("\n") if "did not finish" in l]
            left2 = sorted(x.name for x in out.rglob("*.partial"))
            series = [x for x in out.iterdir() if x.is_dir()]
            series_said = fmt != "vtu" or any("cube_fields," in l for l in stale)
            ok = rc2 == 0 and stale and not left2 and series_said
            rows.append(Row(name + ", then a rerun", rc2, wall2, stale[0][:150] if stale else first_line(se2),
                            "correct" if ok else "FAIL", f"killed run left {len(left)} files; rerun removed "
                            f"{len(stale)} stale outputs{' (the VTU series too)' if fmt == 'vtu' and series_said else ''}"
                            f", partial left {left2}"))
            return
        expected = 128 + sig.value
        v, note = ("documented incomplete", "") if rc == expected else ("FAIL", f"exit {rc}")
        lines = [l for l in se.split("\n") if f"stopped by {sig.name}" in l]
        if not lines:
            v, note = "FAIL", "no message naming the signal"
        if keep == "false" and left:
            v, note = "FAIL", f"left {left[:4]}"
        if keep == "true" and v != "FAIL":
            attrs = h5_attrs(out / "cube.h5")
            fields = out / ("cube_fields.h5" if fmt == "xdmf" else "cube_box.pvd")
            if attrs.get("complete") != 0 or not fields.exists():
                v, note = "FAIL", f"complete={attrs.get('complete')}, fields {fields.name} exists={fields.exists()}"
            elif fmt == "xdmf":
                fa = h5_attrs(fields)
                if fa.get("complete") != 0 or "signal" not in str(fa.get("stop_reason", "")):
                    v, note = "FAIL", f"fields file complete={fa.get('complete')} stop_reason={fa.get('stop_reason')}"
                else:
                    note = "history and fields marked complete=0"
            else:
                note = "history marked complete=0, PVD written"
        rows.append(Row(name, rc, wall, (lines[0] if lines else first_line(se))[:150], v, note))

    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        for fmt in ("xdmf", "vtu"):
            signal_case(sig, fmt, "false")
    signal_case(signal.SIGINT, "xdmf", "true")
    signal_case(signal.SIGTERM, "vtu", "true")
    signal_case(signal.SIGKILL, "xdmf", "false")
    signal_case(signal.SIGKILL, "vtu", "false")

    # --- Plainly wrong runs ------------------------------------------------------------
    err_case("gravity 1e12", ["run", cube, "--quiet", "--out", str(tmp / "w1"), "--set",
                              "simulation.gravity=[0,-1e12,0]"], ("guard",), 3)
    err_case("box at 1e6 m/s", ["run", cube, "--quiet", "--out", str(tmp / "w2"), "--set",
                                "fe_bodies.0.initial_velocity_m_s=[0,-1e6,0]"], ("initial_velocity_m_s",), 1)
    err_case("box at 250 m/s (below c)", ["run", cube, "--quiet", "--out", str(tmp / "w2b"), "--set",
                                          "fe_bodies.0.initial_velocity_m_s=[0,-250,0]"], ("travel",), 3)
    err_case("box 8 mm inside the ground", ["run", cube, "--quiet", "--out", str(tmp / "w3"), "--set",
                                            "fe_bodies.0.placement.translation_m=[0,-0.008,0]"], ("overlap",), 3)
    err_case("rigid cube inside the ground", ["run", write(tmp, "rigid_in.yaml", RIGID_CUBE_IN_GROUND), "--quiet",
                                              "--out", str(tmp / "w4")], ("overlap",), 3)
    err_case("two overlapping FE boxes", ["run", write(tmp, "two.yaml", TWO_BOXES), "--quiet", "--out",
                                          str(tmp / "w5")], ("overlap",), 3)
    err_case("penalty_scale 1e6 on a resting box", ["run", cube, "--quiet", "--out", str(tmp / "w6"), "--set",
                                                    "contacts.0.penalty_scale=1e6", "--set",
                                                    "fe_bodies.0.placement.translation_m=[0,0,0]"], ("energy",), 3)
    err_case("mass_scaling_target_dt_s 1", ["run", cube, "--quiet", "--out", str(tmp / "w7"), "--set",
                                            "simulation.mass_scaling_target_dt_s=1"], ("added_mass",), 3)

    def added_mass_reported(rc, out, err):
        if rc != 0:
            return "FAIL", f"exit {rc}"
        return ("correct", "added_mass_fraction in the summary") if "added_mass_fraction" in out else ("FAIL", "not reported")

    check_case("mass scaling within the limit is reported",
               ["run", cube, "--quiet", "--json", "--out", str(tmp / "w8"), "--set",
                "simulation.mass_scaling_target_dt_s=1.5e-5", "--set", "simulation.end_time_s=0.001",
                "--set", "simulation.guards.added_mass_limit=0.5"],
               added_mass_reported)

    # --- Misleading errors ------------------------------------------------------------
    def runs_ok(rc, out, err):
        return ("correct", "") if rc == 0 else ("FAIL", f"exit {rc}")

    check_case("1 um box runs", ["run", cube, "--quiet", "--out", str(tmp / "m1"), "--set",
                                 "fe_bodies.0.mesh.box.lengths_m=[1e-6,1e-6,1e-6]", "--set",
                                 "fe_bodies.0.mesh.box.origin_m=[0,0,0]", "--set",
                                 "fe_bodies.0.placement.translation_m=[0,1e-7,0]", "--set",
                                 "simulation.end_time_s=1e-8"], runs_ok)
    check_case("rho 1e-6 runs", ["run", cube, "--quiet", "--out", str(tmp / "m2"), "--set",
                                 "fe_bodies.0.material.rho=1e-6", "--set", "simulation.end_time_s=1e-5",
                                 "--set", "output.every_s=1e-6"], runs_ok)
    err_case("velocity 1e300", ["run", cube, "--quiet", "--out", str(tmp / "m3"), "--set",
                                "fe_bodies.0.initial_velocity_m_s=[0,-1e300,0]"], ("initial_velocity_m_s",))
    err_case("a directory as the scene (run)", ["run", str(tmp), "--out", str(tmp / "m4")], ("directory",))
    err_case("a directory as the scene (check-scene)", ["check-scene", str(tmp)], ("directory",))
    err_case("a directory as the scene (modal)", ["modal", "--scene", str(tmp)], ("directory",))
    err_case("a directory as the scene (timing)", ["timing", "--scene", str(tmp)], ("directory",))
    msh = (ROOT / "tests/data/two_hexes.msh").read_text()
    # An inverted hex: the first element of two_hexes.msh with its node order mirrored.
    mlines = msh.split("\n")
    e = mlines.index("$EndElements") - 2
    tags = mlines[e].split()
    tags[1:5], tags[5:9] = tags[1:5][::-1], tags[5:9][::-1]
    mlines[e] = " ".join(tags)
    inv_msh = write(tmp, "inverted.msh", "\n".join(mlines))
    inverted = write(tmp, "inverted.yaml", f"simulation: {{end_time_s: 0.001}}\nfe_bodies:\n"
                     f"  - name: m\n    mesh: {{file: {inv_msh}}}\noutput: {{plots: false}}\n")
    err_case("inverted element names the body (check-scene)", ["check-scene", inverted], ("fe_bodies.0",))
    err_case("inverted element names the body (run)", ["run", inverted, "--out", str(tmp / "m5")], ("fe_bodies.0",))
    lines = msh.split("\n")
    k = lines.index("$Nodes") + 1
    parts = lines[k].split()
    parts[1] = str(int(parts[1]) + 5)
    bad_msh = write(tmp, "bad_count.msh", "\n".join(lines[:k] + [" ".join(parts)] + lines[k + 1:]))
    mesh_scene = write(tmp, "mesh_scene.yaml", f"simulation: {{end_time_s: 0.001}}\nfe_bodies:\n"
                       f"  - name: m\n    mesh: {{file: {bad_msh}}}\noutput: {{plots: false}}\n")
    err_case(".msh node count header wrong (check-scene)", ["check-scene", mesh_scene], ("bad_count.msh:",))
    err_case(".msh node count header wrong (modal)", ["modal", "--mesh", bad_msh, "--E", "6.1e6", "--nu", "0.49",
                                                      "--rho", "1000", "--fix", "x<=0"], ("bad_count.msh:",))
    err_case("timestep --lengths 1e-320", ["timestep", "--element", "solid-hex", "--lengths", "1e-320", "--E",
                                           "6.1e6", "--rho", "1000", "--nu", "0.49"], ("--lengths",))
    err_case("timestep --E 1e308 --rho 1e-308", ["timestep", "--element", "solid-hex", "--lengths", "0.01",
                                                 "--E", "1e308", "--rho", "1e-308", "--nu", "0.49"], ("--",))
    err_case("modal --E 1e308 --rho 1e-300", ["modal", "--box", "0.01,0.01,0.04,1,1,4", "--E", "1e308", "--nu", "0.3",
                                              "--rho", "1e-300", "--fix", "z<=0", "--modes", "3"], ("--",))
    err_case("modal --box 1e-300", ["modal", "--box", "1e-300,1e-300,1e-300,1,1,2", "--E", "6.1e6", "--nu", "0.3",
                                    "--rho", "1000", "--fix", "z<=0", "--modes", "3"], ("--",))
    err_case("impulse --E 1e308", ["impulse", "--E", "1e308", "--duration", "0.001", "--quiet", "--out",
                                   str(tmp / "imp1")], ("fe_bodies.0",))
    err_case("impulse --impulse 1e300", ["impulse", "--impulse", "1e300", "--duration", "0.001", "--quiet", "--out",
                                         str(tmp / "imp2")], ("fe_bodies.0",))
    # E = 1e308 at nu = 0.49: lambda = E nu / ((1 + nu)(1 - 2 nu)) = inf, refused by the
    # material check and named as the sweep value.
    err_case("timing --sweep E=6.1e6,1e308", ["timing", "--scene", str(ROOT / "scenes/finger_impulse_4p5in.yaml"),
                                              "--sweep", "E=6.1e6,1e308", "--measure-steps", "2", "--repeats", "1",
                                              "--sim-time", "1e-4"], ("--sweep: E = 1e+308",))
    err_case("timing --sweep scale=1e-300", ["timing", "--scene", str(ROOT / "scenes/finger_impulse_4p5in.yaml"),
                                             "--sweep", "scale=1,1e-300", "--measure-steps", "2", "--repeats", "1",
                                             "--sim-time", "1e-4"], ("scale",))
    realbeam = ROOT / "data/realbeam"
    fit = ["damping", "fit", "--scene", str(ROOT / "scenes/realbeam.yaml"), "--measured",
           str(realbeam / "gravity_a.csv"), "--map", str(realbeam / "map.yaml")]
    big_map = write(tmp, "map_frames.yaml", (realbeam / "map.yaml").read_text().replace("frames: 10", "frames: 100000"))
    err_case("damping fit frames 100000 on a 500-row record", fit[:-1] + [big_map], ("frames",))
    err_case("damping fit --t0-max -1", fit + ["--t0-max", "-1"], ("--t0-max",))
    err_case("damping fit --max-evals 0", fit + ["--max-evals", "0"], ("--max-evals",))
    blocker = write(tmp, "blocker", "a file where --out wants a directory")
    err_case("damping fit --out is a file", fit + ["--out", blocker + "/sub"], ("--out",), timeout=10)
    err_case("timing --out is a file", ["timing", "--scene", str(ROOT / "scenes/finger_impulse_4p5in.yaml"),
                                        "--out", blocker + "/sub"], ("--out",), timeout=10)
    err_case("timestep --out is a file", ["timestep", "--study", "table2", "--out", blocker + "/sub"], ("--out",),
             timeout=10)
    err_case("run --out is a file", ["run", cube, "--out", blocker + "/sub"], ("--out",), timeout=10)
    err_case("modal --export-inp into a file", ["modal", "--box", "0.01,0.01,0.04,1,1,4", "--E", "6.1e6", "--nu",
                                                "0.3", "--rho", "1000", "--fix", "z<=0", "--modes", "3",
                                                "--export-inp", blocker + "/sub/x.inp"], ("--export-inp",), timeout=10)

    # --- Print ----------------------------------------------------------------------
    w = max(len(r.case) for r in rows)
    print(f"{'case':<{w}}  exit  wall s  verdict               first stderr line / note")
    fails = 0
    for r in rows:
        fails += r.verdict == "FAIL"
        code = "hang" if r.code is None else str(r.code)
        print(f"{r.case:<{w}}  {code:>4}  {r.wall:6.2f}  {r.verdict:<21} {r.line}" + (f"  [{r.note}]" if r.note else ""))
    print(f"{len(rows)} cases, {fails} FAIL")
    shutil.rmtree(tmp, ignore_errors=True)
    return min(fails, 125)


if __name__ == "__main__":
    sys.exit(main())
