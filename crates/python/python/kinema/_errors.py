"""The exceptions and warnings of kinema (raised from the Rust side)."""


class ParseError(ValueError):
    """A BVH file that does not parse.

    ``str(error)`` is the command line's message, ``path:line:col: error: message``;
    ``line`` and ``column`` are 1-based; ``path`` is ``None`` for text given as bytes.
    """

    def __init__(self, message, line, column, path=None):
        super().__init__(message)
        self.line = line
        self.column = column
        self.path = path

    def __reduce__(self):
        return (type(self), (self.args[0], self.line, self.column, self.path))


class ParseWarning(UserWarning):
    """Something the parser read past (a short motion, a stray token): the file still loads."""
