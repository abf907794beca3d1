"""The one error type the physics raises for bad input."""


class InputError(ValueError):
    """An input is invalid or physically impossible.

    ``field`` names the offending parameter and ``reason`` says why, so that a caller
    (the command line, the API) can point at the field rather than print a traceback.
    """

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}")
