"""Errors and warnings of the leaven functions, and the capture of VTK's messages."""

import re
import warnings

from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand


class LeavenError(ValueError):
    """A Leaven filter (or a reader or writer it used) refused its input or parameters.

    The message is the filter's own. A ValueError, as most of these are bad
    input or parameter values (a non-positive scale, too many particles, an
    unreadable file ...).
    """


class LeavenWarning(UserWarning):
    """A filter's warning (for instance: the input has no triangle, the output is empty)."""


# vtkErrorMacro's text: "ERROR: In file.cxx, line 12\nvtkClass (0x1234): the message\n\n".
_HEADER = re.compile(r"^(?:ERROR|Warning): In [^\n]*\n[^\n(]*\(0x[0-9a-fA-F]+\): ", re.DOTALL)
# The executive's own "returned failure for request" follows every failed request: not news.
_EXECUTIVE_FAILURE = " returned failure for request"


def _message_text(text):
    """The message of a vtkErrorMacro / vtkWarningMacro text, without file, line and object address."""
    return _HEADER.sub("", text).strip()


class MessageCapture:
    """Collects ErrorEvent and WarningEvent messages of some VTK objects
    (algorithms and their executives), so that VTK prints nothing.

    Use as a context manager around Update(); then raise_errors() raises a
    LeavenError with the first error and issue_warnings() hands the warnings
    to Python's warnings module.
    """

    def __init__(self, *objects):
        self.errors = []
        self.warnings = []
        self._observed = []
        for obj in objects:
            self.watch(obj)

    def watch(self, obj):
        """Observes \\p obj (and, for an algorithm, its executive) until the capture ends."""
        targets = [obj]
        if hasattr(obj, "GetExecutive"):
            targets.append(obj.GetExecutive())
        for target in targets:
            for event, sink in ((vtkCommand.ErrorEvent, self.errors), (vtkCommand.WarningEvent, self.warnings)):
                self._observed.append((target, target.AddObserver(event, self._collector(sink))))

    @staticmethod
    def _collector(sink):
        def collect(_caller, _event, text):
            sink.append(_message_text(text or ""))
        collect.CallDataType = VTK_STRING
        return collect

    def close(self):
        for target, tag in self._observed:
            target.RemoveObserver(tag)
        self._observed = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def raise_errors(self, context):
        """Raises LeavenError("context: first error") if any error was captured."""
        own = [e for e in self.errors if _EXECUTIVE_FAILURE not in e]
        if own:
            message = own[0]
            if len(own) > 1:
                message += " (and %d more: %s)" % (len(own) - 1, "; ".join(own[1:]))
            raise LeavenError("%s: %s" % (context, message))
        if self.errors:  # only the executive's "returned failure for request": say that much, without addresses
            first = re.sub(r" \(0x[0-9a-fA-F]+\)", "", self.errors[0].split(_EXECUTIVE_FAILURE)[0])
            raise LeavenError("%s: %s failed, without a message" % (context, first))

    def issue_warnings(self, context, stacklevel):
        for text in self.warnings:
            warnings.warn("%s: %s" % (context, text), LeavenWarning, stacklevel=stacklevel + 1)
