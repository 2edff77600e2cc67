"""The Python module: solve, validate, files, errors, limits, Ctrl-C, NumPy arrays."""
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import rearrange
from problems import CACHE, GRID_4, TABLETOP

HERE = pathlib.Path(__file__).resolve().parent


def test_solve_returns_a_valid_plan(solved, tabletop):
    assert solved.solved and solved.valid
    assert solved.status == "exact solution"
    assert solved.method == "birrt-fmrs" and solved.mcr == "greedy" and solved.seed == 1
    assert solved.moves == len(solved.plan.moves) == len(solved.plan) >= 4
    assert 0 < solved.seconds < 30
    assert solved.first_moves >= solved.moves
    assert solved.duration > 0
    assert solved.violation is None
    assert {m.object for m in solved.plan.moves} == {o.name for o in tabletop.objects}


def test_moves_hold_poses_grasps_and_float64_waypoints(solved, tabletop):
    dof = solved.plan.dof
    assert dof == 7  # the SDA10F arm's planning group
    goals = {o.name: o.goal for o in tabletop.objects}
    for move in solved.plan.moves:
        assert move.grasp >= 0 and move.place_grasp >= 0
        for segment in (move.transit_in, move.transfer, move.transit_out):
            assert segment.dtype == np.float64 and segment.ndim == 2 and segment.shape[1] == dof
        waypoints = move.waypoints
        assert isinstance(waypoints, np.ndarray) and waypoints.dtype == np.float64
        assert waypoints.shape == (len(move.transit_in) + len(move.transfer) +
                                   len(move.transit_out), dof)
        assert np.array_equal(waypoints[:len(move.transit_in)], move.transit_in)
        # The transfer starts where transit-in ends.
        assert np.allclose(move.transit_in[-1], move.transfer[0])
        assert move.from_pose.matrix.shape == (4, 4)
        assert move.from_pose.matrix.dtype == np.float64
    last = {}
    for move in solved.plan.moves:
        last[move.object] = move.to_pose
    for name, pose in last.items():
        assert (pose.x, pose.y) == pytest.approx((goals[name].x, goals[name].y), abs=1e-6)


def test_problem_objects_and_scene(tabletop):
    assert tabletop.scene == TABLETOP
    assert tabletop.source == GRID_4
    names = [o.name for o in tabletop.objects]
    assert names == ["c0", "c1", "c2", "c3"]
    c0 = tabletop.objects[0]
    assert c0.type == "cylinder"
    assert (c0.start.x, c0.start.y) == (0.72, 0.28)
    assert c0.start.z == pytest.approx(0.8)  # filled in from the table
    assert c0.start.matrix[:3, 3] == pytest.approx([0.72, 0.28, 0.8])


def test_a_problem_built_in_python_is_the_file_s_problem(tabletop):
    objects = [rearrange.Object(o.name, o.type, (o.start.x, o.start.y),
                                {"x": o.goal.x, "y": o.goal.y}) for o in tabletop.objects]
    built = rearrange.Problem(TABLETOP, objects, name="grid_tabletop_4.json", cache_dir=CACHE)
    assert built.fingerprint == tabletop.fingerprint
    dicts = [{"name": o.name, "type": o.type, "start": o.start, "goal": o.goal}
             for o in tabletop.objects]
    assert rearrange.Problem(TABLETOP, dicts).fingerprint == tabletop.fingerprint


def test_validate_a_solved_plan_and_its_file(solved, tabletop, tmp_path):
    report = rearrange.validate(tabletop, solved.plan)
    assert report.valid and bool(report) and report.violation is None
    assert report.states_checked > 0 and report.moves_checked == solved.moves
    path = str(tmp_path / "plan.json")
    solved.plan.save(path)
    loaded = rearrange.Plan.load(tabletop, path)
    assert loaded.source == path and len(loaded) == solved.moves
    assert rearrange.validate(tabletop, loaded).valid
    again = str(tmp_path / "again.json")
    loaded.save(again)
    assert pathlib.Path(again).read_text() == pathlib.Path(path).read_text()
    for a, b in zip(loaded.moves, solved.plan.moves):
        assert np.array_equal(a.waypoints, b.waypoints)  # bit-exact through the file


def test_a_corrupted_plan_is_rejected(solved, tabletop, tmp_path):
    path = tmp_path / "plan.json"
    solved.plan.save(str(path))
    document = json.loads(path.read_text())
    transfer = document["moves"][1]["transfer"]
    transfer[len(transfer) // 2] = [q + 0.5 for q in transfer[len(transfer) // 2]]
    corrupted = tmp_path / "corrupted.json"
    corrupted.write_text(json.dumps(document))
    plan = rearrange.Plan.load(tabletop, str(corrupted))
    report = rearrange.validate(tabletop, plan)
    assert not report.valid
    assert report.violation.move == 1 and report.violation.segment == "transfer"
    assert "move 1" in report.violation.message
    with pytest.raises(rearrange.Error) as error:
        rearrange.export_trajectory(tabletop, plan)
    assert error.value.kind == rearrange.ErrorKind.invalid_argument
    assert str(corrupted) in str(error.value) and "not a valid plan" in str(error.value)
    # The page shows an invalid plan as it is.
    summary = rearrange.view(tabletop, plan, str(tmp_path / "page.html"))
    assert summary["valid"] is False


def test_bad_files_raise_rearrange_error_naming_the_file(tabletop, tmp_path):
    with pytest.raises(rearrange.Error) as missing:
        rearrange.Problem.load(str(tmp_path / "none.json"))
    assert missing.value.kind == rearrange.ErrorKind.io
    assert missing.value.source == str(tmp_path / "none.json")
    assert isinstance(missing.value, Exception)

    malformed = tmp_path / "malformed.json"
    malformed.write_text('{"scene": ')
    with pytest.raises(rearrange.Error) as parse:
        rearrange.Problem.load(str(malformed))
    assert parse.value.kind == rearrange.ErrorKind.parse
    assert str(parse.value).startswith(str(malformed) + ": ")

    unknown = tmp_path / "unknown.json"
    unknown.write_text(json.dumps({"scene": TABLETOP, "objects": [
        {"name": "a", "type": "teapot", "start": {"x": 0.6, "y": 0.1},
         "goal": {"x": 0.7, "y": 0.3}}]}))
    with pytest.raises(rearrange.Error) as name:
        rearrange.Problem.load(str(unknown))
    assert name.value.kind == rearrange.ErrorKind.unknown_name
    assert "teapot" in name.value.reason

    with pytest.raises(rearrange.Error) as off:
        rearrange.Problem(TABLETOP, [rearrange.Object("a", "cylinder", (5.0, 5.0), (0.7, 0.3))],
                          name="far_away")
    assert off.value.kind == rearrange.ErrorKind.off_surface
    assert off.value.source == "far_away" and "objects[0].start" in off.value.reason

    plan = tmp_path / "plan.json"
    plan.write_text('{"format": "rearrange-plan", "version": 1, "moves": 3}')
    with pytest.raises(rearrange.Error) as schema:
        rearrange.Plan.load(tabletop, str(plan))
    assert schema.value.kind == rearrange.ErrorKind.schema and schema.value.source == str(plan)


def test_a_plan_of_another_problem_is_a_mismatch(solved, tmp_path):
    path = str(tmp_path / "plan.json")
    solved.plan.save(path)
    other = rearrange.Problem(TABLETOP, [rearrange.Object("a", "cylinder", (0.6, 0.1), (0.7, 0.3))])
    with pytest.raises(rearrange.Error) as error:
        rearrange.Plan.load(other, path)
    assert error.value.kind == rearrange.ErrorKind.mismatch
    for call in (lambda: rearrange.validate(other, solved.plan),
                 lambda: rearrange.export_trajectory(other, solved.plan),
                 lambda: rearrange.view(other, solved.plan, str(tmp_path / "page.html"))):
        with pytest.raises(rearrange.Error) as error:
            call()
        assert error.value.kind == rearrange.ErrorKind.mismatch
    assert not (tmp_path / "page.html").exists()


def test_methods_and_options_are_the_cli_s(tabletop):
    names = rearrange.methods()
    assert names[0] == "mrs" and "birrt-fmrs" in names and "buffer-alloc" in names
    assert set(rearrange.mcr_methods()) <= set(names)
    assert rearrange.mcr_strategies() == ["greedy", "exact"]
    assert {"tabletop", "shelf", "planar"} <= set(rearrange.environments())
    cli = subprocess.run([os.environ["REARRANGE_CLI"], "solve", "--help"], capture_output=True,
                         text=True, check=True).stdout
    assert ", ".join(names) in " ".join(cli.split())
    with pytest.raises(rearrange.Error) as method:
        rearrange.solve(tabletop, "astar")
    assert method.value.kind == rearrange.ErrorKind.unknown_name
    assert "birrt-fmrs" in method.value.reason  # names the choices
    with pytest.raises(rearrange.Error) as mcr:
        rearrange.solve(tabletop, "fmrs", mcr="best")
    assert mcr.value.kind == rearrange.ErrorKind.invalid_argument
    with pytest.raises(rearrange.Error):
        rearrange.solve(tabletop, "fmrs", time_limit=-1)
    with pytest.raises(rearrange.Error) as vertices:
        rearrange.Problem.load(GRID_4, vertices=0)
    assert vertices.value.kind == rearrange.ErrorKind.invalid_argument
    assert vertices.value.source == "vertices"
    exact = rearrange.solve(tabletop, "fmrs", mcr="exact", improve=0)
    assert exact.solved and exact.valid and exact.mcr == "exact"
    assert rearrange.solve(tabletop, "birrt-pp", improve=0).mcr is None


def test_work_limit_is_deterministic(tabletop):
    runs = [rearrange.solve(tabletop, "birrt-fmrs", time_limit=None, seed=3, work_limit=200,
                            improve=0) for _ in range(2)]
    assert runs[0].solved and runs[1].solved
    assert [(m.object, m.grasp) for m in runs[0].plan.moves] == \
        [(m.object, m.grasp) for m in runs[1].plan.moves]


def test_time_limit_is_honoured(cycle):
    start = time.monotonic()
    result = rearrange.solve(cycle, "birrt-pp", time_limit=1.0, improve=0)
    wall = time.monotonic() - start
    assert not result.solved and result.status == "timeout"
    assert result.valid is None and result.plan is None and result.duration is None
    # Within a margin for a loaded machine (ctest -j), far from the 12 objects' minutes.
    assert 1.0 <= result.seconds < 2.0
    assert wall < 4.0


def test_solve_releases_the_gil(cycle):
    ticks = 0
    done = threading.Event()

    def solve():
        rearrange.solve(cycle, "birrt-pp", time_limit=1.0, improve=0)
        done.set()

    worker = threading.Thread(target=solve)
    worker.start()
    while not done.wait(0.01):
        ticks += 1
    worker.join()
    assert ticks > 50  # the main thread ran all along


def test_ctrl_c_stops_a_long_solve():
    script = (
        "import sys, time\n"
        "import rearrange\n"
        "from problems import cycle_problem\n"
        "problem = cycle_problem()\n"
        "problem.prepare()\n"
        "print('solving', flush=True)\n"
        "start = time.monotonic()\n"
        "try:\n"
        "    rearrange.solve(problem, 'birrt-pp', time_limit=300, improve=0)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted after %.3f' % (time.monotonic() - start), flush=True)\n"
        "    sys.exit(0)\n"
        "sys.exit(3)\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(HERE), env.get("PYTHONPATH", "")])
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                             stderr=subprocess.DEVNULL, text=True, env=env)
    try:
        assert child.stdout.readline().strip() == "solving"
        time.sleep(1.0)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=20)
        stopped = time.monotonic() - sent
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 0, out
    assert out.startswith("interrupted after ")
    assert 1.0 <= float(out.split()[-1]) < 5.0
    assert stopped < 3.0


def test_export_has_the_cli_s_layout(solved, tabletop, tmp_path):
    exported = rearrange.export_trajectory(tabletop, solved.plan)
    plan = str(tmp_path / "plan.json")
    out = str(tmp_path / "trajectory.json")
    solved.plan.save(plan)
    subprocess.run([os.environ["REARRANGE_CLI"], "export", GRID_4, plan, "--out", out],
                   capture_output=True, check=True)
    written = json.loads(pathlib.Path(out).read_text())
    assert exported == written
    assert len(exported["points"]) > 0 and len(exported["events"]) == 2 * solved.moves


def test_view_writes_the_page(solved, tabletop, tmp_path):
    page = tmp_path / "page.html"
    summary = rearrange.view(tabletop, solved.plan, str(page))
    assert summary["mode"] == "plan" and summary["valid"] is True and summary["frames"] > 0
    assert page.read_text().lstrip().lower().startswith("<!doctype html")
    problem_page = rearrange.view(tabletop, None, str(tmp_path / "problem.html"))
    assert problem_page["valid"] is None


def test_benchmark_runs_the_planar_environment(tmp_path):
    runs = rearrange.benchmark("planar", methods=["fmrs", "birrt-pp"], objects=[2], runs=2,
                               time_limit=5, improve=0, cache_dir=str(tmp_path))
    assert len(runs) == 4
    assert {r["method"] for r in runs} == {"fmrs", "birrt-pp"}
    assert all(r["env"] == "planar" and r["objects"] == 2 for r in runs)
    assert all(r["solved"] and r["valid"] for r in runs)
    with pytest.raises(rearrange.Error) as error:
        rearrange.benchmark("kitchen")
    assert error.value.kind == rearrange.ErrorKind.unknown_name


def test_help_shows_the_contract():
    assert "Ctrl-C" in rearrange.solve.__doc__
    assert rearrange.Problem.__module__ == "rearrange"
    assert rearrange.Error.__module__ == "rearrange"
    stubs = pathlib.Path(rearrange.__file__).with_name("__init__.pyi")
    assert stubs.is_file() and pathlib.Path(rearrange.__file__).with_name("py.typed").is_file()
