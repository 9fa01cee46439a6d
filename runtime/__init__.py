"""ancf: flexible multibody dynamics with the absolute nodal coordinate formulation."""
__version__ = "0.1.0"
