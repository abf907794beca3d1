"""The one error type the physics raises for bad input, and the check behind most of them."""

import math
import numbers


class InputError(ValueError):
    """An input is invalid or physically impossible.

    ``field`` names the offending parameter and ``reason`` says why, so that a caller
    (the command line, the API) can point at the field rather than print a traceback.
    """

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}")


def checked_number(name: str, value, *, minimum: float | None = None, strictly: bool = True,
                   maximum: float | None = None) -> float:
    """``value`` as a float, or an :class:`InputError` naming ``name`` and the reason.

    It must be a real number (not a bool or a text), finite, above ``minimum`` (or at
    least ``minimum`` when ``strictly`` is False) and at most ``maximum``.
    """
    # A float is by far the usual case; the abstract-class check for other numbers costs
    # more than the rest of the check.
    if type(value) is not float:
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise InputError(name, "must be a number")
        value = float(value)
    if not math.isfinite(value):
        raise InputError(name, "must be a finite number")
    if minimum is not None:
        if strictly and value <= minimum:
            raise InputError(name, f"must be greater than {minimum:g}")
        if not strictly and value < minimum:
            raise InputError(name, f"must be at least {minimum:g}")
    if maximum is not None and value > maximum:
        raise InputError(name, f"must be at most {maximum:g}")
    return value
