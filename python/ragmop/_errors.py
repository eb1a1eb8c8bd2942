"""The exception of an invalid case, study or dispersion file."""


class ValidationError(ValueError):
    """Every problem of an input at once.

    ``issues`` is a list of ``(pointer, message)``: the RFC 6901 JSON pointer of the
    value to fix ("" for the document root) and what is accepted there, the same
    lines ``ragmop validate`` prints.
    """

    def __init__(self, issues):
        self.issues = [(str(p), str(m)) for p, m in issues]
        lines = [f"{p or '/'}: {m}" for p, m in self.issues]
        n = len(self.issues)
        super().__init__(f"{n} problem{'s' if n != 1 else ''}:\n" + "\n".join(lines))
