"""One rule for enumerated values given by users (scenario keys, command options).

A value is accepted only when it is one of the allowed names exactly (the names are stored
and hashed as written). A value that differs only in case, or is a close misspelling, is
rejected with a suggestion, so ``friction: ii`` in a scenario file and ``tramwear creep -v ii``
both say "did you mean 'II'?".
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping

SUGGESTION_CUTOFF = 0.75
"""difflib similarity above which a misspelling is suggested ('front_outr' -> 'front_outer';
not 'V' -> 'IV', which is no likely typo)."""


def suggestions(value: str, allowed: Iterable[str]) -> list[str]:
    """The allowed names ``value`` was probably meant to be: those equal to it ignoring case,
    else the close matches (case-insensitive)."""
    allowed = tuple(allowed)
    text = str(value).strip().lower()
    same = [name for name in allowed if name.lower() == text]
    if same:
        return same
    lowered = {name.lower(): name for name in allowed}
    return [lowered[m] for m in difflib.get_close_matches(text, list(lowered), n=2, cutoff=SUGGESTION_CUTOFF)]


def choice_error(value: object, allowed: Iterable[str], what: str = "",
                 aliases: Mapping[str, str] | None = None) -> str:
    """The message for a value that is not allowed: the value, a suggestion if there is one,
    and the allowed names; ``what`` prefixes the value (e.g. ``"wheel "``). ``aliases``: words
    (lower case) users may write for a name (``"dry"`` for friction ``"I"``): suggested, not
    accepted, since the names are what is stored and hashed."""
    allowed = tuple(allowed)
    text = str(value).strip().lower() if isinstance(value, str) else None
    if text is not None and aliases and text in aliases:
        return f"{what}{value!r} is not allowed; {value!r} is {aliases[text]!r}: write {aliases[text]!r}. Allowed: {', '.join(allowed)}"
    close = suggestions(str(value), allowed) if isinstance(value, str) else []
    hint = f"; did you mean {' or '.join(repr(c) for c in close)}? Allowed: " if close else "; allowed: "
    return f"{what}{value!r} is not allowed{hint}{', '.join(allowed)}"


def check_choice(value: object, allowed: Iterable[str], what: str = "",
                 aliases: Mapping[str, str] | None = None) -> str:
    """``value`` if it is one of ``allowed``; else ``ValueError`` with :func:`choice_error`."""
    allowed = tuple(allowed)
    if isinstance(value, str) and value in allowed:
        return value
    raise ValueError(choice_error(value, allowed, what, aliases))
