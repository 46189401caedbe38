#!/usr/bin/python3
"""Linear theory of a drop's capillary oscillation (issue #18): the normal mode n of a viscous
drop (density rho_i, viscosity mu_i, radius R) in a viscous ambient (rho_o, mu_o) with surface
tension sigma, in 2D (a cylinder, mode cos n theta) and 3D (a sphere, mode P_n(cos theta)).

The interface r = R + eta e^{st} (angular factor) and the flow in each fluid are a potential
part (grad Phi, pressure -rho s Phi) plus a vortical part that obeys s u = nu lap u (2D: the
stream function I_n(qr), K_n(qr); 3D: the poloidal field of i_n(qr), k_n(qr); q = sqrt(s/nu)).
Five conditions at r = R - both normal velocities equal s eta, the tangential velocity and the
tangential stress are continuous, and the normal stress jumps by sigma times the curvature
change (n^2 - 1) eta / R^2 (2D) or (n - 1)(n + 2) eta / R^2 (3D) - make a 5x5 system whose
determinant vanishes at the complex rate s = -gamma + i omega. This is the normal-mode analysis
of Miller & Scriven (J. Fluid Mech. 32, 1968) written for both dimensions. Its limits, checked by
tests/validation/test_oscillating_drop.py:
  inviscid: omega0^2 = n(n^2 - 1) sigma / ((rho_i + rho_o) R^3)                    (2D)
            omega0^2 = n(n+1)(n-1)(n+2) sigma / (((n+1) rho_i + n rho_o) R^3)        (3D, Lamb)
  a drop in vacuum, small nu: gamma = 2n(n-1) nu / R^2 (2D), (n-1)(2n+1) nu / R^2 (3D, Lamb);
  two equal fluids, nu -> 0: the interface's boundary layer, gamma -> n sqrt(nu omega / 2) / (2R)
  plus the bulk 2n^2 nu / R^2 (2D).
Densities must be > 0 (the scene format's range starts at 1e-6).

    /usr/bin/python3 tools/capillary_theory.py --dimension 2 --radius 0.25 --sigma 1 \
        --rho 1 1 --mu 0.01 0.01 [--n 2]
prints omega0, omega and gamma.
"""
import argparse
import math

import numpy as np
import scipy.special as sp


def inviscid_frequency(dimension, n, radius, sigma, rho_i, rho_o):
    if dimension == 2:
        return math.sqrt(n * (n * n - 1) * sigma / ((rho_i + rho_o) * radius ** 3))
    return math.sqrt(n * (n + 1) * (n - 1) * (n + 2) * sigma
                     / (((n + 1) * rho_i + n * rho_o) * radius ** 3))


def _radial_profile(dimension, n, q, r, inside):
    """(f, f') of the vortical field's radial function at r, both times one constant (the
    exponentially scaled Bessel functions: a column of the system may be scaled freely, and the
    unscaled ones overflow at small viscosity, qR ~ 1e3)."""
    z = q * r
    if dimension == 2:  # I_n, K_n; I_n' = I_{n-1} - (n/z) I_n, K_n' = -K_{n-1} - (n/z) K_n
        if inside:
            f = sp.ive(n, z)
            return f, q * (sp.ive(n - 1, z) - n / z * f)
        f = sp.kve(n, z)
        return f, q * (-sp.kve(n - 1, z) - n / z * f)
    # i_n, k_n = sqrt(pi / 2z) I_{n+1/2}, K_{n+1/2} (up to a constant);
    # i_n' = i_{n-1} - ((n+1)/z) i_n, k_n' = -k_{n-1} - ((n+1)/z) k_n  (DLMF 10.51.5)
    c = np.sqrt(np.pi / (2 * z))
    if inside:
        f = c * sp.ive(n + 0.5, z)
        return f, q * (c * sp.ive(n - 0.5, z) - (n + 1) / z * f)
    f = c * sp.kve(n + 0.5, z)
    return f, q * (-c * sp.kve(n - 0.5, z) - (n + 1) / z * f)


def _vortical(dimension, n, q, r, inside):
    """(a, a', b, b') of the vortical field at r: u_r = a (angular factor), u_theta = b."""
    f, df = _radial_profile(dimension, n, q, r, inside)
    if dimension == 2:
        # u = curl(psi z), psi = f(r) sin n theta: u_r = n f / r, u_theta = -f'.
        ddf = q * q * f - df / r + n * n * f / (r * r)  # the modified Bessel equation
        return n * f / r, n * (df / r - f / (r * r)), -df, -ddf
    # u = curl curl(x psi), psi = f(r) P_n: u_r = n(n+1) f / r, u_theta = (f / r + f') dP_n.
    ddf = q * q * f - 2 * df / r + n * (n + 1) * f / (r * r)
    m = n * (n + 1)
    return m * f / r, m * (df / r - f / (r * r)), f / r + df, df / r - f / (r * r) + ddf


def _potential(dimension, n, r, inside):
    """(a, a', b, b', Phi) of the potential field at r."""
    if dimension == 2:
        if inside:  # Phi = r^n cos n theta
            return (n * r ** (n - 1), n * (n - 1) * r ** (n - 2), -n * r ** (n - 1),
                    -n * (n - 1) * r ** (n - 2), r ** n)
        return (-n * r ** (-n - 1), n * (n + 1) * r ** (-n - 2), -n * r ** (-n - 1),
                n * (n + 1) * r ** (-n - 2), r ** (-n))
    if inside:  # Phi = r^n P_n; u_theta = r^{n-1} dP_n
        return (n * r ** (n - 1), n * (n - 1) * r ** (n - 2), r ** (n - 1),
                (n - 1) * r ** (n - 2), r ** n)
    return (-(n + 1) * r ** (-n - 2), (n + 1) * (n + 2) * r ** (-n - 3), r ** (-n - 2),
            -(n + 2) * r ** (-n - 3), r ** (-n - 1))


def _shear(dimension, n, a, b, db, r):
    """tau_r_theta / mu (angular factor removed)."""
    return db - b / r + (-n * a / r if dimension == 2 else a / r)


def dispersion_matrix(s, dimension, n, radius, sigma, rho, mu):
    """The 5x5 matrix of (Phi_i, Phi_o, psi_i, psi_o, eta) at rate s; rho, mu = (inner, outer)."""
    R = radius
    curvature = (n * n - 1 if dimension == 2 else (n - 1) * (n + 2)) / R ** 2
    cols = []
    for inside, rho_k, mu_k in ((True, rho[0], mu[0]), (False, rho[1], mu[1])):
        a, da, b, db, phi = _potential(dimension, n, R, inside)
        cols.append((inside, a, da, b, db, rho_k * s * phi, mu_k))
    for inside, rho_k, mu_k in ((True, rho[0], mu[0]), (False, rho[1], mu[1])):
        q = np.sqrt(complex(s) / (mu_k / rho_k))
        a, da, b, db = _vortical(dimension, n, q, R, inside)
        cols.append((inside, a, da, b, db, 0.0, mu_k))
    M = np.zeros((5, 5), dtype=complex)
    for j, (inside, a, da, b, db, minus_p, mu_k) in enumerate(cols):
        side = 1.0 if inside else -1.0
        M[0 if inside else 1, j] = a                           # u_r = s eta, each side
        M[2, j] = side * b                                     # u_theta continuous
        M[3, j] = side * mu_k * _shear(dimension, n, a, b, db, R)  # tau_r_theta continuous
        M[4, j] = side * (minus_p + 2 * mu_k * da)             # [-p + 2 mu u_r'] = -sigma kappa'
    M[0, 4] = M[1, 4] = -s
    M[4, 4] = sigma * curvature
    return M


def _scaled_determinant(s, args):
    M = dispersion_matrix(s, *args)
    return np.linalg.det(M / np.abs(M).max(axis=0))


def damped_mode(dimension, n, radius, sigma, rho, mu):
    """(omega0, omega, gamma): the least-damped oscillating root s = -gamma + i omega, found by
    the secant method from the inviscid frequency with Lamb's vacuum damping of the inner fluid."""
    omega0 = inviscid_frequency(dimension, n, radius, sigma, rho[0], rho[1])
    if max(mu) == 0:
        return omega0, omega0, 0.0
    # An inviscid fluid beside a viscous one: its viscosity as 1e-9 of the other's (a vortical
    # layer that thin carries nothing; the 5x5 system needs both fluids' vortical parts).
    mu = tuple(m if m > 0 else 1e-9 * max(mu) for m in mu)
    nu = mu[0] / rho[0]
    gamma0 = (2 * n * (n - 1) if dimension == 2 else (n - 1) * (2 * n + 1)) * nu / radius ** 2
    args = (dimension, n, radius, sigma, rho, mu)
    s0, s1 = complex(-gamma0, omega0), complex(-1.1 * gamma0 - 1e-3 * omega0, 0.99 * omega0)
    f0, f1 = _scaled_determinant(s0, args), _scaled_determinant(s1, args)
    for _ in range(200):
        if f1 == f0:
            break
        s2 = s1 - f1 * (s1 - s0) / (f1 - f0)
        s0, f0, s1 = s1, f1, s2
        f1 = _scaled_determinant(s1, args)
        if abs(s1 - s0) < 1e-13 * abs(s1):
            break
    else:
        raise RuntimeError("the dispersion relation did not converge")
    return omega0, s1.imag, -s1.real


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--dimension", type=int, choices=(2, 3), required=True)
    p.add_argument("--n", type=int, default=2)
    p.add_argument("--radius", type=float, required=True)
    p.add_argument("--sigma", type=float, required=True)
    p.add_argument("--rho", type=float, nargs=2, required=True, metavar=("INNER", "OUTER"))
    p.add_argument("--mu", type=float, nargs=2, required=True, metavar=("INNER", "OUTER"))
    a = p.parse_args()
    omega0, omega, gamma = damped_mode(a.dimension, a.n, a.radius, a.sigma, a.rho, a.mu)
    print(f"omega0 {omega0:.6g}  omega {omega:.6g}  gamma {gamma:.6g}  "
          f"period {2 * math.pi / omega:.6g}")


if __name__ == "__main__":
    main()
