"""The paper's adaptive impedance scheme (Section 4): gains, the Lyapunov
design of eq. (11), the controller state, the compiled law and the controller."""

from ... import _exports
from .controller import AdaptiveImpedanceController as AdaptiveImpedanceController
from .gains import AdaptiveGains as AdaptiveGains
from .law import AdaptiveLawOutput as AdaptiveLawOutput
from .law import adaptive_law as adaptive_law
from .lyapunov import LyapunovDesign as LyapunovDesign
from .lyapunov import design_from_Q as design_from_Q
from .lyapunov import error_state_matrix as error_state_matrix
from .lyapunov import recover_Q as recover_Q
from .state import AdaptiveState as AdaptiveState

_exports.define_all(globals())
