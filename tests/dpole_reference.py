"""An independent pure-Python model of the double-pole cart (doc/environments.md, ErDpole),
used by the tests to check the C++ task: the same equations, written from that description,
no shared code."""
import math

GRAVITY = -9.8
CART_MASS = 1.0
MASSES = (0.1, 0.05)
HALF_LENGTHS = (0.5, 0.25)
HINGE_FRICTION = 2e-6
FORCE = 10.0
TAU = 0.01
X_LIMIT = 2.4
ANGLE_LIMIT = 0.628329


def accelerations(state, force):
    """Returns (x'', th1'', th2'') for state [x, x', th1, th1', th2, th2']."""
    th = (state[2], state[4])
    thd = (state[3], state[5])
    f_eff = []
    m_eff = []
    t = []
    for i in range(2):
        m, l = MASSES[i], HALF_LENGTHS[i]
        ti = HINGE_FRICTION * thd[i] / (m * l)
        t.append(ti)
        f_eff.append(m * l * thd[i] ** 2 * math.sin(th[i])
                     + 0.75 * m * math.cos(th[i]) * (ti + GRAVITY * math.sin(th[i])))
        m_eff.append(m * (1 - 0.75 * math.cos(th[i]) ** 2))
    xdd = (force + f_eff[0] + f_eff[1]) / (m_eff[0] + m_eff[1] + CART_MASS)
    thdd = [-0.75 * (xdd * math.cos(th[i]) + GRAVITY * math.sin(th[i]) + t[i]) / HALF_LENGTHS[i]
            for i in range(2)]
    return xdd, thdd[0], thdd[1]


def derivative(state, force):
    xdd, th1dd, th2dd = accelerations(state, force)
    return [state[1], xdd, state[3], th1dd, state[5], th2dd]


def rk4_step(state, force, h=TAU):
    def shifted(k, c):
        return [s + c * d for s, d in zip(state, k, strict=True)]
    k1 = derivative(state, force)
    k2 = derivative(shifted(k1, h / 2), force)
    k3 = derivative(shifted(k2, h / 2), force)
    k4 = derivative(shifted(k3, h), force)
    return [s + h / 6 * (a + 2 * b + 2 * c + d) for s, a, b, c, d in zip(state, k1, k2, k3, k4, strict=True)]


def control_step(state, action):
    """One control step: clipped action, two RK4 steps. Returns (state, reward, done)."""
    force = FORCE * min(1.0, max(-1.0, action))
    state = rk4_step(rk4_step(state, force), force)
    failed = (abs(state[0]) > X_LIMIT or abs(state[2]) > ANGLE_LIMIT
              or abs(state[4]) > ANGLE_LIMIT)
    return state, (0.0 if failed else 1.0), failed


def observation(state):
    return [state[0] / 4.8, state[2] / 0.52, state[4] / 0.52]
