"""The paper's adaptive impedance scheme (Section 4): gains, the Lyapunov
design of eq. (11), the controller state, the compiled law and the controller."""

from .controller import AdaptiveImpedanceController
from .gains import AdaptiveGains
from .law import AdaptiveLawOutput, adaptive_law
from .lyapunov import LyapunovDesign, design_from_Q, error_state_matrix, recover_Q
from .state import AdaptiveState

__all__ = [
    "AdaptiveGains",
    "AdaptiveImpedanceController",
    "AdaptiveLawOutput",
    "AdaptiveState",
    "LyapunovDesign",
    "adaptive_law",
    "design_from_Q",
    "error_state_matrix",
    "recover_Q",
]
