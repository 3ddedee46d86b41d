"""An independent numpy model of the leg (docs/model.md §1) and its RK4 plant, for closing
the loop around the FMU in plant = external mode."""

import numpy as np

M = np.array([0.10, 0.30, 0.15])
L = np.array([0.12, 0.36, 0.36])
LC = np.array([0.060, 0.180, 0.175])
INERTIA = np.array([1.20e-4, 3.24e-3, 1.62e-3])
G = np.array([-9.81, 0.0, 0.0])


def com_points(q):
    """The three link COMs in {0}, from eq. 1's form with shortened lengths."""
    s1, c1 = np.sin(q[0]), np.cos(q[0])

    def point(offset, a, b):
        reach = a * np.cos(q[1]) + b * np.cos(q[1] + q[2])
        return np.array([-offset * s1 + c1 * reach, offset * c1 + s1 * reach, a * np.sin(q[1]) + b * np.sin(q[1] + q[2])])

    return [point(LC[0], 0, 0), point(L[0], LC[1], 0), point(L[0], L[1], LC[2])]


def mass_matrix(q):
    s2, c2, c3 = np.sin(q[1]), np.cos(q[1]), np.cos(q[2])
    s23, c23 = np.sin(q[1] + q[2]), np.cos(q[1] + q[2])
    m1, m2, m3 = M
    l1, l2 = L[0], L[1]
    lc1, lc2, lc3 = LC
    i1, i2, i3 = INERTIA
    a3 = l2 * c2 + lc3 * c23
    b3 = l2 * s2 + lc3 * s23
    m11 = m1 * lc1**2 + i1 + (m2 + m3) * l1**2 + (i2 + m2 * lc2**2) * c2**2 + i3 * c23**2 + m3 * a3**2
    m12 = l1 * (m2 * lc2 * s2 + m3 * b3)
    m13 = m3 * l1 * lc3 * s23
    m22 = i2 + m2 * lc2**2 + i3 + m3 * (l2**2 + lc3**2 + 2 * l2 * lc3 * c3)
    m23 = i3 + m3 * (lc3**2 + l2 * lc3 * c3)
    m33 = i3 + m3 * lc3**2
    return np.array([[m11, m12, m13], [m12, m22, m23], [m13, m23, m33]])


def potential(q):
    return -sum(m * G @ p for m, p in zip(M, com_points(q)))


def accel(q, qd, tau, h=1e-6):
    """q̈ from Lagrange's equations, with ∂M/∂q and ∂U/∂q by central differences.

    Deliberately not the FMU's closed form: an independent check of the plant."""
    dm = [(mass_matrix(q + h * e) - mass_matrix(q - h * e)) / (2 * h) for e in np.eye(3)]
    m_dot = sum(d * w for d, w in zip(dm, qd))
    coriolis = m_dot @ qd - 0.5 * np.array([qd @ d @ qd for d in dm])
    gravity = np.array([(potential(q + h * e) - potential(q - h * e)) / (2 * h) for e in np.eye(3)])
    return np.linalg.solve(mass_matrix(q), tau - coriolis - gravity)


def rk4(q, qd, tau, period, substeps=10):
    h = period / substeps
    for _ in range(substeps):
        k1q, k1v = qd, accel(q, qd, tau)
        k2q, k2v = qd + h / 2 * k1v, accel(q + h / 2 * k1q, qd + h / 2 * k1v, tau)
        k3q, k3v = qd + h / 2 * k2v, accel(q + h / 2 * k2q, qd + h / 2 * k2v, tau)
        k4q, k4v = qd + h * k3v, accel(q + h * k3q, qd + h * k3v, tau)
        q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qd = qd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return q, qd
