"""The control laws: the PID sliding surface, the equivalent control (one RNEA call), the fuzzy
reaching law, the gain supervisor, and the controllers built from them (``controllers/``).
"""
