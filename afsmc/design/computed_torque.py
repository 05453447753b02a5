"""The computed-torque baseline's gains: the design's surface and its loop bandwidth, nothing else.

Computed torque commands the nominal model's inverse dynamics at an acceleration that puts
feedback on the error. Here that feedback is a linear law on the design's own surface,

.. math:: \\tau = \\mathrm{RNEA}\\big(q, \\dot q,\\ a_{ref} + \\tfrac{\\omega}{K_d}\\, s\\big),
          \\qquad a_{ref} = \\ddot q_d + K_d^{-1}(K_p \\dot e + K_i e),

so that on the nominal model ṡ = −ω s: s decays at the rate ω and the error follows s through
the surface (bandwidth λ). Written on the error it is a PID in acceleration,
a = q̈_d + K_D ė + K_P e + K_I ∫e with K_D = ω + K_p/K_d, K_P = ω K_p/K_d + K_i/K_d and
K_I = ω K_i/K_d: on the derived surface (K_d = 1, K_p = 2λ, K_i = λ²) its poles are λ, λ and ω.

ω is the design's s-loop bandwidth (``Design.loop_bandwidth``), the one the reaching laws are
sized to: ρ/T in an ideal loop, lower where the estimator's lag or the noise budget limits
it. One control period then moves s by T ω = ρ on the nominal plant, the per-period loop gain
every law is held to, and at most ρ/(1 − δ) ≤ 1 on a plant lighter than the model by δ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.types import Vector


@dataclass(frozen=True)
class ComputedTorqueGains:
    """The computed-torque law of a design, per joint.

    Attributes:
        surface: The sliding surface it feeds back (the design's).
        rate: ω, the rate s decays at on the nominal model [rad/s].
    """

    surface: SurfaceGains
    rate: Vector

    @property
    def feedback(self) -> Vector:
        """ω/K_d: the acceleration per unit of s [rad/s² per unit of s]."""
        return self.rate / self.surface.kd

    @property
    def derivative(self) -> Vector:
        """K_D = ω + K_p/K_d, the gain on ė of the equivalent PID [1/s]."""
        g = self.surface
        return self.rate + g.kp / g.kd

    @property
    def proportional(self) -> Vector:
        """K_P = ω K_p/K_d + K_i/K_d, the gain on e [1/s²]."""
        g = self.surface
        return self.rate * g.kp / g.kd + g.ki / g.kd

    @property
    def integral(self) -> Vector:
        """K_I = ω K_i/K_d, the gain on ∫e [1/s³]."""
        g = self.surface
        return self.rate * g.ki / g.kd

    def loop_gain(self, control_dt: float) -> float:
        """T max ω: how far one control period moves s on the nominal plant [-]."""
        return float(control_dt * np.max(self.rate))


def computed_torque_gains(surface: SurfaceGains, loop_bandwidth: Vector) -> ComputedTorqueGains:
    """The law of the module docstring: the design's surface, s decaying at its loop bandwidth [rad/s]."""
    return ComputedTorqueGains(surface, np.asarray(loop_bandwidth, dtype=float).copy())
