"""ErDpole against an independent Python RK4 of the same equations, plus the API contract."""
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import dpole_reference as ref
import ErDpole

R = [1.944, 1.215, 0.10472, 0.135088, 0.10472, 0.135088]


def make_task(seed=None):
    task = ErDpole.PyErProblem()
    obs = np.zeros(3, np.float32)
    act = np.zeros(1, np.float32)
    done = np.zeros(1, np.int32)
    task.copyObs(obs)
    task.copyAct(act)
    task.copyDone(done)
    if seed is not None:
        task.seed(seed)
    return task, obs, act, done


def test_sizes_and_bounds():
    task = ErDpole.PyErProblem()
    assert (task.ninputs, task.noutputs, task.nrobots) == (3, 1, 1)
    assert (task.low, task.high) == (-1.0, 1.0)


START_STATES = [
    [0.0, 0.0, 0.01, 0.0, 0.0, 0.0],
    [0.5, -0.3, -0.05, 0.1, 0.08, -0.12],
    [-1.9, 1.2, 0.1, -0.13, -0.1, 0.13],
]


def action_sequences(n):
    steps = np.arange(n)
    return {
        "zero": np.zeros(n),
        "push": np.full(n, 0.7),
        "sine": np.sin(steps * 0.3) * 0.9,
        "saturating": np.sin(steps * 0.11) * 3.0,   # beyond [-1, 1]: clipped by both
    }


@pytest.mark.parametrize("start", START_STATES)
@pytest.mark.parametrize("name", ["zero", "push", "sine", "saturating"])
def test_trajectory_matches_python_rk4(start, name):
    """200 control steps from a fixed state under a fixed action sequence; the poles may
    fall (the bounds only set done), the dynamics keep running in both models."""
    task, obs, act, done = make_task()
    task.set_state(start)
    state = list(start)
    for a in action_sequences(200)[name]:
        act[0] = a
        reward = task.step()
        state, ref_reward, ref_done = ref.control_step(state, float(np.float32(a)))
        got = task.get_state()
        np.testing.assert_allclose(got, state, rtol=0, atol=1e-9)
        assert reward == ref_reward
        assert bool(done[0]) == ref_done == task.isDone()
        np.testing.assert_array_equal(obs, np.float32(np.array(ref.observation(list(got)))))


def test_observation_scaling_by_hand():
    task, obs, act, done = make_task()
    task.set_state([2.4, 0.0, 0.26, 0.0, -0.13, 0.0])
    np.testing.assert_array_equal(obs, np.float32([0.5, 0.5, -0.25]))
    assert done[0] == 0


def test_clipping_equals_saturated_action():
    a, oa, aa, _ = make_task()
    b, ob, ab, _ = make_task()
    start = [0.1, 0.0, 0.02, 0.0, -0.01, 0.0]
    a.set_state(start)
    b.set_state(start)
    for k in range(20):
        aa[0] = 7.5 if k % 2 == 0 else -4.0
        ab[0] = 1.0 if k % 2 == 0 else -1.0
        a.step()
        b.step()
    np.testing.assert_array_equal(a.get_state(), b.get_state())


def test_one_step_by_hand_from_rest():
    """Poles upright, at rest, full push: x'' = F / (M + m1/4 + m2/4) at the first
    derivative evaluation (cos = 1); after 0.02 s x is about 0.5 x'' t^2."""
    task, obs, act, done = make_task()
    task.set_state([0, 0, 0, 0, 0, 0])
    act[0] = 1.0
    task.step()
    xdd = 10.0 / (1.0 + 0.1 * 0.25 + 0.05 * 0.25)
    x = task.get_state()[0]
    assert abs(x - 0.5 * xdd * 0.02 ** 2) < 0.05 * x
    # pushing the cart right tips both poles to negative angles
    assert task.get_state()[2] < 0 and task.get_state()[4] < 0


# --- failure bounds -----------------------------------------------------------------

def after_one_step(state):
    return ref.control_step(list(state), 0.0)[0]


def start_angle_reaching(target, index):
    """Initial angle of pole `index` (others zero, at rest, no force) whose angle after one
    control step equals `target` (bisection on the Python model; monotone here)."""
    lo, hi = 0.3, 0.7
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        s = [0.0] * 6
        s[2 + 2 * index] = mid
        if after_one_step(s)[2 + 2 * index] < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_cart_bound(sign):
    eps = 1e-9
    for x0, failed in ((2.4 - eps, False), (2.4 + eps, True)):
        # upright poles at rest with no force stay exactly still
        task, obs, act, done = make_task()
        task.set_state([sign * x0, 0, 0, 0, 0, 0])
        assert task.step() == (0.0 if failed else 1.0)
        assert task.get_state()[0] == sign * x0
        assert done[0] == int(failed) and task.isDone() == failed


@pytest.mark.parametrize("index", [0, 1])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_pole_bound(index, sign):
    margin = 1e-7
    for target, failed in ((ref.ANGLE_LIMIT - margin, False), (ref.ANGLE_LIMIT + margin, True)):
        start = [0.0] * 6
        start[2 + 2 * index] = sign * start_angle_reaching(target, index)
        task, obs, act, done = make_task()
        task.set_state(start)
        reward = task.step()
        angle = task.get_state()[2 + 2 * index]
        assert abs(abs(angle) - target) < 1e-9
        assert reward == (0.0 if failed else 1.0)
        assert done[0] == int(failed)


def test_nan_action_ends_episode():
    task, obs, act, done = make_task()
    task.set_state([0, 0, 0, 0, 0, 0])
    act[0] = np.nan
    assert task.step() == 0.0 and done[0] == 1


# --- resets and seeds ---------------------------------------------------------------

def reset_states(task, n):
    out = []
    for _ in range(n):
        task.reset()
        out.append(task.get_state())
    return np.array(out)


def test_same_seed_same_resets_and_episode():
    a, oa, aa, da = make_task(seed=42)
    b, ob, ab, db = make_task(seed=42)
    np.testing.assert_array_equal(reset_states(a, 5), reset_states(b, 5))
    for task, _act in ((a, aa), (b, ab)):
        task.seed(7)
        task.reset()
    for k in range(100):
        aa[0] = ab[0] = math.sin(k)
        assert a.step() == b.step()
        np.testing.assert_array_equal(oa, ob)
    c, *_ = make_task(seed=43)
    a.seed(42)
    assert not np.array_equal(reset_states(a, 5), reset_states(c, 5))


def test_reset_ranges_and_observation():
    task, obs, act, done = make_task(seed=3)
    done[0] = 1
    states = reset_states(task, 4000)
    assert done[0] == 0 and not task.isDone()
    assert np.all(np.abs(states) < R)
    # uniform over (-r, r): the extremes come close to the bounds, mean near 0
    assert np.all(states.max(axis=0) > 0.99 * np.array(R))
    assert np.all(states.min(axis=0) < -0.99 * np.array(R))
    assert np.all(np.abs(states.mean(axis=0)) < 0.05 * np.array(R))
    np.testing.assert_array_equal(obs, np.float32(ref.observation(list(states[-1]))))


def test_unseeded_instances_are_deterministic():
    a, *_ = make_task()
    b, *_ = make_task()
    np.testing.assert_array_equal(reset_states(a, 3), reset_states(b, 3))


def test_two_instances_do_not_interfere():
    def run_alone(seed, actions):
        task, obs, act, done = make_task(seed=seed)
        task.reset()
        trace = []
        for a in actions:
            act[0] = a
            trace.append((task.step(), obs.copy(), int(done[0])))
        return trace

    acts_a = np.sin(np.arange(60) * 0.2)
    acts_b = np.cos(np.arange(60) * 0.5)
    alone_a, alone_b = run_alone(1, acts_a), run_alone(2, acts_b)
    a, oa, aa, da = make_task(seed=1)
    b, ob, ab, db = make_task(seed=2)
    a.reset()
    b.seed(99)          # seeding and resetting b must not move a's generator
    b.seed(2)
    b.reset()
    for k in range(60):
        aa[0], ab[0] = acts_a[k], acts_b[k]
        ra = a.step()
        rb = b.step()
        assert ra == alone_a[k][0] and rb == alone_b[k][0]
        np.testing.assert_array_equal(oa, alone_a[k][1])
        np.testing.assert_array_equal(ob, alone_b[k][1])
        assert da[0] == alone_a[k][2] and db[0] == alone_b[k][2]


# --- buffers ------------------------------------------------------------------------

def test_registered_buffers_are_kept_alive():
    task = ErDpole.PyErProblem()
    arrays = [np.zeros(3, np.float32), np.zeros(1, np.float32), np.zeros(1, np.int32),
              np.zeros(100)]
    before = [sys.getrefcount(a) for a in arrays]
    for reg, arr in zip((task.copyObs, task.copyAct, task.copyDone, task.copyDobj), arrays, strict=True):
        reg(arr)
    assert all(sys.getrefcount(a) > b for a, b in zip(arrays, before, strict=True))


def test_bad_buffers_raise_clear_errors():
    """Run in a subprocess so a crash (instead of an exception) fails the test."""
    script = textwrap.dedent("""
        import numpy as np, ErDpole
        t = ErDpole.PyErProblem()
        cases = [
            ("copyObs", np.zeros(3, np.float64), TypeError, "float32"),
            ("copyObs", np.zeros(4, np.float32), ValueError, "3 elements"),
            ("copyObs", np.zeros(2, np.float32), ValueError, "3 elements"),
            ("copyObs", np.zeros(6, np.float32)[::2], ValueError, "contiguous"),
            ("copyObs", [0.0, 0.0, 0.0], TypeError, "numpy.ndarray"),
            ("copyAct", np.zeros(1, np.int32), TypeError, "float32"),
            ("copyAct", np.zeros(2, np.float32), ValueError, "1 elements"),
            ("copyDone", np.zeros(1, np.float64), TypeError, "int32"),
            ("copyDone", np.zeros(2, np.int32), ValueError, "1 elements"),
            ("copyDobj", np.zeros(50), ValueError, "at least 90"),
            ("copyDobj", np.zeros(100, np.float32), TypeError, "float64"),
        ]
        ro = np.zeros(3, np.float32); ro.flags.writeable = False
        cases.append(("copyObs", ro, ValueError, "writeable"))
        for method, arr, exc, words in cases:
            try:
                getattr(t, method)(arr)
            except exc as e:
                assert words in str(e) and method in str(e), (method, str(e))
            else:
                raise SystemExit(f"{method} accepted a bad buffer")
        for call in (t.reset, t.step, t.render):
            try:
                call()
            except RuntimeError as e:
                assert "copy" in str(e)
            else:
                raise SystemExit(f"{call.__name__} ran without buffers")
        for bad in ([0.0] * 5, "abc"):
            try:
                t.set_state(bad)
            except (ValueError, TypeError):
                pass
            else:
                raise SystemExit("set_state accepted a bad state")
        try:
            t.seed(-1)
        except ValueError:
            pass
        else:
            raise SystemExit("negative seed accepted")
        print("all-raised")
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    assert "all-raised" in proc.stdout


# --- rendering records --------------------------------------------------------------

def test_render_records_by_hand():
    task, obs, act, done = make_task()
    dobj = np.full(200, -7.0)
    task.copyDobj(dobj)
    th1, th2 = 0.1, -0.2
    task.set_state([1.0, 0.0, th1, 0.0, th2, 0.0])
    task.render()
    rec = dobj[:100].reshape(10, 10)
    types = rec[:, 0]
    assert list(types) == [2, 2, 2, 4, 3, 3, 2, 2, 6, 0]     # shapes, the scale, the end
    assert rec[8, 1] == pytest.approx(0.05) and rec[8, 2] == 1   # 50 px/m, in metres
    assert np.all(dobj[100:] == -7.0)          # nothing written past the end record
    # track from -2.4 m to 2.4 m at 50 px/m around x = 200 px
    assert rec[0, 1] == 80.0 and rec[0, 3] == 320.0 and rec[0, 2] == rec[0, 4]
    # cart centred at 200 + 50 * 1.0 = 250 px
    assert 0.5 * (rec[3, 1] + rec[3, 3]) == pytest.approx(250.0)
    hinge_x, hinge_y = rec[6, 1], rec[6, 2]
    assert hinge_x == pytest.approx(250.0)
    # poles: 2 * half-length * 50 px long, leaning right for positive angles
    assert rec[6, 3] == pytest.approx(hinge_x + 50.0 * math.sin(th1))
    assert rec[6, 4] == pytest.approx(hinge_y + 50.0 * math.cos(th1))
    assert rec[7, 3] == pytest.approx(hinge_x + 25.0 * math.sin(th2))
    assert rec[7, 4] == pytest.approx(hinge_y + 25.0 * math.cos(th2))
    # colours are RGB in [0, 1]
    assert np.all((rec[:8, 5:8] >= 0) & (rec[:8, 5:8] <= 1))


def test_sin_cos_within_two_ulp_of_libm():
    """The task's polynomial sin/cos (|x| <= 1) and its libm fallback (beyond)."""
    xs = np.concatenate([np.linspace(-1.0, 1.0, 20001), np.linspace(-40, 40, 1001),
                         [0.0, -0.0, 1e-300, 0.628329, 1.0, np.nextafter(1.0, 2.0)]])
    for x in xs:
        s, c = ErDpole._sin_cos(float(x))
        for got, want in ((s, math.sin(x)), (c, math.cos(x))):
            ulp = math.ulp(want) if want != 0 else 5e-324
            assert abs(got - want) <= 2 * ulp, (x, got, want)
    s, c = ErDpole._sin_cos(float("nan"))
    assert math.isnan(s) and math.isnan(c)
